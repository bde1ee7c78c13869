#include "reference.h"

#include <cmath>
#include <utility>

#include "pose_query.h"
#include "scene_model.h"
#include "simulation.h"

namespace ladder {

const char* SolutionStatusName(int32_t status) {
  switch (status) {
    case LADDER_SOLUTION_TRANSLATION:
      return "translation";
    case LADDER_SOLUTION_THEOREM1:
      return "theorem1";
    case LADDER_SOLUTION_THEOREM2:
      return "theorem2";
    case LADDER_SOLUTION_OPTIMAL:
      return "optimal";
    case LADDER_SOLUTION_LOCAL:
      return "local";
    default:
      return "unsolved";
  }
}

namespace {

// The rest of a solve, once the solver returned: its answer read and checked.
ReferenceResult Finish(ladder_solution& solution, ReferenceResult result) {
  solution.message[sizeof solution.message - 1] = '\0';
  result.status = static_cast<ladder_solution_status>(solution.status);
  result.optimal_time = solution.optimal_time;
  result.c = solution.c;
  result.delta = solution.delta;
  result.b_is_robot_b = solution.b_is_robot_b != 0;
  result.counterclockwise = solution.counterclockwise != 0;
  result.message = solution.message;
  result.lower_bound = solution.lower_bound;
  result.iterations = solution.iterations;
  result.mesh_intervals = solution.mesh_intervals;
  result.ok = result.status != LADDER_SOLUTION_UNSOLVED && std::isfinite(result.optimal_time) &&
              result.optimal_time >= 0.0;
  if (result.status != LADDER_SOLUTION_UNSOLVED && !result.ok) {
    result.message = "solver returned the unusable time " + std::to_string(result.optimal_time);
  } else if (result.ok && result.optimal_time < result.lower_bound * (1.0 - 1e-9)) {
    // NaN (no bound given) compares false. A time below the solver's own bound is a bug in it.
    result.ok = false;
    result.message = "solver returned the time " + std::to_string(result.optimal_time) +
                     ", below the lower bound " + std::to_string(result.lower_bound) +
                     " it reported itself";
  }
  return result;
}

}  // namespace

ReferenceResult SolveReference(const PluginInfo& solver, const ParamArguments& values,
                               const Instance& instance, double sample_dt) {
  PluginObject object(solver, values);
  const ladder_instance c_instance = ToC(instance);
  ladder_solution solution{};
  solution.struct_size = sizeof solution;
  solution.optimal_time = std::nan("");
  solution.lower_bound = std::nan("");
  solution.iterations = -1;
  solution.mesh_intervals = -1;
  char error[512] = "";
  ReferenceResult result;
  if (sample_dt > 0.0) {
    solution.sample_dt = sample_dt;
    solution.sink_context = &result.trajectory;
    solution.sink = [](void* context, double t, ladder_vec2 a, ladder_vec2 b) {
      static_cast<std::vector<ReferenceSample>*>(context)->push_back({t, ToVec2(a), ToVec2(b)});
    };
  }
  if (object.table().solver_solve(object.get(), &c_instance, &solution, error, sizeof error) !=
      LADDER_OK) {
    result.message = std::string("solver '") + solver.table->name + "' failed: " + error;
    return result;
  }
  return Finish(solution, std::move(result));
}

ReferenceResult SolveSceneReference(const PluginInfo& solver, const ParamArguments& values,
                                    const Scene& scene, double sample_dt) {
  PluginObject object(solver, values);
  const SceneC c_scene(scene);
  PoseQuery pose_query(scene);
  ladder_solution solution{};
  solution.struct_size = sizeof solution;
  solution.pose_query = pose_query.c();
  solution.optimal_time = std::nan("");
  solution.lower_bound = std::nan("");
  solution.iterations = -1;
  solution.mesh_intervals = -1;
  char error[512] = "";
  ReferenceResult result;
  if (sample_dt > 0.0) {
    solution.sample_dt = sample_dt;
    solution.scene_sink_context = &result.scene_trajectory;
    solution.scene_sink = [](void* context, double t, const ladder_vec2* positions,
                             uint32_t robot_count) {
      SceneReferenceSample& s =
          static_cast<std::vector<SceneReferenceSample>*>(context)->emplace_back();
      s.t = t;
      s.positions.reserve(robot_count);
      for (uint32_t i = 0; i < robot_count; ++i) s.positions.push_back(ToVec2(positions[i]));
    };
  }
  if (object.table().solver_solve_scene(object.get(), &c_scene.c(), &solution, error,
                                        sizeof error) != LADDER_OK) {
    result.message = std::string("solver '") + solver.table->name + "' failed: " + error;
    return result;
  }
  return Finish(solution, std::move(result));
}

}  // namespace ladder
