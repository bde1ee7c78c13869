// pacer: a controller designed for two robots of different capabilities (docs/capabilities.md);
// not in the paper. Each robot computes from the same observation which robot needs longer to
// reach its goal at its own speed, d / v: that robot, the pacer, heads straight for its goal at
// its full speed, and the ladder turns about it at the rate that spreads the rotation still to do
// over the pacer's remaining time (times `lead`, to finish the turn early). Where the partner
// cannot follow at its own speed, both robots slow together, so that the partner moves at its
// limit and the ladder stays rigid. The slower robot paces whenever its way is not much shorter.
// Written against the public SDK only; memoryless.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "ladder/plugin.h"

namespace ladder::pacer {
namespace {

/// The signed angle from `from` to `to`, in (-pi, pi] (radians).
double AngleFromTo(const Vec2& from, const Vec2& to) {
  const double a = std::atan2(from.x() * to.y() - from.y() * to.x(), from.dot(to));
  return a <= -std::numbers::pi ? std::numbers::pi : a;
}

/// One robot of the pair as this robot sees it.
struct Robot {
  Vec2 position, goal;
  double speed;
};

}  // namespace

class PacerController {
 public:
  static constexpr const char* kName = "pacer";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription =
      "for robots of different speeds: the robot with the longer time to goal paces straight at "
      "its speed, the ladder turns about it over that time; both slow where the partner cannot "
      "follow";
  static constexpr uint32_t kSceneSupport = LADDER_SCENE_UNEQUAL_ROBOTS;
  static constexpr ParamSpec kParams[] = {DoubleParam(
      "lead", 1.25, 1.0, 1e6,
      "turn rate as a multiple of the rate that ends the turn as the pacer arrives (1: just in "
      "time)")};

  explicit PacerController(const ParamValues& params) : lead_(params.Double("lead")) {}

  Vec2 Compute(const Observation& o) const {
    return Law({o.self_position, o.self_goal, o.max_speed},
               {o.other_position, o.other_goal, o.max_speed}, o.dt);
  }

  Vec2 Compute(const SceneObservation& s) const {
    const size_t self = s.self(), other = 1 - self;
    return Law({s.position(self), s.goal(self), s.robot(self).max_speed},
               {s.position(other), s.goal(other), s.robot(other).max_speed}, s.scene().dt());
  }

 private:
  Vec2 Law(const Robot& self, const Robot& other, double dt) const {
    const double d_self = (self.goal - self.position).norm();
    if (d_self == 0.0) return Vec2::Zero();
    const double d_other = (other.goal - other.position).norm();
    // Both robots name the same pacer: the longer time to goal; ties to the smaller position.
    const double t_self = d_self / self.speed, t_other = d_other / other.speed;
    const bool self_paces =
        t_self > t_other ||
        (t_self == t_other &&
         (self.position.x() < other.position.x() ||
          (self.position.x() == other.position.x() && self.position.y() < other.position.y())));
    const Robot& pacer = self_paces ? self : other;
    const Robot& partner = self_paces ? other : self;
    const Vec2 to_goal = pacer.goal - pacer.position;
    const double d = to_goal.norm();
    const Vec2 e = partner.position - pacer.position;
    const double length = e.norm();
    // The pacer's step: its speed, shortened to its remaining distance.
    Vec2 u = d > 0.0 ? Vec2(to_goal * (std::min(pacer.speed, d / dt) / d)) : Vec2(Vec2::Zero());
    double omega = 0.0;  // the ladder's turn rate about the pacer, radians per time unit
    if (length > 0.0) {
      const double delta = AngleFromTo(e, partner.goal - pacer.goal);
      const double time_left = d / pacer.speed;
      const double planned =
          time_left > 0.0 ? lead_ * delta / time_left : std::copysign(HUGE_VAL, delta);
      omega = std::clamp(planned, -std::abs(delta) / dt, std::abs(delta) / dt);
    }
    Vec2 follow = u + omega * Vec2(-e.y(), e.x());
    const double excess = follow.norm() / partner.speed;
    if (excess > 1.0) {  // the partner at its limit; the pacer slows alike
      u /= excess;
      follow /= excess;
    }
    const Vec2 out = self_paces ? u : follow;
    // Never a step past the goal.
    const double step = out.norm() * dt;
    return step > d_self ? Vec2(out * (d_self / step)) : out;
  }

  double lead_;
};

}  // namespace ladder::pacer

LADDER_EXPORT_CONTROLLER(ladder::pacer::PacerController)
