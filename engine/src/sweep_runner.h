// Running every point of a sweep on all cores and storing one row per point in the results DB.
// Parallelism lives here and only here (oneTBB): a pipeline hands small chunks of points to the
// worker threads (each point builds its own plugin objects), and one writer thread stores each
// row as its point finishes, in point order unless a slower point holds it up for more than half
// a second (then it is written without waiting). So the DB holds the same rows whatever the number
// of threads (wall_us aside, which is a measurement), though not always in the same order (row
// ids), and a finished point is stored within about a second whatever runs beside it.
// Points whose plugins name exclusive resources (ABI 1.3: a robot) never run beside another point
// naming one of the same; one that must wait holds no worker (exclusive_scheduler.h).
// The writer is also the sweep's watchdog: Ctrl-C or SIGTERM stops the runs in flight at their
// next step, a second signal (or a plugin calling exit()) stores what is finished, marks the
// experiment interrupted and ends the process at once.
#ifndef LADDER_ENGINE_SWEEP_RUNNER_H_
#define LADDER_ENGINE_SWEEP_RUNNER_H_

#include <atomic>
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "config.h"
#include "instance.h"
#include "plugin_registry.h"
#include "reference.h"
#include "results_store.h"
#include "scene_model.h"
#include "sweep.h"

namespace ladder {

struct SweepOptions {
  int threads = 0;              ///< 0: all cores
  uint64_t commit_rows = 1024;  ///< rows per transaction at most; rows wait at most 0.5 s for one
  uint32_t shard_index = 0;     ///< run only points i with i % shard_count == shard_index
  uint32_t shard_count = 1;
  std::vector<uint64_t> skip;  ///< points already stored (--resume), any order
  bool progress = false;       ///< a progress line on stderr, redrawn in place
  /// Called on the writer thread, with no lock held, as points finish: the points finished so far
  /// and those this call has to run (SweepSummary::planned), at most about every 0.1 s and once
  /// at the end (done == planned when every point ran). Returning false (or throwing) stops the
  /// sweep as a first Ctrl-C does: the runs in flight stop at their next step, every finished row
  /// is stored, and the summary says interrupted and cancelled. May be empty.
  std::function<bool(uint64_t done, uint64_t planned)> on_progress;
};

struct SweepSummary {
  bool interrupted = false;  ///< SIGINT/SIGTERM arrived, or on_progress stopped the sweep, before
                             ///< every point ran; the rows stored so far are complete
  bool cancelled = false;    ///< on_progress asked to stop
  uint64_t planned = 0;      ///< points this call had to run (shard and resume applied)
  uint64_t points = 0, reached = 0, timeout = 0, error = 0;
  uint64_t collision = 0;  ///< runs of scenes that met an obstacle or left the bounds
  int64_t steps = 0;
  double wall_seconds = 0.0;
};

/// A config, its --set overrides and its sweep: what every point is made from.
struct SweepInput {
  /// @throws InputError for malformed TOML or a bad override (checked before, as a rule).
  SweepInput(std::string text_in, std::string source_name_in, std::vector<std::string> overrides_in,
             SweepPlan plan_in, std::vector<std::string> sweeps_in = {})
      : text(std::move(text_in)),
        source_name(std::move(source_name_in)),
        overrides(std::move(overrides_in)),
        sweeps(std::move(sweeps_in)),
        plan(std::move(plan_in)),
        document(text, source_name, overrides) {}

  std::string text;
  std::string source_name;
  std::vector<std::string> overrides;
  std::vector<std::string> sweeps;  ///< the --sweep arguments `plan` was made with
  SweepPlan plan;
  ConfigDocument document;  ///< `text` with `overrides`, parsed once; every point is read from it
};

/// Reference solves shared by the points of a sweep: the optimal time depends only on the
/// instance and the solver's parameters, so each is solved once (thread-safe).
class ReferenceCache {
 public:
  ReferenceCache();
  ~ReferenceCache();
  ReferenceCache(const ReferenceCache&) = delete;
  ReferenceCache& operator=(const ReferenceCache&) = delete;
  /// The solver's answer for the instance (without trajectory), solved on first use.
  ReferenceResult Solve(const PluginInfo& solver, const ParamArguments& values,
                        const Instance& instance);
  /// The solver's answer for a scene (SolveSceneReference, without motion), solved on first use:
  /// the points of a sweep that share a scene (e.g. over controllers) share its solve.
  /// `scene_sha256` is SceneSha256(scene), which the caller has for the row anyway.
  ReferenceResult SolveScene(const PluginInfo& solver, const ParamArguments& values,
                             const Scene& scene, const std::string& scene_sha256);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A point's results: its DB row, and what a row leaves out but a single run reports.
/// What a run of a scene (not the paper's path) measures beyond the row's columns.
struct SceneRunMetrics {
  size_t robot_count = 0;
  size_t obstacle_count = 0;
  std::vector<double> path_length, final_error, max_sigma;  ///< per robot
  double clearance = HUGE_VAL;  ///< the smallest over the states (+infinity: nothing to meet)
  int64_t collision_step = -1;  ///< the state that collided, or -1
  std::string collision_part;   ///< "robot 2", "the payload" ("" without a collision)
};

struct PointResult {
  RunRecord row;
  double final_error_a = 0.0, final_error_b = 0.0;  ///< |g - p| of each robot at the end
  std::optional<ReferenceResult> reference;         ///< the solver's answer, without motion
  std::optional<SceneRunMetrics> scene;             ///< runs of a scene only
};

/// What a point poses: the paper's instance when the config gives [instance], and the scene
/// (SceneOfInstance of it with [scene]'s obstacles, or [scene]'s own).
struct PointProblem {
  std::optional<Instance> instance;
  Scene scene;
  /// Whether the run goes through the paper's functions exactly as before scenes existed: an
  /// [instance] whose scene needs nothing beyond the paper's, and plugins that have them.
  bool paper = false;
};

/// The problem of a resolved config, checked: the instance (BuildInstance), the scene
/// (BuildScene) and the plugins able to run it (WhyPluginCannotRun). @throws InputError starting
/// with where ([instance] or [scene] in the file).
PointProblem BuildProblem(const ExperimentConfig& config);

/// The reference of a resolved config's problem from its [solver] (which it must have), as a run
/// of it solves it: the paper's instance through the solver's paper function where the run goes
/// through the paper's functions or the scene is the paper's and the solver has them, else
/// through its scene function. With sample_dt > 0 the motion is sampled too (into trajectory or
/// scene_trajectory).
ReferenceResult SolveProblemReference(const ExperimentConfig& config, const PointProblem& problem,
                                      double sample_dt);

/// The part of a point after its config is resolved and its instance built: paper frame,
/// reference solve (if [solver]; sampled into row.optimal when `record`), simulation (recorded
/// into row.trajectory when `record`) and ratio. Fills every field of the row but point_index,
/// point_key, controller, world, solver and params_json, in place, so that what was filled before
/// a throw stays. The sweep's points and a single run both go through it, so each number is
/// computed in one place. A ratio that overflows makes the row an error. `cache` and `stop` may
/// be null (see RunPoint).
/// @throws what the solver or the plugins throw (RunPoint turns it into an error row).
void RunResolvedPoint(const ExperimentConfig& config, const PointProblem& problem, bool record,
                      ReferenceCache* cache, const std::atomic<bool>* stop, PointResult& result);

/// One point: config, instance, reference solve (if [solver]) and simulation, as a DB row, with
/// the trajectories when [run] record selects it. A point that fails in any way is a row with
/// status "error" and the message; it never throws. `cache` may be null. When `stop` is given and
/// set while the point runs, its status is "interrupted": not a result, never stored.
RunRecord RunPoint(const SweepInput& input, uint64_t index, const PluginRegistry& registry,
                   ReferenceCache* cache = nullptr, const std::atomic<bool>* stop = nullptr);

/// The plugins the sweep can use (from its first point and every value of every axis).
std::vector<PluginRecord> SweepPlugins(const SweepInput& input, const PluginRegistry& registry);

/// The scene files the sweep reads (from its first point and every value of every axis), each with
/// the SHA-256 it has now, sorted, each once.
std::vector<SceneFileRecord> SweepSceneFiles(const SweepInput& input,
                                             const PluginRegistry& registry);

/// Runs the selected points into `experiment_id`, stopping early when InterruptRequested() (the
/// runs in flight then stop at their next step and are not stored). While it runs, a second
/// signal, or a plugin calling exit(), stores the finished rows, marks the experiment
/// "interrupted" and ends the process (128 + the first signal, or 1 for exit()), saying so.
/// @throws RuntimeFailure if the DB fails (what was committed before stays).
SweepSummary RunSweep(const SweepInput& input, const PluginRegistry& registry, ResultsStore& store,
                      int64_t experiment_id, const SweepOptions& options);

}  // namespace ladder

#endif  // LADDER_ENGINE_SWEEP_RUNNER_H_
