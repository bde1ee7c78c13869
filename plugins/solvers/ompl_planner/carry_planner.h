// The ompl_planner solver's planning, apart from the plugin's glue so that it is tested alone
// (docs/obstacles.md): a path of the payload's poses in SE(2) among obstacles, found by OMPL's
// RRT* with the time to carry the payload as its cost, and that path timed as a real motion.
#ifndef LADDER_PLUGINS_OMPL_PLANNER_CARRY_PLANNER_H_
#define LADDER_PLUGINS_OMPL_PLANNER_CARRY_PLANNER_H_

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "ladder/scene.h"

namespace ladder::ompl_planner {

/// A payload to carry: its attachment points, the robots' speeds, and the scene's geometry as two
/// functions of a pose (the host's pose query in the plugin; any geometry in tests).
struct Problem {
  std::vector<Vec2> body;     ///< q_i in the payload's frame
  std::vector<double> speed;  ///< v_i > 0, robot i's speed bound
  Pose start, goal;           ///< the payload's start and goal poses
  Vec2 box_min, box_max;      ///< where the payload's centroid is sampled
  /// Whether the payload at a pose (robots on their attachment points) is free of collisions.
  std::function<bool(const Pose&)> is_free;
  /// The clearance of a free pose: how far every robot and the payload are from every obstacle
  /// (0 in contact; at least the largest distance any of them may move and stay free).
  std::function<double(const Pose&)> clearance;
};

struct Options {
  /// RRT*'s iterations: the budget that makes a plan reproducible.
  int64_t max_iterations = 8000;
  double max_seconds = 10.0;  ///< the wall-clock guard on top of it
  uint64_t seed = 1;          ///< seeds every random draw of the plan
  double resolution = 1e-3;   ///< of l_ref: the finest step of a motion's collision check
  double range = 0.2;         ///< of l_ref: the longest edge RRT* adds, in the slowest robot's
                              ///< time to move that far
  double goal_bias = 0.05;    ///< RRT*'s share of samples drawn at the goal
  bool shortcut = true;       ///< shorten the found path by direct connections between poses
  /// Partial shortcuts drawn (from the seed) after the shortcut: tighten the path round the
  /// obstacles it passes. 0: none.
  int64_t tighten = 5000;
};

enum class Status { kSolved, kApproximate, kNone };

/// "solved", "approximate", "none within budget".
const char* StatusName(Status status);

struct Result {
  Status status = Status::kNone;
  double time = 0.0;       ///< the path's time as a motion within every speed bound (kSolved)
  std::vector<Pose> path;  ///< the poses, start to goal (or the closest state), angles unwrapped
  int64_t iterations = 0;  ///< RRT*'s iterations
  double seconds = 0.0;    ///< wall-clock time of the plan
  bool stopped_by_clock = false;  ///< max_seconds ran out before max_iterations
  double goal_gap = 0.0;       ///< approximate: the closest state's distance to the goal, in time
  double planner_time = 0.0;   ///< RRT*'s own cost of the path, before the shortcuts
  double shortcut_time = 0.0;  ///< its cost after the greedy shortcut, before tightening
  std::string message;         ///< one sentence: what was found, with what effort
};

/// Plans the payload's path from start to goal. Deterministic for a given seed when
/// max_iterations ends the plan (stopped_by_clock is false).
/// @throws std::invalid_argument when the problem is malformed (fewer than two points, a speed
/// that is not positive, an empty box, a start or goal in collision).
Result Plan(const Problem& problem, const Options& options);

/// The time no motion between two poses can beat: max_i |P_i(b) - P_i(a)| / v_i.
double ChordTime(const std::vector<Vec2>& body, const std::vector<double>& speed, const Pose& a,
                 const Pose& b);

/// The payload's motion along a path of poses (each step turning the short way round, as OMPL's
/// SE(2) interpolates) at the greatest speed every robot's bound allows, cut into pieces each
/// turning at most 1e-4 rad, every piece at a rate that keeps each robot within its bound: a
/// rigorous upper bound on the integral of max_i |dP_i/ds| / v_i, within about 1e-4 of it.
class Motion {
 public:
  Motion(std::vector<Vec2> body, std::vector<double> speed, const std::vector<Pose>& path);
  double duration() const { return times_.empty() ? 0.0 : times_.back(); }
  /// The pose at time t (clamped to [0, duration()]).
  Pose At(double t) const;

 private:
  std::vector<Pose> poses_;    ///< the pieces' ends
  std::vector<double> times_;  ///< when each is reached
};

}  // namespace ladder::ompl_planner

#endif  // LADDER_PLUGINS_OMPL_PLANNER_CARRY_PLANNER_H_
