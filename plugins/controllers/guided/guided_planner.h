// The guidance of the `guided` controller (README.md): a deterministic path of payload poses from
// the scene's start pose to its goal pose round the obstacles, found by A* on a lattice over
// (x, y, theta) and shortcut, and the path's use by one robot (where the payload is along it, and
// the pose a little further on). The collision test is a pair of function objects, so the planner
// runs against the host's pose query in the plugin and against a hand-written geometry in tests.
#ifndef LADDER_GUIDED_PLANNER_H_
#define LADDER_GUIDED_PLANNER_H_

#include <cstddef>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "ladder/scene.h"

namespace ladder::guided {

/// Whole-pose checks of the payload with every robot centred on its attachment point, in the
/// host's frame (Pose: the payload frame's origin and angle).
struct PoseGeometry {
  /// Whether the state collides (contact within the scene's tolerance does not).
  std::function<bool(const Pose&)> collides;
  /// The state's clearance: 0 in contact or collision, +infinity in the empty plane.
  std::function<double(const Pose&)> clearance;
};

/// What the planner needs of the payload and its robots.
struct Carrier {
  std::vector<Vec2> attachment;  ///< q_i in the payload's frame
  std::vector<double> max_speed;
  std::vector<double> radius;
  double reference_length = 1.0;  ///< the payload's diameter
};

/// An axis-aligned box of the plane.
struct Box {
  Vec2 min = Vec2::Zero();
  Vec2 max = Vec2::Zero();
};

/// The lattice and the search, in world units.
struct PlannerOptions {
  double grid_step = 10.0;   ///< x, y step of the lattice
  int angles = 64;           ///< theta directions of the lattice
  double margin = 10.0;      ///< the clearance every checked pose of an edge keeps
  long long max_nodes = 1;   ///< the most lattice nodes the search expands
  bool try_straight = true;  ///< try the straight motion from start to goal before searching
};

/// A pose of the payload about the centroid of its attachment points: Place(pose, q) =
/// centre + R(theta) (q - centroid). Its theta along a path is unwrapped (continuous).
struct CentredPose {
  Vec2 centre = Vec2::Zero();
  double theta = 0.0;
};

/// The outcome of a search.
struct Plan {
  bool found = false;
  /// Why no path was found (empty when found).
  std::string message;
  /// The path's corners, start first and goal last, after shortcutting.
  std::vector<CentredPose> waypoints;
  /// The lattice path's corners before shortcutting (start and goal included).
  size_t lattice_waypoints = 0;
  long long expanded = 0;
  bool straight = false;  ///< the straight motion from start to goal was free
};

/// x as a message shows it (a stream's default: 6 significant digits).
inline std::string ShortNumber(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

/// theta wrapped into (-pi, pi].
double WrapAngle(double theta);

/// The centroid of the attachment points.
Vec2 Centroid(const Carrier& carrier);

/// The search box of a scene: its bounds when it has them, else the bounding box of the start and
/// goal attachment points and of the obstacles, grown by the payload's diameter.
Box SearchBox(const SceneView& scene);

/// A* on the lattice from `start` to `goal` (host poses) within `box`, then a greedy shortcut.
/// Deterministic: the same arguments give the same plan bit for bit.
Plan PlanPath(const Carrier& carrier, const PoseGeometry& geometry, const PlannerOptions& options,
              const Box& box, const Pose& start, const Pose& goal);

/// The straight motion from `start` to `goal`, turning the shorter way (the empty plane's path).
Plan StraightPlan(const Carrier& carrier, const Pose& start, const Pose& goal);

/// A path of poses, resampled densely and parametrised by u, the distance the farthest-moving
/// attachment point has travelled along it.
class GuidedPath {
 public:
  GuidedPath() = default;
  GuidedPath(const Carrier& carrier, const std::vector<CentredPose>& waypoints);

  bool empty() const { return samples_.empty(); }
  size_t size() const { return samples_.size(); }
  double length() const { return u_.empty() ? 0.0 : u_.back(); }
  const CentredPose& sample(size_t i) const { return samples_[i]; }
  double u(size_t i) const { return u_[i]; }

  /// The sample nearest `pose` (max over the attachment points of their distance) among those at
  /// or after `from` and with u at most u(from) + window: the path's progress, only forward.
  size_t Project(const CentredPose& pose, size_t from, double window) const;
  /// The pose at u(index) + distance along the path (the goal beyond its end).
  CentredPose Ahead(size_t index, double distance) const;

 private:
  std::vector<Vec2> arms_;          // q_i - centroid
  mutable std::vector<Vec2> here_;  // Project's scratch: no allocation per step
  std::vector<CentredPose> samples_;
  std::vector<double> u_;
};

/// Point i of the carrier at a centred pose.
Vec2 PointAt(const std::vector<Vec2>& arms, const CentredPose& pose, size_t i);

/// The host pose of a centred pose.
Pose ToHostPose(const Vec2& centroid, const CentredPose& pose);
/// The centred pose of a host pose.
CentredPose FromHostPose(const Vec2& centroid, const Pose& pose);

}  // namespace ladder::guided

#endif  // LADDER_GUIDED_PLANNER_H_
