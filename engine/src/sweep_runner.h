// Running every point of a sweep on all cores and storing one row per point in the results DB.
// Parallelism lives here and only here (oneTBB); each task builds its own plugin objects, and the
// rows of a batch are written by the calling thread in one transaction, in point order, so the
// DB holds the same rows whatever the number of threads (wall_us aside, which is a measurement).
#ifndef LADDER_ENGINE_SWEEP_RUNNER_H_
#define LADDER_ENGINE_SWEEP_RUNNER_H_

#include <cstdint>
#include <string>
#include <vector>

#include "plugin_registry.h"
#include "results_store.h"
#include "sweep.h"

namespace ladder {

struct SweepOptions {
  int threads = 0;        ///< 0: all cores
  uint64_t batch = 1024;  ///< points per transaction
};

struct SweepSummary {
  bool interrupted = false;  ///< SIGINT/SIGTERM arrived; the batches stored so far are complete
  uint64_t points = 0, reached = 0, timeout = 0, error = 0;
  int64_t steps = 0;
  double wall_seconds = 0.0;
};

/// A config, its --set overrides and its sweep: what every point is made from.
struct SweepInput {
  std::string text;
  std::string source_name;
  std::vector<std::string> overrides;
  SweepPlan plan;
};

/// One point: config, instance, reference solve (if [solver]) and simulation, as a DB row. A
/// point that fails in any way is a row with status "error" and the message; it never throws.
RunRecord RunPoint(const SweepInput& input, uint64_t index, const PluginRegistry& registry);

/// The plugins the sweep can use (from its first point and every value of every axis).
std::vector<PluginRecord> SweepPlugins(const SweepInput& input, const PluginRegistry& registry);

/// Runs points [0, plan.size()) into `experiment_id`, stopping between batches when
/// InterruptRequested(). @throws RuntimeFailure if the DB fails.
SweepSummary RunSweep(const SweepInput& input, const PluginRegistry& registry, ResultsStore& store,
                      int64_t experiment_id, const SweepOptions& options);

}  // namespace ladder

#endif  // LADDER_ENGINE_SWEEP_RUNNER_H_
