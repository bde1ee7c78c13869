// The results DB (DESIGN.md, "Results DB"): one SQLite file per study, experiments appended,
// never overwritten. The one place that opens SQLite for writing.
#ifndef LADDER_ENGINE_RESULTS_STORE_H_
#define LADDER_ENGINE_RESULTS_STORE_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

struct sqlite3;
struct sqlite3_stmt;

namespace ladder {

/// Schema version written into new DBs; a DB from a newer version is refused.
inline constexpr int kResultsSchemaVersion = 1;

/// Provenance of one experiment.
struct ExperimentRecord {
  std::string name;
  std::string config;         ///< the config file's text, unmodified
  std::string config_sha256;  ///< of `config` plus the --set overrides
  std::string engine_version;
  std::string git_describe;  ///< of the source tree the engine was built from, or ""
  std::string host;
  int threads = 1;
};

struct PluginRecord {
  std::string kind, name, version, path, sha256;
};

/// One row of `runs`.
struct RunRecord {
  std::string point_key;
  std::string controller, world, solver;
  double L = 0.0, alpha_deg = 0.0, beta_deg = 0.0;
  std::string params_json;
  std::string status;
  int64_t steps = 0;
  bool reached = false;
  std::optional<double> optimal_time, ratio;
  double max_sigma = 0.0, mean_sigma = 0.0, path_length_a = 0.0, path_length_b = 0.0;
  std::string error;
  int64_t wall_us = 0;
};

/// An open results DB. Non-copyable; closes the file on destruction.
class ResultsStore {
 public:
  /// Opens or creates `path` (WAL mode). @throws InputError if the folder is missing or not
  /// writable, the file is not an SQLite DB, or its schema is newer than this engine's.
  explicit ResultsStore(const std::string& path);
  ~ResultsStore();
  ResultsStore(const ResultsStore&) = delete;
  ResultsStore& operator=(const ResultsStore&) = delete;

  /// Adds an experiment with status "running" and its plugins; returns its id.
  int64_t BeginExperiment(const ExperimentRecord& experiment,
                          const std::vector<PluginRecord>& plugins);
  /// Appends runs in one transaction.
  void InsertRuns(int64_t experiment_id, const std::vector<RunRecord>& runs);
  /// Sets the experiment's status ("done", "interrupted", ...).
  void FinishExperiment(int64_t experiment_id, const std::string& status);

  const std::string& path() const { return path_; }

 private:
  // BeginExperiment's inserts, inside its transaction.
  int64_t AddExperiment(const ExperimentRecord& experiment,
                        const std::vector<PluginRecord>& plugins);
  void Exec(const char* sql);
  [[noreturn]] void Fail(const std::string& what) const;
  std::string path_;
  sqlite3* db_ = nullptr;
  sqlite3_stmt* insert_run_ = nullptr;
};

}  // namespace ladder

#endif  // LADDER_ENGINE_RESULTS_STORE_H_
