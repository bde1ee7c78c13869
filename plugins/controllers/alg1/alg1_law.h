// ALG1's velocity law (paper section 3; docs/model.md section 4), shared with ALG2, which is
// defined as an extension of it. Header-only so both plugins compute bit-identical vectors.
#ifndef LADDER_PLUGINS_ALG1_LAW_H_
#define LADDER_PLUGINS_ALG1_LAW_H_

#include <cmath>
#include <cstddef>

#include "ladder/plugin.h"

namespace ladder::alg1 {

/// The slow-down factor x^s of ALG1, for x = d_R / d_Q in [0, 1). Integer exponents up to 16
/// (the paper's s = 0, 1, 2, 3, 4) use repeated squaring instead of std::pow: the same function
/// to within about 2s ulps (each squaring doubles the relative error), and about ten times faster
/// in the step loop (tests/bench/slow_down_bench).
class SlowDown {
 public:
  explicit SlowDown(double s)
      : s_(s), integer_(s >= 0.0 && s <= 16.0 && s == std::floor(s)), n_(static_cast<int>(s)) {}

  double operator()(double x) const {
    if (!integer_) return std::pow(x, s_);
    double result = 1.0, base = x;
    for (int n = n_; n > 0; n >>= 1) {
      if (n & 1) result *= base;
      base *= base;
    }
    return result;
  }

 private:
  double s_;
  bool integer_;
  int n_;
};

/// ALG1's target velocity for robot R whose partner is Q, before the arrival rule: towards g_R
/// at speed v if d_R >= d_Q, else v (d_R / d_Q)^s; zero if d_R = 0. `to_goal` = g_R - p_R,
/// `d_r` = |to_goal|, `d_q` = |g_Q - p_Q|. `speed` receives the commanded speed (exactly v for
/// the robot farther from its goal).
inline Vec2 Velocity(const Vec2& to_goal, double d_r, double d_q, const SlowDown& slow_down,
                     double v, double* speed) {
  if (d_r == 0.0) {
    *speed = 0.0;
    return Vec2::Zero();
  }
  *speed = d_r >= d_q ? v : v * slow_down(d_r / d_q);
  return to_goal * (*speed / d_r);
}

/// The same law for robots of different speeds (docs/capabilities.md; the project's
/// generalisation, not the paper's): robot R compares times to goal, t = d / v, instead of
/// distances, and slows by (t_R / t_Q)^s when it would arrive first. At v_r == v_q it is the
/// paper's law above, bit for bit.
inline Vec2 Velocity(const Vec2& to_goal, double d_r, double d_q, double v_r, double v_q,
                     const SlowDown& slow_down, double* speed) {
  if (v_r == v_q) return Velocity(to_goal, d_r, d_q, slow_down, v_r, speed);
  if (d_r == 0.0) {
    *speed = 0.0;
    return Vec2::Zero();
  }
  const double t_r = d_r / v_r, t_q = d_q / v_q;
  *speed = t_r >= t_q ? v_r : v_r * slow_down(t_r / t_q);
  return to_goal * (*speed / d_r);
}

/// The robot ALG1 of n robots compares robot `self` with (docs/model.md section 12; the project's
/// generalisation): the other robot with the longest time to its goal, d_j / v_j (the lowest
/// index among equals), so that robot `self` slows exactly when it would arrive before every
/// other. At n = 2 it is the partner.
struct Lagging {
  size_t index = 0;
  double distance = 0.0;  ///< |g_j - p_j|
  double speed = 0.0;     ///< v_j
};

/// The robot Lagging describes, among robots 0 .. n - 1 but `self` (self = n leaves none out),
/// from their distances to goal and speeds (`distance(j)`, `speed(j)`).
template <typename Distance, typename Speed>
Lagging LaggingOther(size_t n, size_t self, const Distance& distance, const Speed& speed) {
  Lagging out;
  bool found = false;
  for (size_t j = 0; j < n; ++j) {
    if (j == self) continue;
    const double d = distance(j), v = speed(j);
    // Compared as d / v against d* / v*, each side one correctly rounded quotient.
    if (!found || d / v > out.distance / out.speed) {
      out = Lagging{j, d, v};
      found = true;
    }
  }
  return out;
}

/// A scene of two robots seen as the paper's observation by robot self() (its max_speed is the
/// robot's own), with both robots' speeds: how ALG1, ALG2 and ALG3 run robots of different
/// capabilities.
struct PairObservation {
  Observation o;
  double v_self = 0.0, v_other = 0.0;
};

inline PairObservation PairOf(const SceneObservation& s) {
  const size_t self = s.self(), other = 1 - self;
  PairObservation p;
  p.o = Observation{s.position(self),
                    s.position(other),
                    s.goal(self),
                    s.goal(other),
                    s.spring(),
                    s.force(),
                    s.scene().reference_length(),
                    s.robot(self).radius,
                    s.robot(self).max_speed,
                    s.scene().dt()};
  p.v_self = s.robot(self).max_speed;
  p.v_other = s.robot(other).max_speed;
  return p;
}

/// Arrival rule (docs/model.md section 6; choice 4 of its table "Interpretations and deviations",
/// since the paper leaves it open): never command a step longer than the remaining distance d_R;
/// without it a robot at full speed oscillates around its goal and small tolerances never
/// terminate.
inline Vec2 ApplyArrivalRule(const Vec2& out, double d_r, double dt) {
  // Compared squared, so the common case (no overshoot) costs no square root.
  const double step2 = out.squaredNorm() * (dt * dt);
  if (step2 > d_r * d_r) return out * (d_r / std::sqrt(step2));
  return out;
}

/// ALG1's command for robot s.self() of a scene of any n >= 2 robots: the two-robot law of
/// Velocity against the lagging other (LaggingOther), then the arrival rule. At n = 2 the same
/// operations as the two-robot law on PairOf's observation, so bit for bit the same command.
inline Vec2 SceneCommand(const SceneObservation& s, const SlowDown& slow_down) {
  const size_t self = s.self();
  const Vec2 to_goal = s.goal(self) - s.position(self);
  const double d_self = to_goal.norm();
  const Lagging other = LaggingOther(
      s.robot_count(), self, [&](size_t j) { return (s.goal(j) - s.position(j)).norm(); },
      [&](size_t j) { return s.robot(j).max_speed; });
  double speed = 0.0;
  const Vec2 out = Velocity(to_goal, d_self, other.distance, s.robot(self).max_speed, other.speed,
                            slow_down, &speed);
  return ApplyArrivalRule(out, d_self, s.scene().dt());
}

}  // namespace ladder::alg1

#endif  // LADDER_PLUGINS_ALG1_LAW_H_
