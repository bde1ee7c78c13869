// Reference solver: the time-optimal motion of Chen, Suzuki and Yamashita (paper section 2,
// Theorems 1 and 2) for any instance, under the constraint that each robot's speed is 0 or v.
//
// The instance is reduced to the paper's frame (docs/reference-solver.md section 3): the robot
// that travels farther is B, B goes from the origin along +x, angles alpha and beta of A - B at
// start and goal. Both senses of rotation are tried (clockwise by mirroring y -> -y); the faster
// feasible one wins. A Theorem 2 solution (c, delta) is accepted only after integrating equations
// (9)-(11) shows that it ends at the goal, keeps both speeds at v and the ladder length at l;
// otherwise the answer is "unsolved" with the residuals. The solver never returns a guess.
#include <gsl/gsl_errno.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <mutex>
#include <numbers>
#include <sstream>
#include <string>

#include "chen_math.h"
#include "ladder/plugin.h"

namespace ladder::chen {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The plane seen from the paper's frame of one sense of rotation.
struct Frame {
  Vec2 origin = Vec2::Zero();  // world position of the paper's B at the start
  Vec2 ex = Vec2::UnitX();     // world directions of the frame's axes (a rotation of the world's)
  Vec2 ey = Vec2::UnitY();
  double scale = 1.0;     // l: world length of one ladder unit
  bool swapped = false;   // the instance's A plays the paper's B
  bool mirrored = false;  // clockwise sense: frame y is -y
  Vec2 ToWorld(const Vec2& p) const {
    const double y = mirrored ? -p.y() : p.y();
    return origin + scale * (p.x() * ex + y * ey);
  }
};

std::string Number(double v, int digits = 10) {
  std::ostringstream s;
  s.precision(digits);
  s << v;
  return s.str();
}

struct Candidate {
  ladder_solution_status status = LADDER_SOLUTION_UNSOLVED;
  double time = std::numeric_limits<double>::infinity();  // ladder units
  Extremal extremal;
  double a = 0.0, b = 0.0;
  bool mirrored = false;
  MotionCheck check;
};

}  // namespace

class ChenOptimalSolver {
 public:
  static constexpr const char* kName = "chen_optimal";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription =
      "Time-optimal motion of Chen, Suzuki, Yamashita (Theorems 1, 2), speed 0 or v, validated";
  static constexpr ParamSpec kParams[] = {DoubleParam(
      "end_tolerance", 1e-6, 1e-16, 1e-2,
      "a (c, delta) is accepted if the integrated motion ends at the goal, keeps both speeds at v "
      "and the length at l to within this (ladder units)")};

  explicit ChenOptimalSolver(const ParamValues& params)
      : tolerance_(params.Double("end_tolerance")) {
    // GSL's default handler aborts the process on a domain error; every call here checks the
    // returned status instead. The handler is process-wide, so it is set once.
    static std::once_flag once;
    std::call_once(once, [] { gsl_set_error_handler_off(); });
  }

  Solution Solve(const Instance& instance, const TrajectorySink& sink) const {
    Solution out;
    out.c = kNaN;
    out.delta = kNaN;
    if (const std::string problem = CheckInstance(instance); !problem.empty()) {
      out.status = LADDER_SOLUTION_UNSOLVED;
      out.optimal_time = kNaN;
      out.message = "unsolved: " + problem;
      return out;
    }
    const double l = instance.ladder_length;
    const double time_scale = l / instance.max_speed;

    // Label the robots so that B travels farther (paper: |BB'| >= |AA'|).
    Frame frame;
    frame.scale = l;
    frame.swapped =
        (instance.a_goal - instance.a_start).norm() > (instance.b_goal - instance.b_start).norm();
    const Vec2 pa = frame.swapped ? instance.b_start : instance.a_start;
    const Vec2 pb = frame.swapped ? instance.a_start : instance.b_start;
    const Vec2 ga = frame.swapped ? instance.b_goal : instance.a_goal;
    const Vec2 gb = frame.swapped ? instance.a_goal : instance.b_goal;
    out.b_is_robot_b = !frame.swapped;
    const Vec2 travel = gb - pb;
    const double L = travel.norm() / l;
    frame.origin = pb;
    frame.ex = L > 0.0 ? Vec2(travel / travel.norm()) : Vec2(1.0, 0.0);
    frame.ey = Vec2(-frame.ex.y(), frame.ex.x());
    auto angle = [&](const Vec2& d) { return std::atan2(d.dot(frame.ey), d.dot(frame.ex)); };
    const double alpha = angle(pa - pb);
    const double beta = angle(ga - gb);
    const double turn = std::remainder(beta - alpha, 2.0 * kPi);

    if (std::abs(turn) < 1e-12) {  // Theorem 1, case 1: a translation
      out.status = LADDER_SOLUTION_TRANSLATION;
      out.optimal_time = L * time_scale;
      out.message = "alpha = beta: both robots go straight, time L/v";
      if (sink.wanted()) {
        EmitLine(frame, alpha, L, time_scale, sink);
      }
      return out;
    }

    std::array<Candidate, 2> senses;
    std::string notes;
    // The fastest motion that was found but failed its check: a slower accepted motion cannot be
    // called optimal while a faster candidate is unexplained.
    double fastest_rejected = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 2; ++k) {
      Candidate& cand = senses[k];
      cand.mirrored = k == 1;
      cand.a = cand.mirrored ? -alpha : alpha;
      const double b0 = cand.mirrored ? -beta : beta;
      double gap = std::fmod(b0 - cand.a, 2.0 * kPi);
      if (gap <= 0.0) gap += 2.0 * kPi;
      cand.b = cand.a + gap;  // b in (a, a + 2 pi): the ladder turns counterclockwise
    }
    // Nothing beats the lower bound: if Theorem 1 holds in either sense, Theorem 2 is not needed.
    const bool lower_bound_attained =
        Theorem1Holds(senses[0].a, senses[0].b, L) || Theorem1Holds(senses[1].a, senses[1].b, L);
    for (Candidate& cand : senses) {
      const char* sense = cand.mirrored ? "clockwise" : "counterclockwise";
      if (lower_bound_attained && !Theorem1Holds(cand.a, cand.b, L)) continue;
      if (Theorem1Holds(cand.a, cand.b, L)) {
        cand.check = SampleTheorem1(cand.a, cand.b, L, 0.0, nullptr);
        if (Accepted(cand.check)) {
          cand.status = LADDER_SOLUTION_THEOREM1;
          cand.time = L;
        } else {
          fastest_rejected = std::min(fastest_rejected, L);
          notes += std::string(sense) + ": Theorem 1 motion failed its check (" +
                   Residuals(cand.check) + "); ";
        }
        continue;
      }
      std::vector<Extremal> extremals;
      try {
        extremals = FindExtremals(cand.a, cand.b, L);
      } catch (const std::domain_error& e) {
        notes += std::string(sense) + ": " + e.what() + "; ";
      }
      if (extremals.empty()) {
        notes += std::string(sense) + ": no solution (c, delta) of equations (12)-(13) found";
        // Turning through the direction of travel (theta = 0 or pi) over a long distance, the
        // optimal motion glides along the ladder's own axis for most of the way: 1 - c is then
        // exponentially small in L, beyond what double precision resolves once L is long.
        const bool passes_axis =
            std::floor(cand.b / kPi) > std::floor(cand.a / kPi) || std::fmod(cand.a, kPi) == 0.0;
        if (passes_axis) {
          notes += " (the ladder turns through the direction of travel over L = " + Number(L) +
                   " ladder lengths; such motions glide along the ladder's axis with 1 - c "
                   "exponentially small in L, beyond double precision for long L)";
        }
        notes += "; ";
      }
      for (const Extremal& e : extremals) {
        const MotionCheck check = IntegrateTheorem2(e, cand.a, cand.b, L, 0.0, nullptr);
        if (Accepted(check)) {
          cand.status = LADDER_SOLUTION_THEOREM2;
          // B travels L at speed 1, so no motion takes less than L; equation (14) can come out
          // below it by rounding (about 1e-9 relative) when c is within 1e-9 of 1.
          cand.time = std::max(e.time, L);
          cand.extremal = e;
          cand.check = check;
          break;
        }
        fastest_rejected = std::min(fastest_rejected, e.time);
        notes += std::string(sense) + ": c = " + Number(e.c) + ", delta = " + Number(e.delta) +
                 " (time " + Number(e.time * time_scale) + ") rejected (" + Residuals(check) +
                 "); ";
      }
    }

    const Candidate* best = nullptr;
    for (const Candidate& c : senses) {
      if (c.status == LADDER_SOLUTION_UNSOLVED) continue;
      if (best == nullptr || c.time < best->time ||
          (c.time == best->time && c.status == LADDER_SOLUTION_THEOREM1)) {
        best = &c;
      }
    }
    // A sense with no accepted motion cannot be faster than max(L, turn / 2): B travels L at
    // speed 1, and the ladder turns at most at 2 v / l. If it could be, the other sense's motion
    // is not known to be optimal.
    for (const Candidate& c : senses) {
      if (best == nullptr || c.status != LADDER_SOLUTION_UNSOLVED) continue;
      const double bound = std::max(L, 0.5 * (c.b - c.a));
      if (bound < best->time) {
        notes = std::string(c.mirrored ? "clockwise" : "counterclockwise") +
                " sense unsolved and possibly faster (its lower bound " +
                Number(bound * time_scale) + " is below the other sense's " +
                Number(best->time * time_scale) + "); " + notes;
        best = nullptr;
      }
    }
    if (best != nullptr && best->time > fastest_rejected) {
      notes = "a faster candidate than the accepted one (time " + Number(best->time * time_scale) +
              ") failed its check; " + notes;
      best = nullptr;
    }
    if (best == nullptr) {
      out.status = LADDER_SOLUTION_UNSOLVED;
      out.optimal_time = kNaN;
      out.message = "unsolved: " + notes.substr(0, notes.size() >= 2 ? notes.size() - 2 : 0);
      return out;
    }
    frame.mirrored = best->mirrored;
    out.status = best->status;
    out.optimal_time = best->time * time_scale;
    out.counterclockwise = !best->mirrored;
    if (best->status == LADDER_SOLUTION_THEOREM2) {
      out.c = best->extremal.c;
      out.delta = best->extremal.delta;
      out.message = "Theorem 2, c = " + Number(out.c) + ", delta = " + Number(out.delta) +
                    "; integrated motion: " + Residuals(best->check);
    } else {
      out.message =
          "Theorem 1: the lower bound L/v is attained; motion check: " + Residuals(best->check);
    }
    if (sink.wanted()) {
      const FrameSampler emit = [&](double t, const Vec2& a, const Vec2& b) {
        const Vec2 wa = frame.ToWorld(a), wb = frame.ToWorld(b);
        sink(t * time_scale, frame.swapped ? wb : wa, frame.swapped ? wa : wb);
      };
      const double dt = sink.sample_dt() / time_scale;
      if (best->status == LADDER_SOLUTION_THEOREM2) {
        IntegrateTheorem2(best->extremal, best->a, best->b, L, dt, &emit);
      } else {
        SampleTheorem1(best->a, best->b, L, dt, &emit);
      }
    }
    return out;
  }

 private:
  // The engine checks instances before any plugin sees them; a solver called through the ABI by
  // other code still refuses what it cannot mean.
  static std::string CheckInstance(const Instance& i) {
    const double values[] = {i.a_start.x(),   i.a_start.y(), i.b_start.x(), i.b_start.y(),
                             i.a_goal.x(),    i.a_goal.y(),  i.b_goal.x(),  i.b_goal.y(),
                             i.ladder_length, i.max_speed};
    for (double v : values) {
      if (!std::isfinite(v)) return "the instance has a non-finite number";
    }
    if (i.ladder_length <= 0.0 || i.max_speed <= 0.0) {
      return "ladder_length and max_speed must be positive";
    }
    const double start = (i.a_start - i.b_start).norm(), goal = (i.a_goal - i.b_goal).norm();
    if (std::abs(start - i.ladder_length) > 1e-6 * i.ladder_length ||
        std::abs(goal - i.ladder_length) > 1e-6 * i.ladder_length) {
      return "|AB| = " + Number(start) + " and |A'B'| = " + Number(goal) +
             " must both equal the ladder length " + Number(i.ladder_length);
    }
    return "";
  }

  bool Accepted(const MotionCheck& c) const {
    return c.failure.empty() && c.end_error <= tolerance_ && c.speed_error <= tolerance_ &&
           c.length_error <= tolerance_;
  }

  static std::string Residuals(const MotionCheck& c) {
    if (!c.failure.empty()) return c.failure;
    return "end error " + Number(c.end_error, 3) + ", speed error " + Number(c.speed_error, 3) +
           ", length error " + Number(c.length_error, 3);
  }

  // A translation: both robots straight at speed v.
  static void EmitLine(const Frame& frame, double alpha, double L, double time_scale,
                       const TrajectorySink& sink) {
    const double dt = sink.sample_dt() / time_scale;
    const long count = dt > 0.0 ? static_cast<long>(std::floor(L / dt)) : 0;
    for (long i = 0; i <= count + 1; ++i) {
      const double t = std::min(L, static_cast<double>(i) * dt);
      if (i > 0 && t <= std::min(L, static_cast<double>(i - 1) * dt)) break;
      const Vec2 b(t, 0.0), a = b + Vec2(std::cos(alpha), std::sin(alpha));
      const Vec2 wa = frame.ToWorld(a), wb = frame.ToWorld(b);
      sink(t * time_scale, frame.swapped ? wb : wa, frame.swapped ? wa : wb);
    }
  }

  double tolerance_;
};

}  // namespace ladder::chen

LADDER_EXPORT_SOLVER(ladder::chen::ChenOptimalSolver)
