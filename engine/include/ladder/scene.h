// The C++ side of scenes (ABI 1.4; docs/scenes.md): poses, the least-squares rigid fit of a
// payload's attachment points to robot positions, and read-only views of the C structs a plugin
// receives in a scene of n robots. Included by ladder/plugin.h; header-only, so a plugin links
// nothing of the engine.
//
// A controller that runs in scenes implements, besides or instead of the paper's Compute,
//   ladder::Vec2 Compute(const ladder::SceneObservation& observation);
// a world implements
//   void Reset(const ladder::SceneView& scene, ladder::SceneState& state);
//   void Step(const ladder::SceneCommands& commands, ladder::SceneState& state);
// and either declares the scenes it handles beyond the paper's:
//   static constexpr uint32_t kSceneSupport = LADDER_SCENE_MANY_ROBOTS | LADDER_SCENE_OBSTACLES;
#ifndef LADDER_SCENE_H_
#define LADDER_SCENE_H_

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "ladder/plugin_abi.h"

namespace ladder {

/// The one geometry type of the project: a 2-D vector in world units.
using Vec2 = Eigen::Vector2d;

/// The one conversion between the C ABI's ladder_vec2 and Vec2, both ways: C++ code converts at
/// the table's boundary and computes on Vec2 only (docs/design.md, "Geometry: one type").
inline Vec2 ToVec2(const ladder_vec2& v) {
  return Vec2(v.x, v.y);
}
inline ladder_vec2 ToC(const Vec2& v) {
  return ladder_vec2{v.x(), v.y()};
}

/// A rigid body's pose in the plane: its frame's origin and the angle of its x axis (radians).
struct Pose {
  Vec2 position = Vec2::Zero();
  double theta = 0.0;
};

inline Pose FromC(const ladder_pose& p) {
  return Pose{Vec2(p.x, p.y), p.theta};
}
inline ladder_pose ToC(const Pose& p) {
  return ladder_pose{p.position.x(), p.position.y(), p.theta};
}

/// Point `q` of the body's frame, placed by `pose`: rotation by theta, then translation.
inline Vec2 Place(const Pose& pose, const Vec2& q) {
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  return pose.position + Vec2(c * q.x() - s * q.y(), s * q.x() + c * q.y());
}

/// The pose minimising sum_i |Place(pose, body[i]) - points[i]|^2 over `count` points: the
/// centroids matched and the optimal rotation, theta = atan2(sum cross(b_i, p_i), sum dot(b_i,
/// p_i)) of the centred points (the 2-D case of Kabsch's method, in closed form). With n = 2 and
/// body = (-l/2, 0), (l/2, 0) it is the paper's ladder centred between the robots along the line
/// through them. When every cross and dot product sums to 0 (the points coincide) any rotation
/// fits; theta is then 0. `Point(i)` reads point i (a Vec2 or a ladder_vec2 array, say).
/// @throws std::invalid_argument for fewer than 2 points.
template <class BodyAt, class PointAt>
Pose RigidFit(size_t count, BodyAt body, PointAt point) {
  if (count < 2) throw std::invalid_argument("a rigid fit needs at least 2 points");
  const double n = static_cast<double>(count);
  Vec2 body_centre = Vec2::Zero(), centre = Vec2::Zero();
  for (size_t i = 0; i < count; ++i) {
    body_centre += body(i);
    centre += point(i);
  }
  body_centre /= n;
  centre /= n;
  double cross = 0.0, dot = 0.0;
  for (size_t i = 0; i < count; ++i) {
    const Vec2 b = body(i) - body_centre, p = point(i) - centre;
    cross += b.x() * p.y() - b.y() * p.x();
    dot += b.dot(p);
  }
  Pose pose;
  pose.theta = cross == 0.0 && dot == 0.0 ? 0.0 : std::atan2(cross, dot);
  pose.position = centre - Place(Pose{Vec2::Zero(), pose.theta}, body_centre);
  return pose;
}

/// RigidFit of two equal-sized lists. @throws std::invalid_argument if the sizes differ or there
/// are fewer than 2 points.
inline Pose RigidFit(const std::vector<Vec2>& body, const std::vector<Vec2>& points) {
  if (body.size() != points.size()) {
    throw std::invalid_argument(
        "a rigid fit needs one point per body point: " + std::to_string(body.size()) +
        " body points, " + std::to_string(points.size()) + " points");
  }
  return RigidFit(
      body.size(), [&](size_t i) { return body[i]; }, [&](size_t i) { return points[i]; });
}

/// One robot's capabilities (ladder_robot_spec).
struct RobotSpec {
  double max_speed = 1.0;
  double max_accel = HUGE_VAL;  ///< +infinity: unbounded (the scene gives none)
  double radius = 0.0;
};

inline RobotSpec FromC(const ladder_robot_spec& r) {
  return RobotSpec{r.max_speed, r.max_accel, r.radius};
}

/// A read-only view of the scene a plugin receives (ladder_scene); valid for the run. With the
/// host's pose query (ABI 1.7) it also answers whole-pose collision checks.
class SceneView {
 public:
  explicit SceneView(const ladder_scene& scene, const ladder_pose_query* pose_query = nullptr)
      : c_(&scene), pose_query_(pose_query) {}
  size_t robot_count() const { return c_->robot_count; }
  Vec2 attachment(size_t i) const { return ToVec2(c_->attachment[i]); }
  RobotSpec robot(size_t i) const { return FromC(c_->robots[i]); }
  Vec2 start(size_t i) const { return ToVec2(c_->start[i]); }
  Vec2 goal(size_t i) const { return ToVec2(c_->goal[i]); }
  Pose start_pose() const { return FromC(c_->start_pose); }
  Pose goal_pose() const { return FromC(c_->goal_pose); }
  double reference_length() const { return c_->reference_length; }
  double dt() const { return c_->dt; }
  size_t obstacle_count() const { return c_->obstacle_count; }
  /// Obstacle i's vertices.
  std::vector<Vec2> obstacle(size_t i) const {
    const ladder_polygon& p = c_->obstacles[i];
    std::vector<Vec2> out;
    out.reserve(p.vertex_count);
    for (uint32_t k = 0; k < p.vertex_count; ++k) out.push_back(ToVec2(p.vertices[k]));
    return out;
  }
  bool has_bounds() const { return c_->has_bounds != 0; }
  Vec2 bounds_min() const { return ToVec2(c_->bounds_min); }
  Vec2 bounds_max() const { return ToVec2(c_->bounds_max); }
  const ladder_scene& c() const { return *c_; }

  /// Where a planner looks for the payload: the workspace bounds, or without them the box round
  /// every robot's start and goal and every obstacle's vertices, grown on every side by the
  /// payload's diameter (reference_length()). {min corner, max corner}.
  std::pair<Vec2, Vec2> PlanningBox() const {
    if (has_bounds()) return {bounds_min(), bounds_max()};
    Vec2 lo = start(0), hi = start(0);
    const auto add = [&](const Vec2& v) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    };
    for (size_t i = 0; i < robot_count(); ++i) {
      add(start(i));
      add(goal(i));
    }
    for (size_t k = 0; k < obstacle_count(); ++k) {
      const ladder_polygon& p = c_->obstacles[k];
      for (uint32_t j = 0; j < p.vertex_count; ++j) add(ToVec2(p.vertices[j]));
    }
    const Vec2 pad = Vec2::Constant(reference_length());
    return {lo - pad, hi + pad};
  }

  /// Whether the host answers pose queries: ABI 1.7 hosts do for solvers and controllers of a
  /// scene; older hosts do not.
  bool has_pose_query() const { return pose_query_ != nullptr; }
  /// The first part that collides when the payload is at `pose` with every robot centred on its
  /// attachment point: robot i (i < robot_count()), the payload (robot_count()), or nothing when
  /// the state is free. The host's own check (docs/scenes.md, "Collisions").
  /// @throws std::logic_error when the host answers no pose queries (has_pose_query()).
  std::optional<size_t> PoseCollision(const Pose& pose) const {
    const int32_t part = RequirePoseQuery().collision(pose_query_->context, ToC(pose));
    if (part < 0) return std::nullopt;
    return static_cast<size_t>(part);
  }
  /// That state's clearance: the smallest distance from any robot disc or the payload to any
  /// obstacle or bound (0 in contact or collision, +infinity in the empty plane).
  /// @throws std::logic_error when the host answers no pose queries.
  double PoseClearance(const Pose& pose) const {
    return RequirePoseQuery().clearance(pose_query_->context, ToC(pose));
  }

 private:
  const ladder_pose_query& RequirePoseQuery() const {
    if (pose_query_ == nullptr) {
      throw std::logic_error("this host answers no pose queries (they need ladder ABI 1.7)");
    }
    return *pose_query_;
  }

  const ladder_scene* c_;
  const ladder_pose_query* pose_query_;
};

/// What robot self()'s controller sees at one step of a scene (ladder_scene_observation).
class SceneObservation {
 public:
  explicit SceneObservation(const ladder_scene_observation& o) : c_(&o) {}
  size_t self() const { return c_->self; }
  size_t robot_count() const { return c_->robot_count; }
  int64_t step() const { return c_->step; }
  Vec2 position(size_t i) const { return ToVec2(c_->position[i]); }
  Vec2 attachment(size_t i) const { return ToVec2(c_->attachment[i]); }
  Vec2 goal(size_t i) const { return ToVec2(c_->goal[i]); }
  RobotSpec robot(size_t i) const { return FromC(c_->robots[i]); }
  Vec2 spring() const { return ToVec2(c_->spring); }
  Vec2 force() const { return ToVec2(c_->force); }
  Pose payload() const { return FromC(c_->payload); }
  /// The whole scene, with the host's pose query when it gives one (ABI 1.7).
  SceneView scene() const {
    const bool covered = c_->struct_size >= LADDER_SCENE_OBSERVATION_SIZE_V1_4 + sizeof(void*);
    return SceneView(*c_->scene, covered ? c_->pose_query : nullptr);
  }
  /// Signed distance from `p` to the nearest obstacle or bound (+infinity when there is none).
  double Distance(const Vec2& p) const { return c_->query->distance(c_->query->context, ToC(p)); }
  /// How far along `direction` from `origin` the first obstacle edge or bound is, or
  /// `max_distance` when none is nearer.
  double Ray(const Vec2& origin, const Vec2& direction, double max_distance) const {
    return c_->query->ray(c_->query->context, ToC(origin), ToC(direction), max_distance);
  }
  const ladder_scene_observation& c() const { return *c_; }

 private:
  const ladder_scene_observation* c_;
};

/// The robots' commands a world receives at one step of a scene: command(i) is robot i's target
/// velocity.
class SceneCommands {
 public:
  SceneCommands(const ladder_vec2* commands, size_t count) : c_(commands), count_(count) {}
  size_t size() const { return count_; }
  Vec2 operator[](size_t i) const { return ToVec2(c_[i]); }

 private:
  const ladder_vec2* c_;
  size_t count_;
};

/// The state a world writes in a scene (ladder_scene_state): views of the host's arrays.
class SceneState {
 public:
  explicit SceneState(ladder_scene_state& state) : c_(&state) {}
  size_t robot_count() const { return c_->robot_count; }
  /// Robot i at `position`, its attachment point at `attachment`, pulled by `force`; the spring
  /// is attachment - position.
  void SetRobot(size_t i, const Vec2& position, const Vec2& attachment, const Vec2& force) {
    c_->position[i] = ToC(position);
    c_->attachment[i] = ToC(attachment);
    c_->spring[i] = ToC(attachment - position);
    c_->force[i] = ToC(force);
  }
  void SetPayload(const Pose& pose) { c_->payload = ToC(pose); }
  /// A contact the world detected: robot i (i < robot_count()), the payload (robot_count()), or
  /// none (-1).
  void SetContact(int32_t part) { c_->contact = part; }

 private:
  ladder_scene_state* c_;
};

}  // namespace ladder

#endif  // LADDER_SCENE_H_
