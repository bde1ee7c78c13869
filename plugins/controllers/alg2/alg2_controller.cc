// ALG2 of Asahiro et al. (paper section 3): ALG1's vectors for both robots plus auxiliary
// vectors perpendicular to the ladder that rotate it towards its goal orientation, scaled so the
// faster robot moves at v. With c = 0 it is exactly ALG1 (bit for bit). Memoryless; each robot
// computes both robots' ALG1 vectors from its own observation, with no shared state. For more
// than two robots, the project's generalisation in alg2_law.h (docs/model.md section 12).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "alg1_law.h"
#include "alg2_law.h"
#include "ladder/plugin.h"

namespace ladder::alg2 {

/// Rotation still needed, Delta = wrap(angle(g_R - g_Q) - angle(p_R - p_Q)) in (-pi, pi], in
/// radians (docs/model.md section 5: the paper's beta - alpha). Identical for both robots, because
/// negating both vectors leaves their cross and dot products unchanged.
inline double PairRemainingRotation(const Vec2& ladder, const Vec2& goal_ladder) {
  const double cross = ladder.x() * goal_ladder.y() - ladder.y() * goal_ladder.x();
  const double dot = ladder.dot(goal_ladder);
  const double delta = std::atan2(cross, dot);
  return delta <= -std::numbers::pi ? std::numbers::pi : delta;
}

class Alg2Controller {
 public:
  static constexpr const char* kName = "alg2";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription =
      "ALG2 (Asahiro et al.): ALG1 plus a rotation of the ladder proportional to c * (beta - "
      "alpha)";
  static constexpr ParamSpec kParams[] = {
      DoubleParam("s", 3.0, 0.0, 100.0, "exponent of ALG1's slow-down (d_R/d_Q)^s"),
      DoubleParam("c", 0.5, 0.0, 100.0,
                  "rotation gain: |r_R| = c * |remaining rotation in radians| (speed units)")};

  // Any number of robots (docs/model.md section 12), of any speeds (docs/capabilities.md); the
  // paper's pair runs through Compute below. Among obstacles too: the law ignores them, as the
  // paper's does, so that its collisions are measured (docs/obstacles.md).
  static constexpr uint32_t kSceneSupport =
      LADDER_SCENE_MANY_ROBOTS | LADDER_SCENE_UNEQUAL_ROBOTS | LADDER_SCENE_OBSTACLES;

  explicit Alg2Controller(const ParamValues& params)
      : slow_down_(params.Double("s")), c_(params.Double("c")) {}

  Vec2 Compute(const Observation& o) const { return Law(o, o.max_speed, o.max_speed); }

  // Two robots: the paper's law (as generalised to two speeds), bit for bit as before. More: the
  // law of n robots (alg2_law.h), which reduces to it at n = 2 to rounding.
  Vec2 Compute(const SceneObservation& s) const {
    const size_t n = s.robot_count();
    if (n == 2) {
      const alg1::PairObservation p = alg1::PairOf(s);
      return Law(p.o, p.v_self, p.v_other);
    }
    position_.resize(n);
    goal_.resize(n);
    speed_.resize(n);
    for (size_t j = 0; j < n; ++j) {
      position_[j] = s.position(j);
      goal_[j] = s.goal(j);
      speed_[j] = s.robot(j).max_speed;
    }
    return Command(s.self(), position_.data(), goal_.data(), speed_.data(), n, s.scene().dt(),
                   slow_down_, c_, scratch_);
  }

 private:
  // ALG2 for robots of speeds v_s (self) and v_o; at v_s == v_o the paper's law bit for bit.
  // Otherwise ALG1's vectors compare times to goal, and the pair is scaled so that the robot
  // nearest its own limit moves at its full speed (docs/capabilities.md).
  Vec2 Law(const Observation& o, double v_s, double v_o) const {
    const Vec2 to_goal_self = o.self_goal - o.self_position;
    const Vec2 to_goal_other = o.other_goal - o.other_position;
    const double d_self = to_goal_self.norm();
    const double d_other = to_goal_other.norm();
    double speed_self = 0.0, speed_other = 0.0;
    const Vec2 v_self =
        alg1::Velocity(to_goal_self, d_self, d_other, v_s, v_o, slow_down_, &speed_self);
    const Vec2 v_other =
        alg1::Velocity(to_goal_other, d_other, d_self, v_o, v_s, slow_down_, &speed_other);
    const Vec2 ladder = o.self_position - o.other_position;
    const double gain =
        c_ == 0.0 ? 0.0 : c_ * PairRemainingRotation(ladder, o.self_goal - o.other_goal);
    const double length = ladder.norm();
    const Vec2 normal =
        length > 0.0 ? Vec2(Vec2(-ladder.y(), ladder.x()) / length) : Vec2(Vec2::Zero());
    const Vec2 r_self = gain * normal;  // r_other = -r_self
    const Vec2 w_self = v_self + r_self;
    if (v_s != v_o) {
      const double a = gain == 0.0 ? std::max(speed_self / v_s, speed_other / v_o)
                                   : std::max(w_self.norm() / v_s, (v_other - r_self).norm() / v_o);
      if (a == 0.0) return Vec2::Zero();
      return alg1::ApplyArrivalRule(w_self / a, d_self, o.dt);
    }
    const double v = v_s;
    // With no rotation term the norms are the ALG1 speeds exactly, which keeps c = 0 == ALG1.
    // max(|x|, |y|) == sqrt(max(|x|^2, |y|^2)) exactly (sqrt is monotone and correctly
    // rounded), which saves one square root per step.
    const double a =
        gain == 0.0 ? std::max(speed_self, speed_other)
                    : std::sqrt(std::max(w_self.squaredNorm(), (v_other - r_self).squaredNorm()));
    if (a == 0.0) return Vec2::Zero();
    return alg1::ApplyArrivalRule(w_self * (v / a), d_self, o.dt);
  }

  alg1::SlowDown slow_down_;
  double c_;
  // The state of n robots and the law's scratch, reused every step (no allocation in the loop).
  mutable std::vector<Vec2> position_, goal_;
  mutable std::vector<double> speed_;
  mutable Scratch scratch_;
};

}  // namespace ladder::alg2

LADDER_EXPORT_CONTROLLER(ladder::alg2::Alg2Controller)
