// Pictures of a motion in the plane, in the style of the paper's Figs. 2, 5, 6, 8, 10, 12 and 13:
// the ladder drawn at evenly spaced times, lighter early and darker late; the robots as disks of
// their radius at start and goal; both robots' paths; optionally a second motion (the optimal one)
// over it. Also one frame of an animation: the motion up to a time, with a time stamp and sigma.
#ifndef LADDER_REPORTS_TRAJECTORY_RENDER_H_
#define LADDER_REPORTS_TRAJECTORY_RENDER_H_

#include <optional>
#include <string>
#include <vector>

#include "canvas.h"

namespace ladder::reports {

/// Robot positions over time (and the ladder's ends when the world reports them apart from the
/// robots; empty: the ladder is drawn between the robots).
struct Motion {
  std::vector<double> t;
  std::vector<Vec2> a, b;
  std::vector<Vec2> end_a, end_b;
  std::vector<double> sigma_a, sigma_b;  ///< percent; empty when not known
  size_t size() const { return t.size(); }
};

struct TrajectoryView {
  std::string title;
  std::vector<std::string> notes;  ///< lines under the title, e.g. "N = 473 steps"
  Motion motion;
  std::optional<Motion> overlay;  ///< drawn dashed (e.g. the optimal motion)
  std::string motion_label = "motion", overlay_label = "optimal";
  Vec2 goal_a = Vec2::Zero(), goal_b = Vec2::Zero();
  double robot_radius = 10.0;
  int snapshots = 12;  ///< ladder positions drawn, evenly spaced in time (first and last included)
};

/// The whole motion. @throws std::invalid_argument for an empty motion or mismatched lengths.
Canvas RenderTrajectory(const TrajectoryView& view, const ImageSize& size);

/// One animation frame: the motion up to sample `index`, the ladder and robots there, and
/// "t = ..." with sigma of both robots; the frame's scale is that of the whole motion.
Canvas RenderTrajectoryFrame(const TrajectoryView& view, size_t index, const ImageSize& size);

/// Robot A's and B's colours in these pictures.
Color RobotColor(int robot);

}  // namespace ladder::reports

#endif  // LADDER_REPORTS_TRAJECTORY_RENDER_H_
