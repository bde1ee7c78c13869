// One run of one instance: a world plugin and two controller instances (one per robot), stepped
// until both robots are within the tolerance of their goals or max_steps is reached
// (docs/model.md). This is the engine's hot loop.
#ifndef LADDER_ENGINE_SIMULATION_H_
#define LADDER_ENGINE_SIMULATION_H_

#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ladder/plugin.h"
#include "plugin_registry.h"
#include "scene_model.h"

namespace ladder {

/// kInterrupted: stopped from outside (SimulationOptions::stop) before it ended; such a run is not
/// a result and is never stored.
/// kCollision: a state of a scene's run met an obstacle or left the bounds (docs/scenes.md).
enum class RunStatus { kReached, kTimeout, kError, kInterrupted, kCollision };
const char* RunStatusName(RunStatus status);

/// Summary of one run. Sigma is sampled at every visited state t = 0..steps, for both robots.
struct RunMetrics {
  RunStatus status = RunStatus::kError;
  int64_t steps = 0;  ///< N: the step at which both robots were within tolerance
  bool reached = false;
  double max_sigma = 0.0;      ///< max over t and R of sigma_R(t) = 100 |x_R(t)| / l, percent
  double mean_sigma = 0.0;     ///< mean over t and R
  double path_length_a = 0.0;  ///< distance travelled by robot A
  double path_length_b = 0.0;
  double final_error_a = 0.0;  ///< |g_A - p_A| at the end
  double final_error_b = 0.0;
  double max_sigma_a = 0.0;  ///< max over t of sigma_A(t)
  double max_sigma_b = 0.0;
  std::string error;  ///< set when status is kError or kCollision, and for a timeout by max_wall_s
  int64_t wall_us = 0;  ///< wall-clock time of the loop
  /// Scene runs (SimulateScene) only; empty or unset for the paper's loop.
  std::vector<double> path_length;      ///< per robot
  std::vector<double> final_error;      ///< per robot
  std::vector<double> robot_max_sigma;  ///< per robot
  int64_t collision_step = -1;          ///< the state t that collided (kCollision)
  std::string collision_part;           ///< "robot 2" or "the payload" (kCollision)
  double clearance = HUGE_VAL;  ///< the smallest clearance over the states (scene.h Clearance)
};

/// One state of a recorded run.
struct TrajectorySample {
  double t;
  Vec2 a, b;          ///< robot positions
  Vec2 end_a, end_b;  ///< ladder ends
  double sigma_a, sigma_b;
};

/// An instance of a plugin, destroyed with it. Non-copyable.
class PluginObject {
 public:
  /// Calls create_with_texts when the plugin has it (ABI 1.1), create otherwise.
  /// @throws RuntimeFailure with the plugin's message if creation fails.
  PluginObject(const PluginInfo& info, const ParamArguments& arguments);
  ~PluginObject();
  PluginObject(const PluginObject&) = delete;
  PluginObject& operator=(const PluginObject&) = delete;
  void* get() const { return self_; }
  const ladder_plugin& table() const { return *table_; }
  /// The resources this instance holds exclusively (ABI 1.3), in the order the plugin names
  /// them, without repeats; empty when the plugin names none or predates 1.3.
  /// @throws RuntimeFailure with the plugin's message when it fails or names a malformed list.
  std::vector<std::string> ExclusiveResources() const;

 private:
  const ladder_plugin* table_;
  void* self_;
};

/// The run's settings that are not part of the instance.
struct SimulationOptions {
  double tolerance = 0.5;
  int64_t max_steps = 100000;
  /// Wall-clock limit of the run in seconds (0: none); past it the run ends as kTimeout with a
  /// message. Checked every 64 steps, so a step loop pays for the clock only then.
  double max_wall_s = 0.0;
  /// When given and set (by another thread), the run ends as kInterrupted at its next step.
  const std::atomic<bool>* stop = nullptr;
};

/// Runs one instance. Plugin failures (create, reset, step, a throwing or non-finite controller)
/// end the run with status kError and a message; they never throw. `trajectory`, if given,
/// receives every state (it is the only thing that allocates during the loop).
RunMetrics Simulate(const PluginInfo& world, const ParamArguments& world_values,
                    const PluginInfo& controller, const ParamArguments& controller_values,
                    const Instance& instance, const SimulationOptions& options,
                    std::vector<TrajectorySample>* trajectory = nullptr);

/// One robot's controller: a plugin and its values (both must outlive the run).
struct RobotController {
  const PluginInfo* plugin;
  const ParamArguments* values;
};

/// The same with robot A's and robot B's own controllers (a mixed pair, docs/capabilities.md).
RunMetrics Simulate(const PluginInfo& world, const ParamArguments& world_values,
                    const std::array<RobotController, 2>& controllers, const Instance& instance,
                    const SimulationOptions& options,
                    std::vector<TrajectorySample>* trajectory = nullptr);

/// One state of a recorded run of a scene: every robot and every attachment point.
struct SceneSample {
  double t = 0.0;
  std::vector<Vec2> position, attachment;
  std::vector<double> sigma;  ///< 100 |x_i| / l_ref per robot
};

/// Runs one scene (docs/scenes.md): n controller instances, one per robot, and the world, through
/// the scene functions of ABI 1.4 (a plugin with only the paper's functions is adapted, which only
/// a paper-shaped scene allows: WhyPluginCannotRun). Every visited state is checked for collisions
/// (FindCollision); the first ends the run as kCollision. Sigma is 100 |x_i| / l_ref. `trajectory`
/// receives robots 0 and 1 and their attachment points (for two-robot scenes), `scene_trajectory`
/// every robot's. Never throws.
RunMetrics SimulateScene(const PluginInfo& world, const ParamArguments& world_values,
                         const PluginInfo& controller, const ParamArguments& controller_values,
                         const Scene& scene, const SimulationOptions& options,
                         std::vector<TrajectorySample>* trajectory = nullptr,
                         std::vector<SceneSample>* scene_trajectory = nullptr);

/// The same with each robot's own controller (`controllers` has one entry per robot).
RunMetrics SimulateScene(const PluginInfo& world, const ParamArguments& world_values,
                         const std::vector<RobotController>& controllers, const Scene& scene,
                         const SimulationOptions& options,
                         std::vector<TrajectorySample>* trajectory = nullptr,
                         std::vector<SceneSample>* scene_trajectory = nullptr);

}  // namespace ladder

#endif  // LADDER_ENGINE_SIMULATION_H_
