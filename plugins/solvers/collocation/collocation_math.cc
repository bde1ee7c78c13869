#include "collocation_math.h"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <limits>
#include <mutex>
#include <random>
#include <stdexcept>
#include <utility>

namespace ladder::collocation {
namespace {

// R(theta) q and its derivative in theta, R(theta + pi/2) q.
Vec2 Rotate(double theta, const Vec2& q) {
  const double c = std::cos(theta), s = std::sin(theta);
  return {c * q.x() - s * q.y(), s * q.x() + c * q.y()};
}
Vec2 RotateDerivative(double theta, const Vec2& q) {
  const double c = std::cos(theta), s = std::sin(theta);
  return {-s * q.x() - c * q.y(), c * q.x() - s * q.y()};
}

using Clock = std::chrono::steady_clock;

// The sparsity of a Hessian block's lower triangle: its entries (a, b), b <= a < n, at
// (var(a), var(b)), written from entry `e` on. Returns the entry after them.
template <typename Var>
int LowerTriangleStructure(int n, Var&& var, Ipopt::Index* rows, Ipopt::Index* cols, int e) {
  for (int a = 0; a < n; ++a) {
    for (int b = 0; b <= a; ++b) {
      rows[e] = var(a);
      cols[e++] = var(b);
    }
  }
  return e;
}

// The values of an n x n block's lower triangle, in the order LowerTriangleStructure lays out.
template <int N>
int LowerTriangleValues(const double (&block)[N][N], Ipopt::Number* values, int e) {
  for (int a = 0; a < N; ++a) {
    for (int b = 0; b <= a; ++b) values[e++] = block[a][b];
  }
  return e;
}

// The problem in units where the payload's diameter is 1 and the fastest robot's speed is 1.
struct Scaled {
  std::vector<Vec2> body;
  std::vector<double> speed;
  Pose start, goal;
  double length = 1.0, time = 1.0;  // a scaled length or time times these is the real one
  Vec2 centre = Vec2::Zero();       // the scaled frame's origin in the problem's payload frame
  // A pose of the scaled problem in the problem's own frame and units.
  Pose Unscale(const Pose& p) const {
    return Pose{(p.position - Rotate(p.theta, centre)) * length, p.theta};
  }
};

Scaled Scale(const Problem& p) {
  Scaled s;
  s.length = 0.0;
  for (size_t i = 0; i < p.body.size(); ++i) {
    for (size_t j = i + 1; j < p.body.size(); ++j) {
      s.length = std::max(s.length, (p.body[i] - p.body[j]).norm());
    }
  }
  const double v = *std::max_element(p.speed.begin(), p.speed.end());
  s.time = s.length / v;
  // The payload's frame is moved to the attachment points' centroid: translation and rotation
  // then interact least, and Ipopt converges in far fewer iterations.
  Vec2 centre = Vec2::Zero();
  for (const Vec2& q : p.body) centre += q / s.length;
  s.centre = centre / static_cast<double>(p.body.size());
  for (const Vec2& q : p.body) s.body.emplace_back(q / s.length - s.centre);
  for (double vi : p.speed) s.speed.push_back(vi / v);
  s.start = Pose{p.start.position / s.length + Rotate(p.start.theta, s.centre), p.start.theta};
  s.goal = Pose{p.goal.position / s.length + Rotate(p.goal.theta, s.centre), p.goal.theta};
  return s;
}

// The NLP: minimise T over z = [T, x_0, y_0, theta_0, ..., x_N, y_N, theta_N] subject to
// g_{k,i} = |d_{k,i}|^2 - (v_i T / N)^2 <= 0, d_{k,i} = p_i(k + 1) - p_i(k), nodes 0 and N fixed.
class Transcription : public Ipopt::TNLP {
 public:
  // `multipliers`, if not empty, are the constraints' (one per row) for a warm start.
  Transcription(const Scaled& problem, std::vector<Pose> guess, double time_guess,
                double time_lower, Clock::time_point deadline, std::vector<double> multipliers = {})
      : p_(problem),
        guess_(std::move(guess)),
        guess_multipliers_(std::move(multipliers)),
        time_guess_(time_guess),
        time_lower_(time_lower),
        deadline_(deadline),
        intervals_(static_cast<int>(guess_.size()) - 1),
        smallest_speed_(*std::min_element(p_.speed.begin(), p_.speed.end())) {}

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac, Ipopt::Index& nnz_hess,
                    IndexStyleEnum& style) override {
    n = 1 + 3 * (intervals_ + 1);
    m = intervals_ * Robots() + intervals_;
    nnz_jac = 7 * intervals_ * Robots() + 2 * intervals_;
    nnz_hess = 1 + 21 * intervals_;
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m,
                       Ipopt::Number* g_l, Ipopt::Number* g_u) override {
    constexpr double kFree = 2e19;  // Ipopt's infinity
    std::fill(x_l, x_l + n, -kFree);
    std::fill(x_u, x_u + n, kFree);
    // Half the lower bound: the bound itself is implied by the chords, and a variable bound that
    // is nearly active draws Ipopt's steps to it from the flat optimum.
    x_l[0] = time_lower_ / 2.0;
    for (const int k : {0, intervals_}) {
      const Pose& fixed = k == 0 ? guess_.front() : guess_.back();
      const double values[3] = {fixed.position.x(), fixed.position.y(), fixed.theta};
      for (int c = 0; c < 3; ++c) x_l[Var(k, c)] = x_u[Var(k, c)] = values[c];
    }
    std::fill(g_l, g_l + m, -kFree);
    std::fill(g_u, g_u + m, 0.0);
    // No interval turns the payload by more than kMaxTurn: a chord of a large turn is short, and
    // would let the relaxation turn the payload almost for free between two nodes.
    for (int k = 0; k < intervals_; ++k) {
      g_l[TurnRow(k)] = -MaxTurn();
      g_u[TurnRow(k)] = MaxTurn();
    }
    return true;
  }

  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z,
                          Ipopt::Number* z_l, Ipopt::Number* z_u, Ipopt::Index m, bool init_lambda,
                          Ipopt::Number* lambda) override {
    if (init_z) {
      std::fill(z_l, z_l + n, 0.0);
      std::fill(z_u, z_u + n, 0.0);
    }
    if (init_lambda) {
      if (static_cast<int>(guess_multipliers_.size()) != m) return false;
      std::copy(guess_multipliers_.begin(), guess_multipliers_.end(), lambda);
    }
    if (!init_x) return false;
    x[0] = time_guess_;
    for (int k = 0; k <= intervals_; ++k) {
      x[Var(k, 0)] = guess_[k].position.x();
      x[Var(k, 1)] = guess_[k].position.y();
      x[Var(k, 2)] = guess_[k].theta;
    }
    return true;
  }

  bool eval_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number& f) override {
    f = x[0];
    return true;
  }

  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number*, bool, Ipopt::Number* grad) override {
    std::fill(grad, grad + n, 0.0);
    grad[0] = 1.0;
    return true;
  }

  bool eval_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Number* g) override {
    for (int k = 0; k < intervals_; ++k) {
      for (int i = 0; i < Robots(); ++i) {
        const double bound = p_.speed[i] * x[0] / intervals_;
        g[Row(k, i)] = Chord(x, k, i).squaredNorm() - bound * bound;
      }
      g[TurnRow(k)] = x[Var(k + 1, 2)] - x[Var(k, 2)];
    }
    return true;
  }

  bool eval_jac_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Index,
                  Ipopt::Index* rows, Ipopt::Index* cols, Ipopt::Number* values) override {
    int e = 0;
    for (int k = 0; k < intervals_; ++k) {
      for (int i = 0; i < Robots(); ++i) {
        const int row = Row(k, i);
        if (values == nullptr) {
          const int vars[7] = {
              0, Var(k, 0), Var(k, 1), Var(k, 2), Var(k + 1, 0), Var(k + 1, 1), Var(k + 1, 2)};
          for (int v : vars) rows[e] = row, cols[e++] = v;
          continue;
        }
        const Vec2 d = Chord(x, k, i);
        const double rate = p_.speed[i] / intervals_;
        values[e++] = -2.0 * rate * rate * x[0];
        values[e++] = -2.0 * d.x();
        values[e++] = -2.0 * d.y();
        values[e++] = -2.0 * d.dot(RotateDerivative(x[Var(k, 2)], p_.body[i]));
        values[e++] = 2.0 * d.x();
        values[e++] = 2.0 * d.y();
        values[e++] = 2.0 * d.dot(RotateDerivative(x[Var(k + 1, 2)], p_.body[i]));
      }
    }
    for (int k = 0; k < intervals_; ++k) {
      if (values == nullptr) {
        rows[e] = TurnRow(k), cols[e++] = Var(k, 2);
        rows[e] = TurnRow(k), cols[e++] = Var(k + 1, 2);
      } else {
        values[e++] = -1.0;
        values[e++] = 1.0;
      }
    }
    return true;
  }

  // The Hessian of the Lagrangian (the objective is linear): per interval, the lower triangle of
  // the 6 x 6 block of nodes k and k + 1 (duplicates at shared nodes are summed by Ipopt), and
  // the T-T entry.
  bool eval_h(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number, Ipopt::Index,
              const Ipopt::Number* lambda, bool, Ipopt::Index, Ipopt::Index* rows,
              Ipopt::Index* cols, Ipopt::Number* values) override {
    if (values == nullptr) {
      rows[0] = cols[0] = 0;
      int e = 1;
      for (int k = 0; k < intervals_; ++k) {
        e = LowerTriangleStructure(
            6, [&](int a) { return BlockVar(k, a); }, rows, cols, e);
      }
      return true;
    }
    double tt = 0.0;
    int e = 1;
    for (int k = 0; k < intervals_; ++k) {
      double block[6][6] = {};
      for (int i = 0; i < Robots(); ++i) {
        const double l = lambda[Row(k, i)];
        const double rate = p_.speed[i] / intervals_;
        tt -= 2.0 * l * rate * rate;
        const Vec2 d = Chord(x, k, i);
        const double th0 = x[Var(k, 2)], th1 = x[Var(k + 1, 2)];
        // The columns of the Jacobian of d in (x_k, y_k, theta_k, x_k+1, y_k+1, theta_k+1).
        const Vec2 jac[6] = {Vec2(-1, 0), Vec2(0, -1), -RotateDerivative(th0, p_.body[i]),
                             Vec2(1, 0),  Vec2(0, 1),  RotateDerivative(th1, p_.body[i])};
        for (int a = 0; a < 6; ++a) {
          for (int b = 0; b <= a; ++b) block[a][b] += 2.0 * l * jac[a].dot(jac[b]);
        }
        // d contains -R(theta_k) q + R(theta_k+1) q, whose second derivatives are +R(theta_k) q
        // and -R(theta_k+1) q.
        block[2][2] += 2.0 * l * d.dot(Rotate(th0, p_.body[i]));
        block[5][5] -= 2.0 * l * d.dot(Rotate(th1, p_.body[i]));
      }
      e = LowerTriangleValues(block, values, e);
    }
    values[0] = tt;
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn status, Ipopt::Index, const Ipopt::Number* x,
                         const Ipopt::Number*, const Ipopt::Number*, Ipopt::Index m,
                         const Ipopt::Number*, const Ipopt::Number* lambda, Ipopt::Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    status_ = status;
    multipliers_.assign(lambda, lambda + m);
    time_ = x[0];
    path_.assign(intervals_ + 1, Pose{});
    for (int k = 0; k <= intervals_; ++k) {
      path_[k] = Pose{Vec2(x[Var(k, 0)], x[Var(k, 1)]), x[Var(k, 2)]};
    }
  }

  // Ends the solve once the iterate is feasible and the time has stopped falling, or once it is at
  // the lower bound: near a lower bound the optimum is flat, and Ipopt can spend hundreds of
  // iterations on its multipliers (the KKT tolerance) after the time itself has settled to 1e-10.
  bool intermediate_callback(Ipopt::AlgorithmMode, Ipopt::Index iter, Ipopt::Number objective,
                             Ipopt::Number infeasibility, Ipopt::Number, Ipopt::Number,
                             Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number,
                             Ipopt::Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    if (Clock::now() > deadline_) {
      timed_out_ = true;
      return false;
    }
    constexpr int kWindow = 8;
    history_[iter % kWindow] = objective;
    // The slowest robot's squared chord is about (v T / N)^2: a violation is held to 1e-8 of that
    // (1e-3 at the bound). The fastest robot's would let the slowest one's chords grow by their
    // whole length where the speeds differ by 10^4.
    const double bound = smallest_speed_ * objective / intervals_;
    const double chord2 = bound * bound;
    // No motion is faster than the lower bound. An iterate that nearly reaches it (and nearly
    // meets the chords) ends the solve with the bound itself as the relaxed time: a bound whatever
    // Ipopt's state, where T_N is no less than it, and the poses' feasible time is exact for any
    // poses. Ipopt would spend many more iterations on the flat optimum for nothing.
    if (infeasibility <= kAtBoundViolation * chord2 &&
        objective <= time_lower_ * (1.0 + kAtBound)) {
      settled_ = at_bound_ = true;
      return false;
    }
    if (!(infeasibility <= 1e-8 * chord2)) {
      settled_ = false;
      return true;
    }
    if (iter < kWindow) {
      settled_ = false;
      return true;
    }
    const double oldest = history_[(iter + 1) % kWindow];
    settled_ = std::abs(objective - oldest) <= kSettled * objective;
    return !settled_;
  }
  bool settled() const { return settled_; }
  bool at_bound() const { return at_bound_; }
  bool timed_out() const { return timed_out_; }

  Ipopt::SolverReturn status() const { return status_; }
  double time() const { return time_; }
  const std::vector<Pose>& path() const { return path_; }
  const std::vector<double>& multipliers() const { return multipliers_; }

 private:
  int Robots() const { return static_cast<int>(p_.body.size()); }
  static int Var(int k, int c) { return 1 + 3 * k + c; }
  int Row(int k, int i) const { return k * Robots() + i; }
  int TurnRow(int k) const { return intervals_ * Robots() + k; }
  // 4 pi over the mesh: room for two full turns, and a chord within 1 % of its arc at N = 128.
  double MaxTurn() const { return 4.0 * M_PI / intervals_; }
  static int BlockVar(int k, int a) { return Var(k + a / 3, a % 3); }
  Vec2 Chord(const Ipopt::Number* x, int k, int i) const {
    const Vec2 from = Vec2(x[Var(k, 0)], x[Var(k, 1)]) + Rotate(x[Var(k, 2)], p_.body[i]);
    const Vec2 to = Vec2(x[Var(k + 1, 0)], x[Var(k + 1, 1)]) + Rotate(x[Var(k + 1, 2)], p_.body[i]);
    return to - from;
  }

  static constexpr double kSettled = 1e-8, kAtBound = 1e-5, kAtBoundViolation = 1e-3;
  const Scaled& p_;
  std::array<double, 8> history_{};
  bool settled_ = false, at_bound_ = false, timed_out_ = false;
  std::vector<Pose> guess_;
  std::vector<double> guess_multipliers_, multipliers_;
  double time_guess_, time_lower_;
  Clock::time_point deadline_;
  int intervals_;
  double smallest_speed_;
  Ipopt::SolverReturn status_ = Ipopt::INTERNAL_ERROR;
  double time_ = 0.0;
  std::vector<Pose> path_;
};

Problem Unscaled(const Scaled& s) {
  Problem p;
  p.body = s.body;
  p.speed = s.speed;
  p.start = s.start;
  p.goal = s.goal;
  return p;
}

// The poses of `path` resampled on `intervals` intervals of equal parameter: each new node on the
// constant-rate rotation (Interpolate) between the two old nodes about it.
std::vector<Pose> Resampled(const std::vector<Pose>& path, int intervals) {
  const int old = static_cast<int>(path.size()) - 1;
  std::vector<Pose> out;
  out.reserve(intervals + 1);
  for (int k = 0; k < intervals; ++k) {
    const double at = static_cast<double>(k) * old / intervals;
    const int j = std::min(static_cast<int>(at), old - 1);
    out.push_back(Interpolate(path[j], path[j + 1], at - j));
  }
  out.push_back(path.back());
  return out;
}

// The straight interpolation from `start` to `goal`'s position over `intervals`, turning by `turn`.
std::vector<Pose> Straight(const Pose& start, const Pose& goal, double turn, int intervals) {
  std::vector<Pose> out;
  for (int k = 0; k <= intervals; ++k) {
    const double s = static_cast<double>(k) / intervals;
    out.push_back(
        Pose{start.position + (goal.position - start.position) * s, start.theta + turn * s});
  }
  return out;
}

struct Attempt {
  Ipopt::SolverReturn status = Ipopt::INTERNAL_ERROR;
  double relaxed = 0.0, feasible = std::numeric_limits<double>::infinity();
  std::vector<Pose> path;
  std::vector<double> multipliers;  // Ipopt's, one per row of the transcription
  int iterations = 0;
};

// A start for a solve on a finer mesh: the poses resampled, and the multipliers of each old
// interval for the new intervals in it. Stationarity in T balances 1 against the sum of the chord
// rows' multipliers times 2 v^2 T / N^2: over N rows, each scales as N; the turn rows' do not
// scale.
struct WarmStart {
  std::vector<Pose> path;
  std::vector<double> multipliers;
};

WarmStart Resampled(const Attempt& a, int robots, int intervals) {
  WarmStart w{Resampled(a.path, intervals), {}};
  const int old = static_cast<int>(a.path.size()) - 1;
  if (static_cast<int>(a.multipliers.size()) != old * (robots + 1)) return w;
  w.multipliers.resize(static_cast<size_t>(intervals) * (robots + 1));
  const double scale = static_cast<double>(intervals) / old;
  for (int k = 0; k < intervals; ++k) {
    const int j = std::min(static_cast<int>((k + 0.5) * old / intervals), old - 1);
    for (int i = 0; i < robots; ++i) {
      w.multipliers[k * robots + i] = a.multipliers[j * robots + i] * scale;
    }
    w.multipliers[intervals * robots + k] = a.multipliers[old * robots + j];
  }
  return w;
}

// A refinement starts from the last solution: its time only just above the feasible time of the
// resampled poses, its multipliers, a small barrier parameter, and bounds pushed in only a little
// (by default Ipopt would push the slacks in by 1e-3, far above a squared chord of a fine mesh,
// and the iterates would wander far from the start).
constexpr double kWarmTimeFactor = 1.001, kWarmMu = 1e-5, kWarmPush = 1e-6;

// One Ipopt application serves every solve of a problem (setting up one registers all of Ipopt's
// options, a share of a small solve's time); each solve sets the options that differ.
Ipopt::SmartPtr<Ipopt::IpoptApplication> NewApplication(const Options& options) {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetIntegerValue("max_iter", options.max_iterations);
  app->Options()->SetNumericValue("tol", 1e-10);
  app->Options()->SetNumericValue("constr_viol_tol", 1e-12);
  // Ipopt relaxes every bound by 1e-8 (absolute near 0) by default: a squared chord of an interval
  // of a fine mesh is itself that small, so the relaxation would let chords grow by a large share.
  app->Options()->SetNumericValue("bound_relax_factor", 0.0);
  // The linear systems are small and well conditioned enough: refine a solution only where its
  // residual asks for it (Ipopt's default refines each at least once), saving MUMPS back-solves.
  app->Options()->SetIntegerValue("min_refinement_steps", 0);
  app->Options()->SetNumericValue("warm_start_bound_push", kWarmPush);
  app->Options()->SetNumericValue("warm_start_slack_bound_push", kWarmPush);
  app->Options()->SetNumericValue("warm_start_mult_bound_push", kWarmPush);
  if (app->Initialize() != Ipopt::Solve_Succeeded) return nullptr;
  return app;
}

Attempt SolveOnce(Ipopt::IpoptApplication* app, const Scaled& s, const std::vector<Pose>& guess,
                  double lower, Clock::time_point deadline,
                  const std::vector<double>& multipliers = {}) {
  Attempt a;
  if (Clock::now() > deadline) {
    a.status = Ipopt::CPUTIME_EXCEEDED;  // reported as the time budget spent
    return a;
  }
  const Problem unit = Unscaled(s);
  const bool warm = !multipliers.empty();
  const double time_guess =
      std::max(FeasibleTime(unit, guess) * (warm ? kWarmTimeFactor : 1.01), lower);
  Ipopt::SmartPtr<Transcription> nlp =
      new Transcription(s, guess, time_guess, lower, deadline, multipliers);
  if (app == nullptr) {
    a.status = Ipopt::INTERNAL_ERROR;
    return a;
  }
  app->Options()->SetStringValue("warm_start_init_point", warm ? "yes" : "no");
  app->Options()->SetNumericValue("mu_init", warm ? kWarmMu : 0.1);  // Ipopt's default cold
  const Ipopt::ApplicationReturnStatus rc = app->OptimizeTNLP(nlp);
  const Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app->Statistics();
  a.iterations = Ipopt::IsValid(stats) ? stats->IterationCount() : 0;
  a.status = nlp->timed_out() ? Ipopt::CPUTIME_EXCEEDED : nlp->status();
  if (rc == Ipopt::Solve_Succeeded || rc == Ipopt::Solved_To_Acceptable_Level ||
      (rc == Ipopt::User_Requested_Stop && nlp->settled())) {
    a.relaxed = nlp->at_bound() ? lower : nlp->time();
    a.path = nlp->path();
    a.feasible = FeasibleTime(unit, a.path);
    a.multipliers = nlp->multipliers();
  }
  return a;
}

std::string IpoptReason(Ipopt::SolverReturn status) {
  static constexpr const char* kNames[] = {"success",
                                           "too many iterations",
                                           "time budget spent",
                                           "tiny step",
                                           "acceptable point",
                                           "local infeasibility",
                                           "user stop",
                                           "feasible point found",
                                           "diverging iterates",
                                           "restoration failure",
                                           "error in step computation",
                                           "invalid number",
                                           "too few degrees of freedom",
                                           "invalid option",
                                           "out of memory",
                                           "internal error"};
  const auto i = static_cast<size_t>(status);
  return std::string("Ipopt: ") + (i < std::size(kNames) ? kNames[i] : "unknown status");
}

// The relative gap between the motion's time and the best lower estimate of the optimum: the
// relaxed time where the NLP converged (it is then at most the feasible time), never below the
// rigorous bound max_i |g_i - s_i| / v_i. A relaxed time above the feasible one means Ipopt
// stopped short of the NLP's optimum; then only the rigorous bound counts.
double Gap(const Attempt& a, double lower) {
  const bool converged = a.relaxed <= a.feasible * (1 + 1e-9);
  const double below = converged ? std::max(a.relaxed, lower) : lower;
  return std::max(0.0, (a.feasible - below) / a.feasible);
}

// One way round (homotopy class) of the motion and its best solve so far.
struct Branch {
  double turn = 0.0;  // the payload's total rotation
  Attempt attempt;
  std::string note;  // why it stopped short, if it did
  bool pruned = false;
};

// The mesh on which a gap of `gap` on `intervals` intervals should fall below `tolerance`: the gap
// falls as 1 / N^2 (about 4 times per doubling), and a margin spares a solve that would end just
// short of it.
int PredictedIntervals(int intervals, double gap, double tolerance) {
  constexpr double kMargin = 1.15, kLeast = 1.25;
  const double factor = std::max(kLeast, kMargin * std::sqrt(gap / tolerance));
  return static_cast<int>(std::ceil(intervals * std::min(factor, 64.0)));
}

// Refines the mesh of `b` until its gap closes or the mesh is the largest allowed, each time to
// the mesh predicted to close it. A refinement that fails from the last path is tried once more
// from the straight motion.
void Refine(Ipopt::IpoptApplication* app, const Scaled& s, double lower, const Options& options,
            Clock::time_point deadline, Branch& b, int& iterations) {
  int intervals = static_cast<int>(b.attempt.path.size()) - 1;
  while (Gap(b.attempt, lower) > options.tolerance && intervals < options.max_intervals) {
    const double gap = Gap(b.attempt, lower);
    intervals =
        std::min(PredictedIntervals(intervals, gap, options.tolerance), options.max_intervals);
    const WarmStart w = Resampled(b.attempt, static_cast<int>(s.body.size()), intervals);
    Attempt a = SolveOnce(app, s, w.path, lower, deadline, w.multipliers);
    iterations += a.iterations;
    if (a.path.empty()) {
      const Ipopt::SolverReturn first = a.status;
      a = SolveOnce(app, s, Straight(s.start, s.goal, b.turn, intervals), lower, deadline);
      iterations += a.iterations;
      if (a.path.empty()) {
        b.note = "refining to " + std::to_string(intervals) + " intervals failed (" +
                 IpoptReason(first) + "; from a straight guess: " + IpoptReason(a.status) + ")";
        return;
      }
    }
    b.attempt = std::move(a);
  }
}

}  // namespace

const char* StatusName(Status status) {
  switch (status) {
    case Status::kOptimal:
      return "optimal";
    case Status::kLocal:
      return "local";
    default:
      return "failed";
  }
}

double ArcPerChord(double dtheta) {
  const double half = dtheta / 2.0;
  return std::abs(half) < 1e-8 ? 1.0 + half * half / 6.0 : half / std::sin(half);
}

double FeasibleTime(const Problem& problem, const std::vector<Pose>& path,
                    std::vector<double>* node_time) {
  // Between two nodes the payload turns about the one point the displacement leaves fixed, at a
  // constant rate (a translation when it does not turn): every point then moves along a circular
  // arc at a constant speed, its arc length its chord times (dtheta / 2) / sin(dtheta / 2). The
  // interval takes the time of its slowest robot at full speed; the others are slower than theirs.
  double total = 0.0;
  if (node_time != nullptr) node_time->assign(1, 0.0);
  for (size_t k = 0; k + 1 < path.size(); ++k) {
    const double stretch = ArcPerChord(path[k + 1].theta - path[k].theta);
    double slowest = 0.0;
    for (size_t i = 0; i < problem.body.size(); ++i) {
      const double chord =
          (Place(path[k + 1], problem.body[i]) - Place(path[k], problem.body[i])).norm();
      slowest = std::max(slowest, chord * stretch / problem.speed[i]);
    }
    total += slowest;
    if (node_time != nullptr) node_time->push_back(total);
  }
  return total;
}

Pose Interpolate(const Pose& from, const Pose& to, double u) {
  // x(u) = x_0 + (I - R(u dtheta)) (I - R(dtheta))^-1 (x_1 - x_0), with
  // I - R(a) = 2 sin(a / 2) R(a / 2 - pi / 2): the rotation about the fixed point, stable as
  // dtheta goes to 0.
  const double dtheta = to.theta - from.theta, half = dtheta / 2.0;
  const double scale = std::abs(half) < 1e-8 ? u : std::sin(u * half) / std::sin(half);
  const Vec2 d = Rotate((u - 1.0) * half, to.position - from.position) * scale;
  return Pose{from.position + d, from.theta + u * dtheta};
}

namespace {

// Ipopt's linear solver, MUMPS, is not thread-safe: every solve of this process takes its turn
// behind this lock.
std::mutex& MumpsMutex() {
  static std::mutex mumps;
  return mumps;
}

// The speed-bounded problem's branches, both ways round (the shorter one first), each solved
// and refined as far as it needs to be.
std::vector<Branch> SpeedBranches(Ipopt::IpoptApplication* app, const Scaled& s, double lower,
                                  const Options& options, Clock::time_point deadline,
                                  int& iterations) {
  // The payload may turn either way to its goal: each way is a homotopy class of its own. The
  // shorter way is solved and refined first. The other way is not solved at all when that motion
  // is within the tolerance of the lower bound (no motion of any class is faster than the bound),
  // and is refined only while its relaxed time on the first mesh (a bound for its class) is below
  // the first way's motion by more than the tolerance: either way, the first way's motion is then
  // within the tolerance of the other class's optimum, as the status 'optimal' says.
  const double turn = std::remainder(s.goal.theta - s.start.theta, 2.0 * M_PI);
  std::vector<Branch> branches;
  branches.reserve(2);
  const auto first_mesh = [&](Branch& b) {
    b.attempt = SolveOnce(app, s, Straight(s.start, s.goal, b.turn, options.initial_intervals),
                          lower, deadline);
    iterations += b.attempt.iterations;
    if (b.attempt.path.empty()) {  // once more on a mesh twice as fine
      const Ipopt::SolverReturn first = b.attempt.status;
      b.attempt =
          SolveOnce(app, s, Straight(s.start, s.goal, b.turn, 2 * options.initial_intervals), lower,
                    deadline);
      iterations += b.attempt.iterations;
      if (b.attempt.path.empty()) {
        b.note = "no solution on the first mesh (" + IpoptReason(first) +
                 ") nor on one twice as fine (" + IpoptReason(b.attempt.status) + ")";
      }
    }
  };
  const double other = turn > 0 ? turn - 2.0 * M_PI : turn + 2.0 * M_PI;
  Branch& shorter = branches.emplace_back();
  shorter.turn = turn;
  first_mesh(shorter);
  if (!shorter.attempt.path.empty()) {
    Refine(app, s, lower, options, deadline, shorter, iterations);
  }
  if (turn != 0.0) {
    Branch& longer = branches.emplace_back();
    longer.turn = other;
    if (!shorter.attempt.path.empty() &&
        shorter.attempt.feasible * (1 - options.tolerance) <= lower) {
      longer.note = "not solved: the other way's motion is within the tolerance of the lower bound";
      longer.pruned = true;
    } else {
      first_mesh(longer);
      if (!longer.attempt.path.empty()) {
        if (!shorter.attempt.path.empty() &&
            longer.attempt.relaxed >= shorter.attempt.feasible * (1 - options.tolerance)) {
          longer.note =
              "pruned: its relaxed time is above the other way's motion, within the tolerance";
          longer.pruned = true;
        } else {
          Refine(app, s, lower, options, deadline, longer, iterations);
        }
      }
    }
  }
  return branches;
}

// ------------------------------------------------------------------------------------------------
// Acceleration bounds (docs/collocation.md, "Acceleration bounds").

// The scaled problem with its robots' accelerations (+infinity where unbounded) in the same units.
struct AccelScaled {
  Scaled base;
  std::vector<double> accel;
  std::vector<int> bounded;  // the robots with a finite acceleration
};

// A motion of the scaled problem in the normalised time s in [0, 1], the real (scaled) time being
// T s: at each node of the mesh `s`, the pose P = (x, y, theta) and its rate U = dP/ds; between
// two nodes the pose's second derivative is constant. A robot's velocity is its rate in s over
// T, its acceleration its second derivative in s over T^2.
struct Motion {
  std::vector<double> s;                    // the mesh: 0 = s_0 < ... < s_N = 1
  std::vector<std::array<double, 6>> node;  // x, y, theta, U_x, U_y, U_theta
  double time = 0.0;                        // T
  int Intervals() const { return static_cast<int>(s.size()) - 1; }
};

// Robot q's rate in s, (U_x, U_y) + U_theta R'(theta) q, and its second derivative in s,
// (B_x, B_y) + B_theta R'(theta) q - U_theta^2 R(theta) q, with B the pose's second derivative.
Vec2 RobotRate(const Vec2& q, double theta, const double* u) {
  return Vec2(u[0], u[1]) + u[2] * RotateDerivative(theta, q);
}
Vec2 RobotSecond(const Vec2& q, double theta, double omega, const double* b) {
  return Vec2(b[0], b[1]) + b[2] * RotateDerivative(theta, q) - omega * omega * Rotate(theta, q);
}

// The pose's constant second derivative in s on interval k.
std::array<double, 3> IntervalSecond(const Motion& m, int k) {
  const double h = m.s[k + 1] - m.s[k];
  return {(m.node[k + 1][3] - m.node[k][3]) / h, (m.node[k + 1][4] - m.node[k][4]) / h,
          (m.node[k + 1][5] - m.node[k][5]) / h};
}

// How much slower than `m` the motion must be (time scaled by the factor returned, at least 1)
// for every robot to keep its speed and its acceleration everywhere: each interval sampled at
// kSamples + 1 points, and between two samples a bound on the curvature added (a function f with
// |f''| <= M exceeds the larger of its ends by at most M d^2 / 8 on a span d). On an interval,
// theta's rate omega is linear (|omega| <= W, the larger at its ends) and beta = theta'' constant:
// a robot's rate has |V''| = |q| |omega| sqrt(9 beta^2 + omega^4) and its second derivative
// |A''| = |q| sqrt(omega^8 + 30 omega^4 beta^2 + 9 beta^4). Rigorous up to rounding.
constexpr int kSamples = 32;

double SlowDown(const AccelScaled& p, const Motion& m) {
  const Scaled& s = p.base;
  const double t = m.time;
  double speed_ratio = 0.0, accel_ratio = 0.0;
  for (int k = 0; k < m.Intervals(); ++k) {
    const double h = m.s[k + 1] - m.s[k], d = h / kSamples;
    const std::array<double, 3> b = IntervalSecond(m, k);
    const std::array<double, 6>& n = m.node[k];
    const double w = std::max(std::abs(n[5]), std::abs(m.node[k + 1][5]));
    const double beta = std::abs(b[2]), w2 = w * w;
    const double rate_curvature = w * std::sqrt(9.0 * beta * beta + w2 * w2);
    const double second_curvature = std::sqrt(w2 * w2 * w2 * w2 + 30.0 * w2 * w2 * beta * beta +
                                              9.0 * beta * beta * beta * beta);
    for (size_t i = 0; i < s.body.size(); ++i) {
      const Vec2& q = s.body[i];
      const double radius = q.norm();
      const bool bounded = std::isfinite(p.accel[i]);
      double last_rate = 0.0, last_second = 0.0;
      for (int j = 0; j <= kSamples; ++j) {
        const double tau = j * d;
        const double theta = n[2] + n[5] * tau + b[2] * tau * tau / 2.0;
        const double u[3] = {n[3] + b[0] * tau, n[4] + b[1] * tau, n[5] + b[2] * tau};
        const double rate = RobotRate(q, theta, u).norm();
        const double second = bounded ? RobotSecond(q, theta, u[2], b.data()).norm() : 0.0;
        if (j > 0) {
          const double top_rate = std::max(rate, last_rate) + radius * rate_curvature * d * d / 8.0;
          speed_ratio = std::max(speed_ratio, top_rate / (s.speed[i] * t));
          if (bounded) {
            const double top =
                std::max(second, last_second) + radius * second_curvature * d * d / 8.0;
            accel_ratio = std::max(accel_ratio, top / (p.accel[i] * t * t));
          }
        }
        last_rate = rate;
        last_second = second;
      }
    }
  }
  return std::max({1.0, speed_ratio, std::sqrt(accel_ratio)});
}

// The NLP: minimise S = T^2 over z = [S, (x, y, theta, U_x, U_y, U_theta) at nodes 0..N] s.t.
//   P_k+1 - P_k - h_k (U_k + U_k+1) / 2 = 0                       (constant B on each interval)
//   |V_i(k)|^2 / v_i^2 - S <= 0                                    (nodes 1..N-1)
//   |A_i(k, end)|^2 / (a_i^2 S) - S <= 0                           (both ends of each interval)
// with V and A robot i's rate and second derivative in s, B_k = (U_k+1 - U_k) / h_k; nodes 0 and
// N fixed at the start and the goal, at rest (U = 0). In S both rows are convex (the second a
// quadratic over a linear function): written in T (|V|^2 / v^2 - T^2, |A|^2 / a^2 - T^4) they
// were concave in T, and Ipopt's steps wandered far from a start at the optimum of the last mesh.
class AccelTranscription : public Ipopt::TNLP {
 public:
  // `multipliers`, if not empty, are the constraints' (one per row) for a warm start.
  AccelTranscription(const AccelScaled& problem, Motion guess, double time_lower,
                     Clock::time_point deadline, std::vector<double> multipliers = {})
      : p_(problem),
        guess_(std::move(guess)),
        guess_multipliers_(std::move(multipliers)),
        time_lower_(time_lower),
        deadline_(deadline),
        intervals_(guess_.Intervals()),
        robots_(static_cast<int>(p_.base.body.size())),
        bounded_(static_cast<int>(p_.bounded.size())) {}

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac, Ipopt::Index& nnz_hess,
                    IndexStyleEnum& style) override {
    n = 1 + 6 * (intervals_ + 1);
    m = 3 * intervals_ + robots_ * (intervals_ - 1) + 2 * bounded_ * intervals_;
    nnz_jac = 12 * intervals_ + 5 * robots_ * (intervals_ - 1) + 16 * bounded_ * intervals_;
    nnz_hess = 1 + 44 * intervals_;
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m,
                       Ipopt::Number* g_l, Ipopt::Number* g_u) override {
    constexpr double kFree = 2e19;  // Ipopt's infinity
    std::fill(x_l, x_l + n, -kFree);
    std::fill(x_u, x_u + n, kFree);
    x_l[0] = time_lower_ * time_lower_ / 4.0;  // as in the speeds' NLP: the bound is implied
    for (const int k : {0, intervals_}) {
      for (int c = 0; c < 6; ++c) {
        x_l[Var(k, c)] = x_u[Var(k, c)] = c < 3 ? guess_.node[k][c] : 0.0;
      }
    }
    std::fill(g_l, g_l + m, -kFree);
    std::fill(g_u, g_u + m, 0.0);
    std::fill(g_l, g_l + 3 * intervals_, 0.0);
    return true;
  }

  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z,
                          Ipopt::Number* z_l, Ipopt::Number* z_u, Ipopt::Index m, bool init_lambda,
                          Ipopt::Number* lambda) override {
    if (init_z) {
      std::fill(z_l, z_l + n, 0.0);
      std::fill(z_u, z_u + n, 0.0);
    }
    if (init_lambda) {
      if (static_cast<int>(guess_multipliers_.size()) != m) return false;
      std::copy(guess_multipliers_.begin(), guess_multipliers_.end(), lambda);
    }
    if (!init_x) return false;
    x[0] = guess_.time * guess_.time;
    for (int k = 0; k <= intervals_; ++k) {
      for (int c = 0; c < 6; ++c) x[Var(k, c)] = guess_.node[k][c];
    }
    return true;
  }

  bool eval_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number& f) override {
    f = x[0];
    return true;
  }

  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number*, bool, Ipopt::Number* grad) override {
    std::fill(grad, grad + n, 0.0);
    grad[0] = 1.0;
    return true;
  }

  bool eval_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Number* g) override {
    for (int k = 0; k < intervals_; ++k) {
      const double h = H(k);
      for (int c = 0; c < 3; ++c) {
        g[DynamicsRow(k, c)] =
            x[Var(k + 1, c)] - x[Var(k, c)] - h * (x[Var(k, 3 + c)] + x[Var(k + 1, 3 + c)]) / 2.0;
      }
    }
    Row r;
    for (int k = 1; k < intervals_; ++k) {
      for (int i = 0; i < robots_; ++i) {
        SpeedRow(x, k, i, r);
        g[SpeedRowIndex(k, i)] = r.Value(x[0]);
      }
    }
    for (int k = 0; k < intervals_; ++k) {
      for (int e = 0; e < 2; ++e) {
        for (int j = 0; j < bounded_; ++j) {
          AccelRow(x, k, e, p_.bounded[j], r);
          g[AccelRowIndex(k, e, j)] = r.Value(x[0]);
        }
      }
    }
    return true;
  }

  bool eval_jac_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Index,
                  Ipopt::Index* rows, Ipopt::Index* cols, Ipopt::Number* values) override {
    int e = 0;
    for (int k = 0; k < intervals_; ++k) {
      const double h = H(k);
      for (int c = 0; c < 3; ++c) {
        const int row = DynamicsRow(k, c);
        const int vars[4] = {Var(k, c), Var(k + 1, c), Var(k, 3 + c), Var(k + 1, 3 + c)};
        const double coefficients[4] = {-1.0, 1.0, -h / 2.0, -h / 2.0};
        for (int v = 0; v < 4; ++v) {
          if (values == nullptr) {
            rows[e] = row;
            cols[e++] = vars[v];
          } else {
            values[e++] = coefficients[v];
          }
        }
      }
    }
    Row r;
    const auto emit = [&](int row, int k, std::initializer_list<int> locals) {
      if (values == nullptr) {
        rows[e] = row;
        cols[e++] = 0;
        for (int a : locals) rows[e] = row, cols[e++] = Local(k, a);
        return;
      }
      values[e++] = r.TimeDerivative(x[0]);
      const double factor = r.LocalFactor(x[0]);
      for (int a : locals) values[e++] = 2.0 * r.scale * r.f.dot(r.jac[a]) * factor;
    };
    for (int k = 1; k < intervals_; ++k) {
      for (int i = 0; i < robots_; ++i) {
        if (values != nullptr) SpeedRow(x, k, i, r);
        emit(SpeedRowIndex(k, i), k, {0, 1, 2, 3});
      }
    }
    for (int k = 0; k < intervals_; ++k) {
      for (int end = 0; end < 2; ++end) {
        for (int j = 0; j < bounded_; ++j) {
          if (values != nullptr) AccelRow(x, k, end, p_.bounded[j], r);
          emit(AccelRowIndex(k, end, j), k, {4 * end, 1, 2, 3, 5, 6, 7});
        }
      }
    }
    return true;
  }

  // The Hessian of the Lagrangian: per interval, the lower triangle of the 8 x 8 block of
  // (theta, U) at nodes k and k + 1 (duplicates at shared nodes are summed by Ipopt) and its row
  // of S, and S-S.
  bool eval_h(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number, Ipopt::Index,
              const Ipopt::Number* lambda, bool, Ipopt::Index, Ipopt::Index* rows,
              Ipopt::Index* cols, Ipopt::Number* values) override {
    if (values == nullptr) {
      rows[0] = cols[0] = 0;
      int e = 1;
      for (int k = 0; k < intervals_; ++k) {
        e = LowerTriangleStructure(
            8, [&](int a) { return Local(k, a); }, rows, cols, e);
        for (int a = 0; a < 8; ++a) {
          rows[e] = Local(k, a);
          cols[e++] = 0;
        }
      }
      return true;
    }
    double tt = 0.0;
    int e = 1;
    Row r;
    for (int k = 0; k < intervals_; ++k) {
      double block[8][8] = {}, cross[8] = {};
      const auto add = [&](double l) {
        tt += l * r.TimeSecondDerivative(x[0]);
        const double factor = l * 2.0 * r.scale * r.LocalFactor(x[0]);
        const double mixed = l * r.CrossFactor(x[0]);
        for (int a = 0; a < 8; ++a) {
          for (int b = 0; b <= a; ++b) {
            block[a][b] += factor * (r.jac[a].dot(r.jac[b]) + r.f.dot(r.second[a][b]));
          }
          cross[a] += mixed * r.f.dot(r.jac[a]);
        }
      };
      if (k > 0) {
        for (int i = 0; i < robots_; ++i) {
          SpeedRow(x, k, i, r);
          add(lambda[SpeedRowIndex(k, i)]);
        }
      }
      for (int end = 0; end < 2; ++end) {
        for (int j = 0; j < bounded_; ++j) {
          AccelRow(x, k, end, p_.bounded[j], r);
          add(lambda[AccelRowIndex(k, end, j)]);
        }
      }
      e = LowerTriangleValues(block, values, e);
      for (double c : cross) values[e++] = c;
    }
    values[0] = tt;
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn status, Ipopt::Index, const Ipopt::Number* x,
                         const Ipopt::Number*, const Ipopt::Number*, Ipopt::Index m,
                         const Ipopt::Number*, const Ipopt::Number* lambda, Ipopt::Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    status_ = status;
    multipliers_.assign(lambda, lambda + m);
    solution_.s = guess_.s;
    solution_.time = std::sqrt(x[0]);
    solution_.node.assign(intervals_ + 1, {});
    for (int k = 0; k <= intervals_; ++k) {
      for (int c = 0; c < 6; ++c) solution_.node[k][c] = x[Var(k, c)];
    }
  }

  // Ends the solve when the time budget is spent, and when Ipopt falls back on its restoration
  // phase: from the start given (a motion along a speeds-only path, or the last mesh's motion)
  // that has not once led anywhere but far from the optimum, at a high cost per iteration; the
  // caller tries another start or keeps the last mesh's motion.
  bool intermediate_callback(Ipopt::AlgorithmMode mode, Ipopt::Index, Ipopt::Number, Ipopt::Number,
                             Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number,
                             Ipopt::Number, Ipopt::Number, Ipopt::Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    if (Clock::now() > deadline_) {
      timed_out_ = true;
      return false;
    }
    if (mode == Ipopt::RestorationPhaseMode) {
      restoration_ = true;
      return false;
    }
    return true;
  }

  bool timed_out() const { return timed_out_; }
  bool restoration() const { return restoration_; }
  Ipopt::SolverReturn status() const { return status_; }
  const Motion& solution() const { return solution_; }
  const std::vector<double>& multipliers() const { return multipliers_; }

  // The multipliers of a solve on `intervals` intervals for the mesh with each of them halved:
  // the dynamics' (costates) copied; the node rows' shared out between the two halves, those of
  // a new inner node or end the mean of the interval's two.
  static std::vector<double> HalvedMultipliers(const std::vector<double>& old, int intervals,
                                               int robots, int bounded) {
    const int n = intervals, fine = 2 * n;
    const auto rows = [&](int k) { return 3 * k + robots * (k - 1) + 2 * bounded * k; };
    if (static_cast<int>(old.size()) != rows(n)) return {};
    std::vector<double> out(rows(fine));
    const auto speed = [&](int count, int k, int i) { return 3 * count + (k - 1) * robots + i; };
    const auto accel = [&](int count, int k, int end, int j) {
      return 3 * count + robots * (count - 1) + (2 * k + end) * bounded + j;
    };
    for (int k = 0; k < n; ++k) {
      for (int c = 0; c < 3; ++c) out[3 * (2 * k) + c] = out[3 * (2 * k + 1) + c] = old[3 * k + c];
    }
    for (int k = 1; k < fine; ++k) {
      for (int i = 0; i < robots; ++i) {
        const int a = k / 2, b = (k + 1) / 2;  // the old nodes about new node k
        const double left = a >= 1 && a < n ? old[speed(n, a, i)] : 0.0;
        const double right = b >= 1 && b < n ? old[speed(n, b, i)] : 0.0;
        out[speed(fine, k, i)] = (k % 2 == 0 ? left : (left + right) / 2.0) / 2.0;
      }
    }
    for (int k = 0; k < n; ++k) {
      for (int j = 0; j < bounded; ++j) {
        const double first = old[accel(n, k, 0, j)], last = old[accel(n, k, 1, j)];
        const double mean = (first + last) / 2.0;
        out[accel(fine, 2 * k, 0, j)] = first / 2.0;
        out[accel(fine, 2 * k, 1, j)] = mean / 2.0;
        out[accel(fine, 2 * k + 1, 0, j)] = mean / 2.0;
        out[accel(fine, 2 * k + 1, 1, j)] = last / 2.0;
      }
    }
    return out;
  }

 private:
  // One nonlinear row: g = scale |f|^2 - S for a robot's rate f in s, g = scale |f|^2 / S - S for
  // its second derivative (`over`); jac[a] = df / d(local a), second[a][b] = d2f / d(local a)
  // d(local b) (lower triangle, a >= b) over the 8 local variables (theta, U_x, U_y, U_theta) of
  // the interval's nodes k and k + 1.
  struct Row {
    Vec2 f = Vec2::Zero();
    std::array<Vec2, 8> jac;
    std::array<std::array<Vec2, 8>, 8> second;
    double scale = 1.0;
    bool over = false;
    void Clear() {
      for (Vec2& v : jac) v.setZero();
      for (auto& line : second) {
        for (Vec2& v : line) v.setZero();
      }
    }
    double Value(double s) const { return scale * f.squaredNorm() * LocalFactor(s) - s; }
    double TimeDerivative(double s) const {
      return over ? -scale * f.squaredNorm() / (s * s) - 1.0 : -1.0;
    }
    double TimeSecondDerivative(double s) const {
      return over ? 2.0 * scale * f.squaredNorm() / (s * s * s) : 0.0;
    }
    // d/d(local) of g is 2 scale f.jac times LocalFactor; d2g/dS d(local) is f.jac times this.
    double LocalFactor(double s) const { return over ? 1.0 / s : 1.0; }
    double CrossFactor(double s) const { return over ? -2.0 * scale / (s * s) : 0.0; }
    void AddSecond(int a, int b, const Vec2& v) {
      if (a >= b) {
        second[a][b] += v;
      } else {
        second[b][a] += v;
      }
    }
  };

  // Robot i's velocity row at node k: f = (U_x, U_y) + U_theta R'(theta) q, locals 0..3.
  void SpeedRow(const Ipopt::Number* x, int k, int i, Row& r) const {
    r.Clear();
    const Vec2& q = p_.base.body[i];
    const double theta = x[Var(k, 2)], omega = x[Var(k, 5)];
    const Vec2 rq = Rotate(theta, q), dq = RotateDerivative(theta, q);
    r.f = Vec2(x[Var(k, 3)], x[Var(k, 4)]) + omega * dq;
    r.jac[0] = -omega * rq;
    r.jac[1] = Vec2(1, 0);
    r.jac[2] = Vec2(0, 1);
    r.jac[3] = dq;
    r.AddSecond(0, 0, -omega * dq);
    r.AddSecond(3, 0, -rq);
    r.scale = 1.0 / (p_.base.speed[i] * p_.base.speed[i]);
    r.over = false;
  }

  // Robot i's acceleration row at end `end` (0: node k, 1: node k + 1) of interval k:
  // f = (B_x, B_y) + B_theta R'(theta) q - omega^2 R(theta) q, theta and omega the end's, B the
  // interval's (U_k+1 - U_k) / h_k.
  void AccelRow(const Ipopt::Number* x, int k, int end, int i, Row& r) const {
    r.Clear();
    const Vec2& q = p_.base.body[i];
    const double h = H(k);
    const int node = k + end;
    const double theta = x[Var(node, 2)], omega = x[Var(node, 5)];
    const double b[3] = {(x[Var(k + 1, 3)] - x[Var(k, 3)]) / h,
                         (x[Var(k + 1, 4)] - x[Var(k, 4)]) / h,
                         (x[Var(k + 1, 5)] - x[Var(k, 5)]) / h};
    const Vec2 rq = Rotate(theta, q), dq = RotateDerivative(theta, q);
    r.f = Vec2(b[0], b[1]) + b[2] * dq - omega * omega * rq;
    const int th = 4 * end, om = 4 * end + 3;
    // In (theta_end, omega_end, B): df/dtheta = -B_theta R q - omega^2 R' q,
    // df/domega = -2 omega R q, df/dB = (e_x, e_y, R' q); B = (U_k+1 - U_k) / h.
    r.jac[th] = -b[2] * rq - omega * omega * dq;
    r.jac[1] = Vec2(-1 / h, 0);
    r.jac[2] = Vec2(0, -1 / h);
    r.jac[3] = -dq / h;
    r.jac[5] = Vec2(1 / h, 0);
    r.jac[6] = Vec2(0, 1 / h);
    r.jac[7] = dq / h;
    r.jac[om] += -2.0 * omega * rq;
    // d2f/dtheta2 = -B_theta R' q + omega^2 R q, d2f/dtheta domega = -2 omega R' q,
    // d2f/dtheta dB_theta = -R q, d2f/domega2 = -2 R q.
    r.AddSecond(th, th, -b[2] * dq + omega * omega * rq);
    r.AddSecond(th, om, -2.0 * omega * dq);
    r.AddSecond(th, 3, rq / h);
    r.AddSecond(th, 7, -rq / h);
    r.AddSecond(om, om, -2.0 * rq);
    r.scale = 1.0 / (p_.accel[i] * p_.accel[i]);
    r.over = true;
  }

  double H(int k) const { return guess_.s[k + 1] - guess_.s[k]; }
  static int Var(int k, int c) { return 1 + 6 * k + c; }
  // Local a of interval k: (theta, U_x, U_y, U_theta) of node k (a < 4) or k + 1.
  static int Local(int k, int a) { return Var(k + a / 4, 2 + a % 4); }
  static int DynamicsRow(int k, int c) { return 3 * k + c; }
  int SpeedRowIndex(int k, int i) const { return 3 * intervals_ + (k - 1) * robots_ + i; }
  int AccelRowIndex(int k, int end, int j) const {
    return 3 * intervals_ + robots_ * (intervals_ - 1) + (2 * k + end) * bounded_ + j;
  }

  const AccelScaled& p_;
  Motion guess_;
  std::vector<double> guess_multipliers_, multipliers_;
  double time_lower_;
  Clock::time_point deadline_;
  int intervals_, robots_, bounded_;
  bool timed_out_ = false, restoration_ = false;
  Ipopt::SolverReturn status_ = Ipopt::INTERNAL_ERROR;
  Motion solution_;
};

// The shortest rest-to-rest time of one robot alone over its straight distance d.
double RestToRest(double d, double v, double a) {
  if (!std::isfinite(a) || d >= v * v / a) return d / v + (std::isfinite(a) ? v / a : 0.0);
  return 2.0 * std::sqrt(d / a);
}

// The uniform mesh of `intervals` intervals, its first and last intervals halved again and again
// until the end ones are no longer than `first`: a ramp from rest of that share of the time is
// then resolved (a single uniform interval would lose half its length to a ramp much shorter).
std::vector<double> GradedMesh(int intervals, double first) {
  std::vector<double> s;
  const double h = 1.0 / intervals;
  std::vector<double> near_end;
  for (double x = h / 2.0; x >= first / 2.0 && near_end.size() < 40; x /= 2.0) {
    near_end.push_back(x);
  }
  s.push_back(0.0);
  s.insert(s.end(), near_end.rbegin(), near_end.rend());
  for (int k = 1; k < intervals; ++k) s.push_back(static_cast<double>(k) / intervals);
  for (double x : near_end) s.push_back(1.0 - x);
  s.push_back(1.0);
  return s;
}

// `mesh` with every interval halved.
std::vector<double> Split(const std::vector<double>& mesh) {
  std::vector<double> out;
  for (size_t k = 0; k + 1 < mesh.size(); ++k) {
    out.push_back(mesh[k]);
    out.push_back((mesh[k] + mesh[k + 1]) / 2.0);
  }
  out.push_back(mesh.back());
  return out;
}

// `m` itself on a finer mesh that contains its own (every new node on the same quadratic).
Motion Resampled(const Motion& m, const std::vector<double>& mesh) {
  Motion out;
  out.s = mesh;
  out.time = m.time;
  int k = 0;
  for (double x : mesh) {
    while (k + 1 < m.Intervals() && x >= m.s[k + 1]) ++k;
    const double tau = x - m.s[k];
    const std::array<double, 3> b = IntervalSecond(m, k);
    std::array<double, 6> n = m.node[k];
    if (x == m.s[k + 1]) {
      n = m.node[k + 1];
    } else if (tau != 0.0) {
      for (int c = 0; c < 3; ++c) {
        n[c] = m.node[k][c] + m.node[k][3 + c] * tau + b[c] * tau * tau / 2.0;
        n[3 + c] = m.node[k][3 + c] + b[c] * tau;
      }
    }
    out.node.push_back(n);
  }
  return out;
}

// The time the node constraints of `m` need (its own time ignored), at least `lower`.
double NodeTime(const AccelScaled& p, const Motion& m, double lower) {
  double t = lower;
  for (int k = 0; k < m.Intervals(); ++k) {
    const std::array<double, 3> b = IntervalSecond(m, k);
    for (size_t i = 0; i < p.base.body.size(); ++i) {
      const Vec2& q = p.base.body[i];
      t = std::max(t, RobotRate(q, m.node[k][2], &m.node[k][3]).norm() / p.base.speed[i]);
      if (!std::isfinite(p.accel[i])) continue;
      for (int end = 0; end < 2; ++end) {
        const std::array<double, 6>& n = m.node[k + end];
        t = std::max(t, std::sqrt(RobotSecond(q, n[2], n[5], b.data()).norm() / p.accel[i]));
      }
    }
  }
  return t;
}

// A first motion along `path` (poses at the nodes of a speeds-only motion, FeasibleTime's pace):
// the path followed at a pace that ramps up from rest and down to rest (a trapezoid in the
// speeds-only motion's time), at the time the node constraints need.
Motion AlongPath(const AccelScaled& p, const std::vector<Pose>& path,
                 const std::vector<double>& mesh, double lower) {
  std::vector<double> times;
  const double total = FeasibleTime(Unscaled(p.base), path, &times);
  double ramp = 0.0;  // the longest time a robot takes to reach its speed from rest
  for (int i : p.bounded) ramp = std::max(ramp, p.base.speed[i] / p.accel[i]);
  // The share r of the new time spent ramping up, as if the whole motion had one speed.
  const double time = ramp <= total ? total + ramp : 2.0 * std::sqrt(total * ramp);
  const double r = std::min(0.5, ramp / time), c = 1.0 / (1.0 - r);
  const auto pace = [&](double s, double* rate) {
    if (s < r) {
      *rate = c * s / r;
      return c * s * s / (2.0 * r);
    }
    if (s > 1.0 - r) {
      *rate = c * (1.0 - s) / r;
      return 1.0 - c * (1.0 - s) * (1.0 - s) / (2.0 * r);
    }
    *rate = c;
    return c * (s - r / 2.0);
  };
  const auto at = [&](double sigma) {
    const double t = std::clamp(sigma, 0.0, 1.0) * total;
    const auto upper = std::upper_bound(times.begin(), times.end(), t);
    const size_t j =
        std::min<size_t>(std::max<ptrdiff_t>(upper - times.begin(), 1) - 1, path.size() - 2);
    const double span = times[j + 1] - times[j];
    const double u = span > 0.0 ? std::clamp((t - times[j]) / span, 0.0, 1.0) : 1.0;
    return Interpolate(path[j], path[j + 1], u);
  };
  Motion m;
  m.s = mesh;
  for (double s : mesh) {
    double rate = 0.0;
    const double sigma = pace(s, &rate);
    const Pose pose = at(sigma);
    constexpr double kStep = 1e-6;
    const Pose ahead = at(sigma + kStep), behind = at(sigma - kStep);
    const double span = std::min(1.0, sigma + kStep) - std::max(0.0, sigma - kStep);
    const double f = rate / span;
    m.node.push_back({pose.position.x(), pose.position.y(), pose.theta,
                      (ahead.position.x() - behind.position.x()) * f,
                      (ahead.position.y() - behind.position.y()) * f,
                      (ahead.theta - behind.theta) * f});
  }
  m.node.front() = {
      path.front().position.x(), path.front().position.y(), path.front().theta, 0, 0, 0};
  m.node.back() = {path.back().position.x(), path.back().position.y(), path.back().theta, 0, 0, 0};
  m.time = std::max(time, NodeTime(p, m, lower)) * 1.01;
  return m;
}

struct AccelAttempt {
  Ipopt::SolverReturn status = Ipopt::INTERNAL_ERROR;
  Motion motion;  // its time the feasible one (the NLP's, slowed down as SlowDown says)
  double nlp_time = 0.0, feasible = std::numeric_limits<double>::infinity();
  int iterations = 0;
  Motion nlp;                       // the NLP's own solution (before slowing down)
  std::vector<double> multipliers;  // Ipopt's, one per row
  bool ok() const { return !motion.node.empty(); }
};

AccelAttempt SolveAccelOnce(Ipopt::IpoptApplication* app, const AccelScaled& p, const Motion& guess,
                            double lower, Clock::time_point deadline,
                            const std::vector<double>& multipliers = {}) {
  AccelAttempt a;
  if (app == nullptr) return a;
  if (Clock::now() > deadline) {
    a.status = Ipopt::CPUTIME_EXCEEDED;
    return a;
  }
  Ipopt::SmartPtr<AccelTranscription> nlp =
      new AccelTranscription(p, guess, lower, deadline, multipliers);
  const bool warm = !multipliers.empty();
  app->Options()->SetStringValue("warm_start_init_point", warm ? "yes" : "no");
  app->Options()->SetNumericValue("mu_init", warm ? kWarmMu : 0.1);
  const Ipopt::ApplicationReturnStatus rc = app->OptimizeTNLP(nlp);
  const Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app->Statistics();
  a.iterations = Ipopt::IsValid(stats) ? stats->IterationCount() : 0;
  a.status = nlp->timed_out()     ? Ipopt::CPUTIME_EXCEEDED
             : nlp->restoration() ? Ipopt::RESTORATION_FAILURE
                                  : nlp->status();
  if (rc == Ipopt::Solve_Succeeded || rc == Ipopt::Solved_To_Acceptable_Level) {
    a.motion = a.nlp = nlp->solution();
    a.multipliers = nlp->multipliers();
    a.nlp_time = a.motion.time;
    a.motion.time *= SlowDown(p, a.motion);
    a.feasible = a.motion.time;
  }
  return a;
}

std::string Format(const char* format, double a, double b = 0.0) {
  char text[120];
  std::snprintf(text, sizeof text, format, a, b);
  return text;
}

// One way round with accelerations: its motion, how the mesh ended, and the best lower estimate
// of its optimum (the rigorous bound, or the speeds-only relaxed time of the same way round).
struct AccelBranch {
  double turn = 0.0;
  double estimate = 0.0;
  AccelAttempt attempt;
  bool converged = false, pruned = false;
  double change = std::numeric_limits<double>::quiet_NaN();  // relative, over the last refinement
  std::string note;
};

// Solves `b` from `path` (or the straight motion where that fails) on the graded first mesh, then
// halves every interval until the feasible time changes by less than the tolerance, or is within
// it of the branch's lower estimate.
// `rival`, if not null, is the other way round's motion: this way is refined only if its first
// mesh's motion is faster (with no bound for this way above the rival, it is not ruled out, and
// the status stays 'local').
void SolveAccelBranch(Ipopt::IpoptApplication* app, const AccelScaled& p, double lower,
                      const std::vector<Pose>* path, const Options& options,
                      Clock::time_point deadline, const AccelAttempt* rival, AccelBranch& b,
                      int& iterations) {
  const Scaled& s = p.base;
  double ramp = std::numeric_limits<double>::infinity();
  for (int i : p.bounded) ramp = std::min(ramp, s.speed[i] / p.accel[i]);
  const double speed_time = path != nullptr ? FeasibleTime(Unscaled(s), *path) : lower;
  // The end intervals as short as the shortest ramp from rest, or a share of the tolerance.
  const double first = std::max(ramp / (speed_time + ramp), options.tolerance / 2.0);
  std::vector<double> mesh = GradedMesh(options.initial_intervals, first);
  if (static_cast<int>(mesh.size()) - 1 > options.max_intervals) {
    mesh = GradedMesh(options.initial_intervals, 1.0);
  }
  const std::vector<Pose> straight =
      Straight(s.start, s.goal, b.turn, std::max(options.initial_intervals, 16));
  AccelAttempt a;
  if (path != nullptr) {
    a = SolveAccelOnce(app, p, AlongPath(p, *path, mesh, lower), lower, deadline);
    iterations += a.iterations;
  }
  if (!a.ok()) {
    const Ipopt::SolverReturn first_status = a.status;
    a = SolveAccelOnce(app, p, AlongPath(p, straight, mesh, lower), lower, deadline);
    iterations += a.iterations;
    if (!a.ok()) {
      b.note = "no solution on the first mesh (" +
               (path != nullptr ? IpoptReason(first_status) + "; from a straight guess: " : "") +
               IpoptReason(a.status) + ")";
      return;
    }
  }
  b.attempt = a;
  if (rival != nullptr && a.feasible >= rival->feasible) {
    b.note = Format("not refined: its first mesh's motion (%.9g) is slower than the other way's",
                    a.feasible * s.time);
    return;
  }
  double last = a.feasible;
  while (true) {
    if (b.attempt.feasible - b.estimate <= options.tolerance * b.attempt.feasible) {
      b.converged = true;
      return;
    }
    const std::vector<double> finer = Split(b.attempt.motion.s);
    const int intervals = static_cast<int>(finer.size()) - 1;
    if (intervals > options.max_intervals) {
      b.note = std::isnan(b.change)
                   ? std::string("no refinement within max_intervals")
                   : Format(
                         "the mesh did not converge by max_intervals (the time changed by "
                         "%.2g over the last refinement)",
                         b.change);
      return;
    }
    const AccelAttempt& from = b.attempt;
    const std::vector<double> multipliers = AccelTranscription::HalvedMultipliers(
        from.multipliers, from.motion.Intervals(), static_cast<int>(s.body.size()),
        static_cast<int>(p.bounded.size()));
    AccelAttempt next =
        SolveAccelOnce(app, p, Resampled(from.nlp, finer), lower, deadline, multipliers);
    if (!next.ok()) {  // once more from the (feasible) slowed-down motion, cold
      iterations += next.iterations;
      next = SolveAccelOnce(app, p, Resampled(from.motion, finer), lower, deadline);
    }
    iterations += next.iterations;
    if (!next.ok()) {
      b.note = "refining to " + std::to_string(intervals) + " intervals failed (" +
               IpoptReason(next.status) + ")";
      return;
    }
    b.change = std::abs(next.feasible - last) / next.feasible;
    last = next.feasible;
    if (next.feasible <= b.attempt.feasible) b.attempt = std::move(next);
    if (b.change < options.tolerance) {
      b.converged = true;
      return;
    }
  }
}

Result SolveAccelerated(const Problem& problem, const Options& options) {
  AccelScaled p{Scale(problem), {}, {}};
  const Scaled& s = p.base;
  const double acceleration_unit = s.time * s.time / s.length;
  double speed_lower = 0.0, lower = 0.0;
  for (size_t i = 0; i < s.body.size(); ++i) {
    p.accel.push_back(problem.accel[i] * acceleration_unit);
    if (std::isfinite(p.accel[i])) p.bounded.push_back(static_cast<int>(i));
    const double d = (Place(s.goal, s.body[i]) - Place(s.start, s.body[i])).norm();
    speed_lower = std::max(speed_lower, d / s.speed[i]);
    lower = std::max(lower, RestToRest(d, s.speed[i], p.accel[i]));
  }
  Result result;
  const std::lock_guard<std::mutex> turn_of_this_solve(MumpsMutex());
  const Clock::time_point deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(
                         std::chrono::duration<double>(options.max_seconds));
  const Ipopt::SmartPtr<Ipopt::IpoptApplication> application = NewApplication(options);
  Ipopt::IpoptApplication* const app = Ipopt::GetRawPtr(application);
  // The speeds-only motions of both ways round: the paths the accelerated motions start from, and
  // their relaxed times, which bound each way's optimum with accelerations too (as far as the
  // speeds-only optimum is global, as its own status 'optimal' says).
  const std::vector<Branch> speeds =
      SpeedBranches(app, s, speed_lower, options, deadline, result.iterations);
  std::vector<AccelBranch> branches;
  branches.reserve(speeds.size());
  const AccelBranch* best = nullptr;
  for (const Branch& sb : speeds) {
    AccelBranch& b = branches.emplace_back();
    b.turn = sb.turn;
    const Attempt& sa = sb.attempt;
    const bool converged = !sa.path.empty() && sa.relaxed <= sa.feasible * (1 + 1e-9);
    b.estimate = converged ? std::max(lower, sa.relaxed) : lower;
    if (best != nullptr && b.estimate >= best->attempt.feasible * (1 - options.tolerance)) {
      b.pruned = true;
      b.note = "pruned: its lower estimate is above the other way's motion, within the tolerance";
      continue;
    }
    SolveAccelBranch(app, p, lower, sa.path.empty() ? nullptr : &sa.path, options, deadline,
                     best != nullptr ? &best->attempt : nullptr, b, result.iterations);
    if (b.attempt.ok() && (best == nullptr || b.attempt.feasible < best->attempt.feasible)) {
      best = &b;
    }
  }
  std::string notes;
  for (const AccelBranch& b : branches) {
    if (b.note.empty() || (&b == best && b.converged)) continue;
    notes += std::string(b.turn > 0 ? "counterclockwise" : "clockwise") + ": " + b.note + "; ";
  }
  if (!notes.empty()) notes.resize(notes.size() - 2);
  result.lower_bound = lower * s.time;
  if (best == nullptr) {
    result.status = Status::kFailed;
    result.message = "Ipopt found no motion: " + notes;
    return result;
  }
  const AccelAttempt& a = best->attempt;
  const double gap = std::max(0.0, (a.feasible - best->estimate) / a.feasible);
  bool certified = gap <= options.tolerance;
  for (const AccelBranch& b : branches) {
    if (&b != best && b.estimate < a.feasible * (1 - options.tolerance)) certified = false;
  }
  result.status = certified ? Status::kOptimal : Status::kLocal;
  result.time = a.feasible * s.time;
  result.relaxed_time = a.nlp_time * s.time;
  result.intervals = a.motion.Intervals();
  result.counterclockwise = best->turn > 0;
  result.pivot = s.centre * s.length;
  const double rate_unit = s.length / (a.motion.time * s.time);
  for (int k = 0; k <= result.intervals; ++k) {
    const std::array<double, 6>& n = a.motion.node[k];
    const Pose node{Vec2(n[0], n[1]), n[2]};
    result.path.push_back(s.Unscale(node));
    result.node_time.push_back(a.motion.s[k] * result.time);
    result.rate.push_back(Pose{Vec2(n[3], n[4]) * rate_unit, n[5] / (a.motion.time * s.time)});
  }
  result.node_time.back() = result.time;
  std::string text = Format("%.0f intervals, ", result.intervals);
  if (certified) {
    text += Format("within %.2g of the lower estimate %.9g", gap, best->estimate * s.time);
  } else if (best->converged) {
    text += Format("the mesh converged: the time changed by %.2g over the last refinement",
                   best->change);
    text += Format(" (%.2g above the lower estimate %.9g)", gap, best->estimate * s.time);
  } else {
    text += Format("%.2g above the lower estimate %.9g", gap, best->estimate * s.time);
  }
  text +=
      Format(", NLP time %.9g, slowed down by %.3g", result.relaxed_time, a.feasible / a.nlp_time);
  result.message = text + (notes.empty() ? "" : "; " + notes);
  return result;
}

}  // namespace

Pose PoseAt(const Result& r, double t) {
  if (r.rate.size() != r.path.size() || r.path.size() < 2) {
    throw std::invalid_argument("collocation: PoseAt needs an accelerated motion");
  }
  const double total = r.node_time.back();
  if (t >= total) return r.path.back();
  t = std::max(t, 0.0);
  const auto upper = std::upper_bound(r.node_time.begin(), r.node_time.end(), t);
  const size_t k =
      std::min<size_t>(std::max<ptrdiff_t>(upper - r.node_time.begin(), 1) - 1, r.path.size() - 2);
  const double span = r.node_time[k + 1] - r.node_time[k], tau = t - r.node_time[k];
  const Pose &from = r.path[k], &rate = r.rate[k], &next = r.rate[k + 1];
  const Vec2 acceleration = (next.position - rate.position) / span;
  const double angular = (next.theta - rate.theta) / span;
  const Vec2 pivot = from.position + Rotate(from.theta, r.pivot) + rate.position * tau +
                     acceleration * (tau * tau / 2.0);
  const double theta = from.theta + rate.theta * tau + angular * tau * tau / 2.0;
  return Pose{pivot - Rotate(theta, r.pivot), theta};
}

DerivativeErrors CheckAcceleratedDerivatives(const Problem& problem, int intervals, unsigned seed) {
  AccelScaled p{Scale(problem), {}, {}};
  const double unit = p.base.time * p.base.time / p.base.length;
  for (size_t i = 0; i < p.base.body.size(); ++i) {
    p.accel.push_back(problem.accel.at(i) * unit);
    if (std::isfinite(p.accel[i])) p.bounded.push_back(static_cast<int>(i));
  }
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  // A mesh of unequal intervals, and a point with every variable away from zero.
  Motion m;
  m.s = {0.0};
  for (int k = 0; k < intervals; ++k) m.s.push_back(m.s.back() + 1.0 + 0.5 * u(rng));
  for (double& x : m.s) x /= m.s.back();
  m.node.assign(intervals + 1, {});
  for (auto& n : m.node) {
    for (double& x : n) x = 2.0 * u(rng);
  }
  m.time = 2.0 + u(rng);
  AccelTranscription nlp(p, m, 1.0, Clock::time_point::max());
  Ipopt::Index n = 0, rows = 0, nnz_jac = 0, nnz_h = 0;
  Ipopt::TNLP::IndexStyleEnum style = Ipopt::TNLP::C_STYLE;
  nlp.get_nlp_info(n, rows, nnz_jac, nnz_h, style);
  std::vector<double> x(n);
  nlp.get_starting_point(n, true, x.data(), false, nullptr, nullptr, rows, false, nullptr);
  std::vector<Ipopt::Index> jr(nnz_jac), jc(nnz_jac), hr(nnz_h), hc(nnz_h);
  nlp.eval_jac_g(n, x.data(), true, rows, nnz_jac, jr.data(), jc.data(), nullptr);
  nlp.eval_h(n, x.data(), true, 1.0, rows, nullptr, true, nnz_h, hr.data(), hc.data(), nullptr);
  std::vector<double> lambda(rows);
  for (double& l : lambda) l = u(rng);
  // The exact Jacobian and Hessian, dense.
  const auto jacobian = [&](const std::vector<double>& at) {
    std::vector<double> values(nnz_jac), dense(static_cast<size_t>(rows) * n, 0.0);
    nlp.eval_jac_g(n, at.data(), true, rows, nnz_jac, nullptr, nullptr, values.data());
    for (int e = 0; e < nnz_jac; ++e) dense[static_cast<size_t>(jr[e]) * n + jc[e]] += values[e];
    return dense;
  };
  const std::vector<double> jac = jacobian(x);
  std::vector<double> hv(nnz_h), hess(static_cast<size_t>(n) * n, 0.0);
  nlp.eval_h(n, x.data(), true, 1.0, rows, lambda.data(), true, nnz_h, nullptr, nullptr, hv.data());
  for (int e = 0; e < nnz_h; ++e) {
    hess[static_cast<size_t>(hr[e]) * n + hc[e]] += hv[e];
    if (hr[e] != hc[e]) hess[static_cast<size_t>(hc[e]) * n + hr[e]] += hv[e];
  }
  DerivativeErrors errors;
  constexpr double kStep = 1e-6;
  std::vector<double> g_plus(rows), g_minus(rows);
  for (int v = 0; v < n; ++v) {
    std::vector<double> plus = x, minus = x;
    plus[v] += kStep;
    minus[v] -= kStep;
    nlp.eval_g(n, plus.data(), true, rows, g_plus.data());
    nlp.eval_g(n, minus.data(), true, rows, g_minus.data());
    for (int r = 0; r < rows; ++r) {
      const double fd = (g_plus[r] - g_minus[r]) / (2.0 * kStep);
      const double exact = jac[static_cast<size_t>(r) * n + v];
      errors.jacobian = std::max(errors.jacobian, std::abs(fd - exact) / (1.0 + std::abs(exact)));
    }
    const std::vector<double> jp = jacobian(plus), jm = jacobian(minus);
    for (int w = 0; w < n; ++w) {
      double fd = 0.0;
      for (int r = 0; r < rows; ++r) {
        fd += lambda[r] * (jp[static_cast<size_t>(r) * n + w] - jm[static_cast<size_t>(r) * n + w]);
      }
      fd /= 2.0 * kStep;
      const double exact = hess[static_cast<size_t>(v) * n + w];
      errors.hessian = std::max(errors.hessian, std::abs(fd - exact) / (1.0 + std::abs(exact)));
    }
  }
  return errors;
}

Result Solve(const Problem& problem, const Options& options) {
  if (problem.body.size() < 2 || problem.speed.size() != problem.body.size()) {
    throw std::invalid_argument("collocation: give at least two points and one speed for each");
  }
  for (double v : problem.speed) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      throw std::invalid_argument("collocation: every speed must be positive and finite");
    }
  }
  // At least 4 intervals: no interval then turns by 2 pi (4 pi / N), where the fixed point of a
  // displacement is undefined.
  if (!(options.initial_intervals >= 4 && options.max_intervals >= options.initial_intervals &&
        options.tolerance > 0.0 && options.max_seconds > 0.0)) {
    throw std::invalid_argument("collocation: bad mesh options");
  }
  if (!problem.accel.empty()) {
    if (problem.accel.size() != problem.body.size()) {
      throw std::invalid_argument("collocation: give one acceleration for each point, or none");
    }
    for (double a : problem.accel) {
      if (!(a > 0.0)) {  // NaN too; +infinity is a robot without a bound
        throw std::invalid_argument(
            "collocation: every acceleration must be positive (+infinity: unbounded)");
      }
    }
    if (std::any_of(problem.accel.begin(), problem.accel.end(),
                    [](double a) { return std::isfinite(a); })) {
      return SolveAccelerated(problem, options);
    }
  }
  const Scaled s = Scale(problem);
  Result result;
  for (size_t i = 0; i < s.body.size(); ++i) {
    const Vec2 from = Place(s.start, s.body[i]), to = Place(s.goal, s.body[i]);
    result.lower_bound = std::max(result.lower_bound, (to - from).norm() / s.speed[i]);
  }
  // Ipopt's linear solver, MUMPS, is not thread-safe: two solves at once in one process corrupt
  // its state and end the process (exit status 0, "PB allocation in DMUMPS_LOAD_INIT"). A sweep
  // runs points in parallel, so the solves of this process take turns, the application (whose
  // destruction ends its MUMPS instance) included; the time budget starts with the turn.
  const std::lock_guard<std::mutex> turn_of_this_solve(MumpsMutex());
  const Clock::time_point deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(
                         std::chrono::duration<double>(options.max_seconds));
  const Ipopt::SmartPtr<Ipopt::IpoptApplication> application = NewApplication(options);
  Ipopt::IpoptApplication* const app = Ipopt::GetRawPtr(application);
  std::vector<Branch> branches =
      SpeedBranches(app, s, result.lower_bound, options, deadline, result.iterations);
  const Branch* best = nullptr;
  for (const Branch& b : branches) {
    if (b.attempt.path.empty()) continue;
    if (best == nullptr || b.attempt.feasible < best->attempt.feasible) best = &b;
  }
  std::string notes;
  for (const Branch& b : branches) {
    if (b.note.empty()) continue;
    notes += std::string(b.turn > 0 ? "counterclockwise" : "clockwise") + ": " + b.note + "; ";
  }
  if (best == nullptr) {
    result.status = Status::kFailed;
    result.message = "Ipopt found no motion: " + notes.substr(0, notes.size() - 2);
    return result;
  }
  const Attempt& a = best->attempt;
  result.intervals = static_cast<int>(a.path.size()) - 1;
  const double gap = Gap(a, result.lower_bound);
  bool closed = gap <= options.tolerance;
  // The other way's class may still hold a faster motion if its relaxed time is below this one;
  // not if this one is within the tolerance of the lower bound, which no motion beats.
  const bool near_bound = a.feasible - result.lower_bound <= options.tolerance * a.feasible;
  for (const Branch& b : branches) {
    if (&b == best || b.pruned || near_bound) continue;
    if (b.attempt.path.empty() || b.attempt.relaxed < a.feasible * (1 - options.tolerance)) {
      closed = false;
    }
  }
  result.status = closed ? Status::kOptimal : Status::kLocal;
  result.time = a.feasible * s.time;
  result.relaxed_time = a.relaxed * s.time;
  result.lower_bound *= s.time;
  result.counterclockwise = best->turn > 0;
  for (const Pose& p : a.path) result.path.push_back(s.Unscale(p));
  FeasibleTime(Unscaled(s), a.path, &result.node_time);
  for (double& t : result.node_time) t *= s.time;
  char text[160];
  std::snprintf(text, sizeof text, "%d intervals, relaxed time %.9g, gap %.2g", result.intervals,
                result.relaxed_time, gap);
  result.message = text;
  if (!notes.empty()) result.message += "; " + notes.substr(0, notes.size() - 2);
  return result;
}

}  // namespace ladder::collocation
