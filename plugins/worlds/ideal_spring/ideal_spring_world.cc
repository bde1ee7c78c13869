// The paper's simulation model (section 5.1; docs/model.md section 2): the ladder is placed
// quasi-statically between the robots, each end pulls its robot through an ideal spring, and the
// robots' velocities w_R = v_R + h_R are scaled down together when either exceeds v.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "ladder/plugin.h"

namespace ladder::ideal_spring {

class IdealSpringWorld {
 public:
  static constexpr const char* kName = "ideal_spring";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription =
      "Paper section 5.1: quasi-static ladder, ideal springs, w = v + h scaled to max speed";
  static constexpr ParamSpec kParams[] = {
      DoubleParam("k", 10.0, 0.0, 1e6, "spring constant (paper: 10)"),
      BoolParam("normalize_by_length", true,
                "true: h = k x / l (spring strain, default); false: h = k x (paper's text, "
                "unstable for k > 2 with dt = 1)")};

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

  double k_;
  bool normalize_;
  double ladder_length_ = 1.0;
  double max_speed_ = 1.0;
  double dt_ = 1.0;
  double gain_ = 0.0;
  Vec2 p_[2] = {Vec2::Zero(), Vec2::Zero()};
  Vec2 force_[2] = {Vec2::Zero(), Vec2::Zero()};
};

}  // namespace ladder::ideal_spring

LADDER_EXPORT_WORLD(ladder::ideal_spring::IdealSpringWorld)
