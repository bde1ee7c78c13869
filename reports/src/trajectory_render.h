// Pictures of a motion in the plane, in the style of the paper's Figs. 2, 5, 6, 8, 10, 12 and 13:
// the payload (the ladder, or the polygon of n attachment points) drawn at evenly spaced times,
// lighter early and darker late; the robots as disks of their radius at start and goal; every
// robot's path; the scene's obstacles and bounds; optionally a second motion (the optimal one)
// over it. Also one frame of an animation: the motion up to a time, with a time stamp and sigma.
#ifndef LADDER_REPORTS_TRAJECTORY_RENDER_H_
#define LADDER_REPORTS_TRAJECTORY_RENDER_H_

#include <optional>
#include <string>
#include <vector>

#include "canvas.h"

namespace ladder::reports {

/// The positions of n >= 2 robots over time, and the payload's attachment points when the world
/// reports them apart from the robots (empty: the payload is drawn through the robots). The
/// paper's two robots are robot 0 (A) and robot 1 (B).
struct Motion {
  std::vector<double> t;
  std::vector<std::vector<Vec2>> robots;       ///< robots[i][k]: robot i at sample k
  std::vector<std::vector<Vec2>> attachments;  ///< attachments[i][k], or empty
  std::vector<std::vector<double>> sigma;      ///< sigma[i][k] in percent; empty when not known
  size_t size() const { return t.size(); }
  size_t robot_count() const { return robots.size(); }
};

/// What a motion is drawn with.
struct TrajectoryView {
  std::string title;
  std::vector<std::string> notes;  ///< lines under the title, e.g. "N = 473 steps"
  Motion motion;
  std::optional<Motion> overlay;  ///< drawn dashed (e.g. the optimal motion)
  std::string motion_label = "motion", overlay_label = "optimal";
  std::vector<Vec2> goals;                      ///< robot i's goal, one per robot
  std::vector<double> robot_radii;              ///< robot i's radius, one per robot
  std::vector<std::vector<Vec2>> obstacles;     ///< simple polygons, drawn filled under the motion
  std::optional<std::pair<Vec2, Vec2>> bounds;  ///< the workspace [min, max], drawn as a frame
  /// The part that met an obstacle at the motion's last sample (robot i < n, the payload n):
  /// drawn in red there.
  std::optional<size_t> collision_part;
  int snapshots = 12;  ///< payload positions drawn, evenly spaced in time (first and last included)
};

/// Checks that `view` can be drawn: its motion (and overlay) non-empty, of two robots or more,
/// every column as long as the times, one goal and one radius per robot, the overlay of as many
/// robots.
/// @throws std::invalid_argument saying what is wrong
void CheckTrajectoryView(const TrajectoryView& view);

/// The whole motion. @throws std::invalid_argument for an empty motion, fewer than two robots,
/// or mismatched lengths (of the columns, the goals or the radii).
Canvas RenderTrajectory(const TrajectoryView& view, const ImageSize& size);

/// One animation frame: the motion up to sample `index`, the payload and robots there, and
/// "t = ..." with every robot's sigma (the largest for more than two); the frame's scale is that
/// of the whole motion.
Canvas RenderTrajectoryFrame(const TrajectoryView& view, size_t index, const ImageSize& size);

/// Robot i's colour in these pictures (A and B of the paper's figures are robots 0 and 1): the
/// palette's, then the palette's darker for robots beyond it.
Color RobotColor(size_t robot);

/// The colour of a part in collision.
inline constexpr Color kCollisionColor{200, 0, 0};
/// An obstacle's fill and the edges of obstacles and bounds.
inline constexpr Color kObstacleColor{222, 214, 198};
inline constexpr Color kObstacleEdgeColor{110, 100, 85};

}  // namespace ladder::reports

#endif  // LADDER_REPORTS_TRAJECTORY_RENDER_H_
