// A controller for any scene (docs/scenes.md): each robot heads straight for its own goal. With
// synchronise (the default) every robot moves at the speed that brings all of them to their goals
// together, d_i / tau with tau = max_j d_j / v_j, so a pure translation of any payload is carried
// rigidly in the lower-bound time max_j d_j / v_j; without it each robot moves at its own max
// speed. It ignores obstacles (a run that meets one ends with status collision) and the payload's
// forces: a baseline and a test of the scene machinery, not an algorithm of the paper.
#include <algorithm>
#include <cmath>

#include "ladder/plugin.h"

namespace ladder::goal_seeker {

class GoalSeekerController {
 public:
  static constexpr const char* kName = "goal_seeker";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription =
      "any scene: each robot heads straight for its own goal, all arriving together "
      "(synchronise) or each at its max speed; ignores obstacles and forces";
  static constexpr ParamSpec kParams[] = {BoolParam(
      "synchronise", true,
      "true: speed d_i / tau with tau = max_j d_j / v_j, so all robots arrive together; false: "
      "each robot at its own max speed")};
  static constexpr uint32_t kSceneSupport =
      LADDER_SCENE_MANY_ROBOTS | LADDER_SCENE_UNEQUAL_ROBOTS | LADDER_SCENE_OBSTACLES;

  explicit GoalSeekerController(const ParamValues& params)
      : synchronise_(params.Bool("synchronise")) {}

  Vec2 Compute(const SceneObservation& o) {
    const size_t self = o.self();
    const Vec2 to_goal = o.goal(self) - o.position(self);
    const double distance = to_goal.norm();
    if (distance == 0.0) return Vec2::Zero();
    const double dt = o.scene().dt();
    double speed = o.robot(self).max_speed;
    if (synchronise_) {
      // tau: the time the slowest robot (in time to its goal) needs; this robot covers its
      // distance in the same time.
      double tau = 0.0;
      for (size_t j = 0; j < o.robot_count(); ++j) {
        tau = std::max(tau, (o.goal(j) - o.position(j)).norm() / o.robot(j).max_speed);
      }
      speed = std::min(speed, distance / tau);
    }
    // Never a step past the goal.
    speed = std::min(speed, distance / dt);
    return to_goal * (speed / distance);
  }

 private:
  bool synchronise_;
};

}  // namespace ladder::goal_seeker

LADDER_EXPORT_CONTROLLER(ladder::goal_seeker::GoalSeekerController)
