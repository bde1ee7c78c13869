// ALG1 of Asahiro et al. (paper section 3): each robot heads for its own goal; the one nearer
// its goal slows down by the factor (d_R / d_Q)^s. Memoryless; one instance per robot.
#include "alg1_law.h"
#include "ladder/plugin.h"

namespace ladder::alg1 {

class Alg1Controller {
 public:
  static constexpr const char* kName = "alg1";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription =
      "ALG1 (Asahiro et al.): head for the goal, the robot nearer its goal slows by (d_R/d_Q)^s";
  static constexpr ParamSpec kParams[] = {DoubleParam(
      "s", 3.0, 0.0, 100.0, "exponent of the slow-down (d_R/d_Q)^s of the robot nearer its goal")};

  // Any number of robots (docs/model.md section 12), of any speeds (docs/capabilities.md); the
  // paper's pair runs through Compute below. Among obstacles too: the law ignores them, as the
  // paper's does, so that its collisions are measured (docs/obstacles.md).
  static constexpr uint32_t kSceneSupport =
      LADDER_SCENE_MANY_ROBOTS | LADDER_SCENE_UNEQUAL_ROBOTS | LADDER_SCENE_OBSTACLES;

  explicit Alg1Controller(const ParamValues& params) : slow_down_(params.Double("s")) {}

  Vec2 Compute(const Observation& o) const { return Law(o, o.max_speed, o.max_speed); }

  // n robots: the lagging other's law; at n = 2 the two-robot law bit for bit (SceneCommand).
  Vec2 Compute(const SceneObservation& s) const { return SceneCommand(s, slow_down_); }

 private:
  Vec2 Law(const Observation& o, double v_self, double v_other) const {
    const Vec2 to_goal = o.self_goal - o.self_position;
    const double d_self = to_goal.norm();
    const double d_other = (o.other_goal - o.other_position).norm();
    double speed = 0.0;
    const Vec2 out = Velocity(to_goal, d_self, d_other, v_self, v_other, slow_down_, &speed);
    return ApplyArrivalRule(out, d_self, o.dt);
  }

  SlowDown slow_down_;
};

}  // namespace ladder::alg1

LADDER_EXPORT_CONTROLLER(ladder::alg1::Alg1Controller)
