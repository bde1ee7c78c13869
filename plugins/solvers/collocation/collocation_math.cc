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
        for (int a = 0; a < 6; ++a) {
          for (int b = 0; b <= a; ++b) {
            rows[e] = BlockVar(k, a);
            cols[e++] = BlockVar(k, b);
          }
        }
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
      for (int a = 0; a < 6; ++a) {
        for (int b = 0; b <= a; ++b) values[e++] = block[a][b];
      }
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
  const Scaled s = Scale(problem);
  Result result;
  for (size_t i = 0; i < s.body.size(); ++i) {
    const Vec2 from = Place(s.start, s.body[i]), to = Place(s.goal, s.body[i]);
    result.lower_bound = std::max(result.lower_bound, (to - from).norm() / s.speed[i]);
  }
  // The payload may turn either way to its goal: each way is a homotopy class of its own. The
  // shorter way is solved and refined first. The other way is not solved at all when that motion
  // is within the tolerance of the lower bound (no motion of any class is faster than the bound),
  // and is refined only while its relaxed time on the first mesh (a bound for its class) is below
  // the first way's motion by more than the tolerance: either way, the first way's motion is then
  // within the tolerance of the other class's optimum, as the status 'optimal' says.
  const double turn = std::remainder(s.goal.theta - s.start.theta, 2.0 * M_PI);
  // Ipopt's linear solver, MUMPS, is not thread-safe: two solves at once in one process corrupt
  // its state and end the process (exit status 0, "PB allocation in DMUMPS_LOAD_INIT"). A sweep
  // runs points in parallel, so the solves of this process take turns, the application (whose
  // destruction ends its MUMPS instance) included; the time budget starts with the turn.
  static std::mutex mumps;
  const std::lock_guard<std::mutex> turn_of_this_solve(mumps);
  const Clock::time_point deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(
                         std::chrono::duration<double>(options.max_seconds));
  const Ipopt::SmartPtr<Ipopt::IpoptApplication> application = NewApplication(options);
  Ipopt::IpoptApplication* const app = Ipopt::GetRawPtr(application);
  std::vector<Branch> branches;
  branches.reserve(2);
  const auto first_mesh = [&](Branch& b) {
    b.attempt = SolveOnce(app, s, Straight(s.start, s.goal, b.turn, options.initial_intervals),
                          result.lower_bound, deadline);
    result.iterations += b.attempt.iterations;
    if (b.attempt.path.empty()) {  // once more on a mesh twice as fine
      const Ipopt::SolverReturn first = b.attempt.status;
      b.attempt =
          SolveOnce(app, s, Straight(s.start, s.goal, b.turn, 2 * options.initial_intervals),
                    result.lower_bound, deadline);
      result.iterations += b.attempt.iterations;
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
    Refine(app, s, result.lower_bound, options, deadline, shorter, result.iterations);
  }
  if (turn != 0.0) {
    Branch& longer = branches.emplace_back();
    longer.turn = other;
    if (!shorter.attempt.path.empty() &&
        shorter.attempt.feasible * (1 - options.tolerance) <= result.lower_bound) {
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
          Refine(app, s, result.lower_bound, options, deadline, longer, result.iterations);
        }
      }
    }
  }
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
