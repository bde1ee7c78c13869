// Reference solver: the minimum-time motion of a rigid payload carried by n robots, each with its
// own speed bound, by direct transcription on Ipopt (docs/collocation.md). It answers the paper's
// instance and any scene without obstacles; for two equal robots its time is Chen, Suzuki and
// Yamashita's optimum, found by a method independent of theirs.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "collocation_math.h"
#include "ladder/plugin.h"

namespace ladder::collocation {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The motion found, sampled every `dt` from 0 to its time (which is always the last sample):
// along the constant-rate turns between the nodes, or with accelerations (r.rate given) along the
// constant accelerations between them (PoseAt).
template <class Emit>
void Sample(const Problem& problem, const Result& r, double dt, const Emit& emit) {
  std::vector<Vec2> positions(problem.body.size());
  const auto at = [&](double t) {
    if (!r.rate.empty()) {
      const Pose pose = PoseAt(r, t);
      for (size_t i = 0; i < problem.body.size(); ++i) positions[i] = Place(pose, problem.body[i]);
      emit(t, positions);
      return;
    }
    const auto upper = std::upper_bound(r.node_time.begin(), r.node_time.end(), t);
    const size_t k = std::min<size_t>(std::max<ptrdiff_t>(upper - r.node_time.begin(), 1) - 1,
                                      r.path.size() - 2);
    const double span = r.node_time[k + 1] - r.node_time[k];
    const double u = span > 0.0 ? std::clamp((t - r.node_time[k]) / span, 0.0, 1.0) : 1.0;
    const Pose pose = Interpolate(r.path[k], r.path[k + 1], u);
    for (size_t i = 0; i < problem.body.size(); ++i) positions[i] = Place(pose, problem.body[i]);
    emit(t, positions);
  };
  const double total = r.node_time.back();
  const auto count = dt > 0.0 ? static_cast<int64_t>(std::floor(total / dt)) : 0;
  for (int64_t j = 0; j <= count; ++j) {
    const double t = static_cast<double>(j) * dt;
    if (j > 0 && t >= total) break;
    at(t);
  }
  at(total);
}

}  // namespace

class CollocationSolver {
 public:
  static constexpr const char* kName = "collocation";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription =
      "Minimum-time motion of a payload carried by n robots of any speeds (and accelerations, "
      "from rest to rest), direct transcription on Ipopt with mesh refinement; no obstacles";
  static constexpr uint32_t kSceneSupport = LADDER_SCENE_MANY_ROBOTS | LADDER_SCENE_UNEQUAL_ROBOTS;
  static constexpr ParamSpec kParams[] = {
      DoubleParam("tolerance", 1e-4, 1e-7, 1e-1,
                  "the mesh is refined until the motion's time is within this share of the "
                  "relaxed time (the status is then 'optimal')"),
      IntParam("initial_intervals", 16, 4, 4096, "intervals of the first mesh"),
      IntParam("max_intervals", 512, 4, 16384,
               "the finest mesh; where the gap is still open there the status is 'local'"),
      IntParam("max_iterations", 3000, 10, 100000, "Ipopt's iteration limit for each solve"),
      DoubleParam(
          "max_seconds", 60.0, 0.01, 86400.0,
          "wall-clock budget of one instance's solve; where it is spent, the best motion so "
          "far is the answer ('local'), or none")};

  explicit CollocationSolver(const ParamValues& params) {
    options_.tolerance = params.Double("tolerance");
    options_.initial_intervals = static_cast<int>(params.Int("initial_intervals"));
    options_.max_intervals = static_cast<int>(params.Int("max_intervals"));
    options_.max_iterations = static_cast<int>(params.Int("max_iterations"));
    options_.max_seconds = params.Double("max_seconds");
    if (options_.max_intervals < options_.initial_intervals) {
      throw std::invalid_argument("max_intervals (" + std::to_string(options_.max_intervals) +
                                  ") must be at least initial_intervals (" +
                                  std::to_string(options_.initial_intervals) + ")");
    }
  }

  // The paper's instance: A is the payload frame's point (l, 0), B its origin.
  Solution Solve(const Instance& instance, const TrajectorySink& sink) const {
    Problem p;
    p.body = {Vec2(instance.ladder_length, 0.0), Vec2::Zero()};
    p.speed = {instance.max_speed, instance.max_speed};
    const auto pose = [](const Vec2& a, const Vec2& b) {
      const Vec2 d = a - b;
      return Pose{b, std::atan2(d.y(), d.x())};
    };
    p.start = pose(instance.a_start, instance.b_start);
    p.goal = pose(instance.a_goal, instance.b_goal);
    Result r;
    Solution out = Run(p, r);
    out.b_is_robot_b =
        (instance.b_goal - instance.b_start).norm() >= (instance.a_goal - instance.a_start).norm();
    if (sink.wanted() && out.status != LADDER_SOLUTION_UNSOLVED) {
      Sample(p, r, sink.sample_dt(),
             [&](double t, const std::vector<Vec2>& x) { sink(t, x[0], x[1]); });
    }
    return out;
  }

  Solution Solve(const SceneView& scene, const SceneTrajectorySink& sink) const {
    Problem p;
    for (size_t i = 0; i < scene.robot_count(); ++i) {
      const RobotSpec robot = scene.robot(i);
      // +infinity: no bound (the scene gives none); a bound must be positive.
      if (!(robot.max_accel > 0.0)) {
        Solution out;
        out.status = LADDER_SOLUTION_UNSOLVED;
        out.optimal_time = kNaN;
        out.message = "unsolved: robot " + std::to_string(i) + "'s max acceleration (" +
                      std::to_string(robot.max_accel) + ") is not positive";
        return out;
      }
      p.body.push_back(scene.attachment(i));
      p.speed.push_back(robot.max_speed);
      p.accel.push_back(robot.max_accel);
    }
    // Robots without a bound are unbounded; with none at all, the speeds-only problem.
    if (std::none_of(p.accel.begin(), p.accel.end(), [](double a) { return std::isfinite(a); })) {
      p.accel.clear();
    }
    p.start = scene.start_pose();
    p.goal = scene.goal_pose();
    Result r;
    Solution out = Run(p, r);
    if (sink.wanted() && out.status != LADDER_SOLUTION_UNSOLVED) {
      Sample(p, r, sink.sample_dt(), sink);
    }
    return out;
  }

 private:
  Solution Run(const Problem& p, Result& last) const {
    last = collocation::Solve(p, options_);
    Solution out;
    out.c = out.delta = kNaN;
    out.lower_bound = last.lower_bound;
    out.iterations = last.iterations;
    out.mesh_intervals = last.intervals;
    out.counterclockwise = last.counterclockwise;
    out.message = std::string(StatusName(last.status)) + ": " + last.message;
    switch (last.status) {
      case Status::kOptimal:
        out.status = LADDER_SOLUTION_OPTIMAL;
        out.optimal_time = last.time;
        break;
      case Status::kLocal:
        out.status = LADDER_SOLUTION_LOCAL;
        out.optimal_time = last.time;
        break;
      default:
        out.status = LADDER_SOLUTION_UNSOLVED;
        out.optimal_time = kNaN;
        out.mesh_intervals = -1;
        break;
    }
    return out;
  }

  Options options_;
};

}  // namespace ladder::collocation

LADDER_EXPORT_SOLVER(ladder::collocation::CollocationSolver)
