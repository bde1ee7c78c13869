// Reference solver for scenes with obstacles: the payload's path in SE(2) planned by OMPL's RRT*
// with the engine's own collision check (the host's pose query, plugin ABI 1.7), its cost the
// time to carry the payload along it within every robot's speed bound (docs/obstacles.md).
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <tuple>
#include <vector>

#include "carry_planner.h"
#include "ladder/plugin.h"

namespace ladder::ompl_planner {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Solution Unsolved(std::string message) {
  Solution out;
  out.status = LADDER_SOLUTION_UNSOLVED;
  out.optimal_time = out.c = out.delta = kNaN;
  out.message = "unsolved: " + std::move(message);
  return out;
}

}  // namespace

class OmplPlannerSolver {
 public:
  static constexpr const char* kName = "ompl_planner";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription =
      "Payload path among obstacles by OMPL's RRT*, its cost the time to carry it within every "
      "robot's speed bound; seeded, an iteration budget";
  static constexpr uint32_t kSceneSupport =
      LADDER_SCENE_MANY_ROBOTS | LADDER_SCENE_UNEQUAL_ROBOTS | LADDER_SCENE_OBSTACLES;
  static constexpr ParamSpec kParams[] = {
      IntParam("max_iterations", 8000, 10, 2000000,
               "RRT*'s iterations: the budget that makes a plan reproducible for its seed (each "
               "adds at most one node, about 0.3 kB: the cap bounds a plan's memory)"),
      DoubleParam(
          "max_seconds", 10.0, 0.001, 86400.0,
          "wall-clock guard over RRT* and the tightening: a plan stopped by it says so, and is not "
          "reproducible"),
      IntParam("seed", 1, 0, 4294967295LL, "seeds every random draw of the plan"),
      DoubleParam("resolution", 1e-3, 1e-6, 0.1,
                  "the finest step of a motion's collision check, in payload diameters (steps "
                  "are as long as the clearance allows, never shorter than this)"),
      DoubleParam("range", 0.2, 0.01, 100.0,
                  "RRT*'s longest edge: the time the slowest robot takes to move this many "
                  "payload diameters"),
      DoubleParam("goal_bias", 0.05, 0.0, 1.0, "RRT*'s share of samples drawn at the goal"),
      BoolParam("shortcut", true,
                "shorten the found path by direct free steps between its poses (deterministic)"),
      IntParam("tighten", 5000, 0, 1000000,
               "partial shortcuts drawn from the seed after the shortcut, between places inside "
               "the path's steps: they tighten it round the obstacles it passes (0: none)")};

  explicit OmplPlannerSolver(const ParamValues& params) {
    options_.max_iterations = params.Int("max_iterations");
    options_.max_seconds = params.Double("max_seconds");
    options_.seed = static_cast<uint64_t>(params.Int("seed"));
    options_.resolution = params.Double("resolution");
    options_.range = params.Double("range");
    options_.goal_bias = params.Double("goal_bias");
    options_.shortcut = params.Bool("shortcut");
    options_.tighten = params.Int("tighten");
  }

  Solution Solve(const SceneView& scene, const SceneTrajectorySink& sink) const {
    if (!scene.has_pose_query()) {
      return Unsolved("this host answers no pose queries; ompl_planner needs ladder ABI 1.7");
    }
    Problem p;
    for (size_t i = 0; i < scene.robot_count(); ++i) {
      const RobotSpec robot = scene.robot(i);
      if (std::isfinite(robot.max_accel)) {
        return Unsolved("robot " + std::to_string(i) +
                        " has a max acceleration, and ompl_planner models speed bounds only; "
                        "for a scene without obstacles use the solver collocation");
      }
      p.body.push_back(scene.attachment(i));
      p.speed.push_back(robot.max_speed);
    }
    p.start = scene.start_pose();
    p.goal = scene.goal_pose();
    SetBox(scene, p);
    p.is_free = [&scene](const Pose& pose) { return !scene.PoseCollision(pose).has_value(); };
    p.clearance = [&scene](const Pose& pose) { return scene.PoseClearance(pose); };
    const Result r = Plan(p, options_);
    Solution out;
    out.c = out.delta = kNaN;
    out.lower_bound = ChordTime(p.body, p.speed, p.start, p.goal);
    out.iterations = static_cast<int>(std::min<int64_t>(r.iterations, 2147483647));
    out.message = std::string(StatusName(r.status)) + ": " + r.message;
    if (r.status != Status::kSolved) {
      out.status = LADDER_SOLUTION_UNSOLVED;
      out.optimal_time = kNaN;
      return out;
    }
    // A path found is a real motion, not shown optimal: "local", as a numerical solver's.
    out.status = LADDER_SOLUTION_LOCAL;
    out.optimal_time = r.time;
    if (sink.wanted()) {
      const Motion motion(p.body, p.speed, r.path);
      std::vector<Vec2> positions(p.body.size());
      const auto emit = [&](double t) {
        const Pose pose = motion.At(t);
        for (size_t i = 0; i < p.body.size(); ++i) positions[i] = Place(pose, p.body[i]);
        sink(t, positions);
      };
      const double dt = sink.sample_dt();
      for (int64_t j = 0; dt > 0.0 && static_cast<double>(j) * dt < r.time; ++j) {
        emit(static_cast<double>(j) * dt);
      }
      emit(r.time);
    }
    return out;
  }

 private:
  // Where the payload's centroid may be: the workspace bounds, or the box around the start, the
  // goal and the obstacles grown by the payload's diameter.
  static void SetBox(const SceneView& scene, Problem& p) {
    std::tie(p.box_min, p.box_max) = scene.PlanningBox();
  }

  Options options_;
};

}  // namespace ladder::ompl_planner

LADDER_EXPORT_SOLVER(ladder::ompl_planner::OmplPlannerSolver)
