// The experiment lifecycle, for every front end (the CLI's `ladder run`, and any other program
// that links the engine): a sweep started into a results DB or resumed there under the rules that
// keep one experiment's rows from one config, one set of overrides, one shard and one build of
// each plugin; and a single run, which is the one point of a sweep without a DB (the same code
// computes its numbers, RunResolvedPoint). docs/design.md draws where this sits; docs/user-guide.md
// and docs/results-db.md say what a user sees.
//
// What stays with the front end: its flags and their words, the interrupt handlers (a process
// matter: InstallInterruptHandlers), printing, and exit codes.
#ifndef LADDER_ENGINE_EXPERIMENT_H_
#define LADDER_ENGINE_EXPERIMENT_H_

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "plugin_registry.h"
#include "sweep_runner.h"

namespace ladder {

/// What identifies an experiment's inputs: the SHA-256 (hex) of the config's text followed by
/// each override as "\n--set KEY=VALUE" and each command-line sweep as "\n--sweep KEY=VALUES".
/// --resume continues only an experiment with the same fingerprint, and merge joins only shards
/// with the same one.
std::string ConfigFingerprint(std::string_view config_text,
                              const std::vector<std::string>& overrides,
                              const std::vector<std::string>& sweeps = {});

/// Where a sweep's rows go when no DB is given: results/<experiment name>.db.
std::string DefaultResultsDb(const std::string& experiment_name);

/// The warnings for a run that uses these plugins, each once: a library built without
/// optimisation, one with other copies on the search path. Null entries are skipped.
std::vector<std::string> PluginWarnings(const PluginRegistry& registry,
                                        std::vector<const PluginInfo*> used);

struct ExperimentOptions {
  std::string db;            ///< the results DB; empty: DefaultResultsDb (its folder is created)
  int threads = 0;           ///< 0: all cores
  uint32_t shard_index = 0;  ///< run only points i with i % shard_count == shard_index
  uint32_t shard_count = 1;
  bool resume = false;    ///< continue the newest experiment of this name instead of starting one
  bool progress = false;  ///< a progress line on stderr (SweepOptions::progress)
  /// Called as points finish (SweepOptions::on_progress); may be empty.
  std::function<bool(uint64_t done, uint64_t planned)> on_progress;
  /// --tag and --note: stored with a new experiment; given with resume, they replace the stored.
  std::string tag, note;
  /// Called with each of PluginWarnings for the sweep's plugins, as soon as they are known: before
  /// the resume checks, since a refused build is often explained by one (another copy first on
  /// the search path). May be empty.
  std::function<void(const std::string&)> warn;
};

/// A sweep's experiment in a results DB, started or resumed, then run. The constructor does every
/// check before any point runs, so a refusal costs nothing and changes nothing stored:
///  - every point of the sweep is valid (ValidateSweep);
///  - the DB is a regular file (or can be one), a ladder results DB, not damaged (ResultsStore);
///  - with resume: the DB exists and holds an experiment of this name, started from the same
///    fingerprint, the same shard, and the same build (SHA-256) of every plugin it used.
/// Then it begins a new experiment, or sets the resumed one "running" again. Run() runs the points
/// not yet stored and marks the experiment "done", or "interrupted" when a signal stopped it.
class Experiment {
 public:
  /// `input` and `registry` must outlive the Experiment.
  /// @throws InputError for a bad point, a DB that cannot be used, or a refused resume (each
  ///         message says what to change); RuntimeFailure if the DB fails.
  Experiment(const SweepInput& input, const PluginRegistry& registry,
             const ExperimentOptions& options);
  ~Experiment();
  Experiment(const Experiment&) = delete;
  Experiment& operator=(const Experiment&) = delete;

  const std::string& db() const;    ///< the DB's path (DefaultResultsDb if none was given)
  int64_t id() const;               ///< the experiment's id in the DB
  int threads() const;              ///< threads the sweep runs on
  uint64_t already_stored() const;  ///< runs stored before (resume), skipped by Run()

  /// Runs the points, as RunSweep, and sets the experiment's status ("done" or "interrupted").
  /// Call once. @throws RuntimeFailure if the DB fails (what was committed before stays).
  SweepSummary Run();
  /// "running" before Run(), then "done" or "interrupted".
  const std::string& status() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// One run without a DB: a config with no [sweep] (ParseConfig), computed as a sweep's point is
/// (RunResolvedPoint). The row's point_key and params_json are left empty (the config has them:
/// ResolvedJson), as are its plugin names. With `record`, the row keeps the visited states
/// (row.trajectory, and row.scene_trajectory for a scene) and the optimal motion (row.optimal)
/// as a recorded point of a sweep does; recording changes no number.
/// @throws InputError for an instance the config cannot build (the message names [instance] in
///         the file), or with `record` for a run that may record more than
///         run.max_recorded_steps (CheckRecordable); what the solver throws.
PointResult RunSingle(const ExperimentConfig& config, bool record = false);

}  // namespace ladder

#endif  // LADDER_ENGINE_EXPERIMENT_H_
