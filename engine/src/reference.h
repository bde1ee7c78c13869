// Calling a solver plugin for the reference (optimal) time of an instance.
#ifndef LADDER_ENGINE_REFERENCE_H_
#define LADDER_ENGINE_REFERENCE_H_

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "ladder/plugin.h"
#include "plugin_registry.h"
#include "scene_model.h"

namespace ladder {

/// One sample of a reference motion, in world units.
struct ReferenceSample {
  double t;
  Vec2 a, b;
};

/// One sample of a reference motion of n robots (a scene's), in world units.
struct SceneReferenceSample {
  double t;
  std::vector<Vec2> positions;
};

struct ReferenceResult {
  bool ok = false;  ///< false: the solver failed (error) or said "unsolved"
  ladder_solution_status status = LADDER_SOLUTION_UNSOLVED;
  double optimal_time = 0.0;
  double c = 0.0;
  double delta = 0.0;
  bool b_is_robot_b = true;      ///< the instance's B is the paper's B (travels farther)
  bool counterclockwise = true;  ///< sense of rotation of the reference motion
  std::string message;
  double lower_bound = std::nan("");        ///< ABI 1.6: the bound the solver proved (NaN: none)
  int iterations = -1;                      ///< ABI 1.6: the solver's iterations (-1: not given)
  int mesh_intervals = -1;                  ///< ABI 1.6: its final mesh (-1: not given)
  std::vector<ReferenceSample> trajectory;  ///< filled when asked for (sample_dt > 0)
  std::vector<SceneReferenceSample> scene_trajectory;  ///< a scene's, when asked for
};

/// The most samples of a reference motion the engine asks for: `solve --trajectory-dt` refuses a
/// finer step, and a recorded run samples its optimal motion more coarsely than dt instead.
inline constexpr int64_t kMaxReferenceSamples = 1'000'000;

/// "unsolved", "translation", "theorem1", "theorem2", "optimal", "local".
const char* SolutionStatusName(int32_t status);

/// Runs the solver once; failures are reported in the result, never thrown (except a solver
/// that cannot be created, which throws RuntimeFailure). With sample_dt > 0 the solver is asked
/// for its motion sampled every sample_dt (world time units).
ReferenceResult SolveReference(const PluginInfo& solver, const ParamArguments& values,
                               const Instance& instance, double sample_dt = 0.0);

/// The solver's answer for a scene (ABI 1.4 solver_solve_scene; the plugin must have it). With
/// sample_dt > 0 its motion is asked for, into scene_trajectory. Failures as SolveReference.
ReferenceResult SolveSceneReference(const PluginInfo& solver, const ParamArguments& values,
                                    const Scene& scene, double sample_dt = 0.0);

}  // namespace ladder

#endif  // LADDER_ENGINE_REFERENCE_H_
