// The paper's simulation model (section 5.1; docs/model.md section 2): the ladder is placed
// quasi-statically between the robots, each end pulls its robot through an ideal spring, and the
// robots' velocities w_R = v_R + h_R are scaled down together when either exceeds v.
// In a scene of n robots (docs/scenes.md) the payload's pose is the least-squares rigid fit of its
// attachment points to the robots (equal springs' least energy), h_i = k x_i / l_ref, and every
// w_i is divided by max_i |w_i| / v_i when that exceeds 1. The paper's instance keeps its own code
// below (the segment centred between the robots), which the fit equals only to rounding.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "ladder/plugin.h"

namespace ladder::ideal_spring {

class IdealSpringWorld {
 public:
  static constexpr const char* kName = "ideal_spring";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription =
      "Paper section 5.1: quasi-static ladder, ideal springs, w = v + h scaled to max speed; any "
      "scene: the payload placed by a least-squares rigid fit";
  static constexpr ParamSpec kParams[] = {
      DoubleParam("k", 10.0, 0.0, 1e6, "spring constant (paper: 10)"),
      BoolParam("normalize_by_length", true,
                "true: h = k x / l (spring strain, default); false: h = k x (paper's text, "
                "unstable for k > 2 with dt = 1)")};
  // Obstacles are the engine's to check; this world only moves the robots and places the payload.
  static constexpr uint32_t kSceneSupport =
      LADDER_SCENE_MANY_ROBOTS | LADDER_SCENE_UNEQUAL_ROBOTS | LADDER_SCENE_OBSTACLES;

  explicit IdealSpringWorld(const ParamValues& params)
      : k_(params.Double("k")), normalize_(params.Bool("normalize_by_length")) {}

  void Reset(const Instance& instance, WorldState* state) {
    ladder_length_ = instance.ladder_length;
    max_speed_ = instance.max_speed;
    dt_ = instance.dt;
    gain_ = normalize_ ? k_ / ladder_length_ : k_;
    p_[0] = instance.a_start;
    p_[1] = instance.b_start;
    Place(state);
  }

  void Reset(const SceneView& scene, SceneState& state) {
    const size_t n = scene.robot_count();
    attachment_.resize(n);
    max_speeds_.resize(n);
    positions_.resize(n);
    forces_.resize(n);
    for (size_t i = 0; i < n; ++i) {
      attachment_[i] = scene.attachment(i);
      max_speeds_[i] = scene.robot(i).max_speed;
      positions_[i] = scene.start(i);
    }
    dt_ = scene.dt();
    gain_ = normalize_ ? k_ / scene.reference_length() : k_;
    PlaceScene(state);
  }

  void Step(const SceneCommands& commands, SceneState& state) {
    const size_t n = positions_.size();
    double factor = 1.0;
    for (size_t i = 0; i < n; ++i) {
      factor = std::max(factor, (commands[i] + forces_[i]).norm() / max_speeds_[i]);
    }
    for (size_t i = 0; i < n; ++i) positions_[i] += (commands[i] + forces_[i]) / factor * dt_;
    PlaceScene(state);
  }

  void Step(const Vec2& command_a, const Vec2& command_b, WorldState* state) {
    Vec2 w_a = command_a + force_[0];
    Vec2 w_b = command_b + force_[1];
    const double fastest = std::sqrt(std::max(w_a.squaredNorm(), w_b.squaredNorm()));
    if (fastest > max_speed_) {
      const double scale = max_speed_ / fastest;
      w_a *= scale;
      w_b *= scale;
    }
    p_[0] += w_a * dt_;
    p_[1] += w_b * dt_;
    Place(state);
  }

 private:
  // Centres the ladder at the robots' midpoint along the line through them (the rigid segment of
  // length l minimising the two equal springs' energy) and computes springs and forces.
  void Place(WorldState* state) {
    const Vec2 between = p_[1] - p_[0];
    const double distance = between.norm();
    if (distance == 0.0) {
      throw std::runtime_error("the robots coincide at (" + std::to_string(p_[0].x()) + ", " +
                               std::to_string(p_[0].y()) +
                               "), so the ladder's direction is undefined");
    }
    const Vec2 u = between / distance;
    const Vec2 mid = 0.5 * (p_[0] + p_[1]);
    const Vec2 end_a = mid - (0.5 * ladder_length_) * u;
    const Vec2 end_b = mid + (0.5 * ladder_length_) * u;
    const Vec2 ends[2] = {end_a, end_b};
    for (int r = 0; r < 2; ++r) {
      state->position[r] = p_[r];
      state->ladder_end[r] = ends[r];
      state->spring[r] = ends[r] - p_[r];
      force_[r] = gain_ * state->spring[r];
      state->force[r] = force_[r];
    }
  }

  // The scene's payload placed by the rigid fit, and its springs and forces.
  void PlaceScene(SceneState& state) {
    const Pose pose = RigidFit(
        positions_.size(), [&](size_t i) { return attachment_[i]; },
        [&](size_t i) { return positions_[i]; });
    for (size_t i = 0; i < positions_.size(); ++i) {
      const Vec2 end = ladder::Place(pose, attachment_[i]);
      forces_[i] = gain_ * (end - positions_[i]);
      state.SetRobot(i, positions_[i], end, forces_[i]);
    }
    state.SetPayload(pose);
  }

  double k_;
  bool normalize_;
  std::vector<Vec2> attachment_, positions_, forces_;
  std::vector<double> max_speeds_;
  double ladder_length_ = 1.0;
  double max_speed_ = 1.0;
  double dt_ = 1.0;
  double gain_ = 0.0;
  Vec2 p_[2] = {Vec2::Zero(), Vec2::Zero()};
  Vec2 force_[2] = {Vec2::Zero(), Vec2::Zero()};
};

}  // namespace ladder::ideal_spring

LADDER_EXPORT_WORLD(ladder::ideal_spring::IdealSpringWorld)
