// The results DB (docs/results-db.md): one SQLite file per study, experiments appended,
// never overwritten. The one place that opens SQLite for writing.
#ifndef LADDER_ENGINE_RESULTS_STORE_H_
#define LADDER_ENGINE_RESULTS_STORE_H_

#include <cstdint>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "reference.h"
#include "simulation.h"

struct sqlite3;
struct sqlite3_stmt;

namespace ladder {

/// Schema version written into new DBs; a DB from a newer version is refused, one from an older
/// version is brought up to date when it is opened for writing, after a copy of it is kept beside
/// it (MigrationBackupPath). Version 2 added the plugins' build columns `optimised` and `ndebug`
/// (NULL for the rows stored before); version 3 the scenes (docs/scenes.md): the runs' columns
/// robot_count, scene_sha256, clearance, collision_step, collision_part, the tables robot_metrics
/// and scene_trajectories.
inline constexpr int kResultsSchemaVersion = 4;

/// Where the copy of a DB of schema `from` is kept before it is migrated: PATH.schema-FROM.bak,
/// or PATH.schema-FROM.K.bak with the first K = 1, 2, ... not taken.
std::string MigrationBackupPath(const std::string& path, int from);

class ResultsStore;
/// "the results DB 'PATH' had schema version 2 and was migrated to 3; its copy as it was is
/// 'PATH.schema-2.bak'" for a store whose opening migrated it.
std::string MigrationNote(const ResultsStore& store);

/// How long a writer waits for a DB locked by another process before failing: 5 s, or the
/// environment variable LADDER_DB_TIMEOUT_MS.
int DbBusyTimeoutMs();

/// A sentence for an SQLite failure: "database is locked" becomes what to do about it, a full
/// disk says so.
std::string DescribeSqliteError(sqlite3* db, int rc);

/// The schema_version kept in the DB's meta table, or 0 when it has none (a new, empty DB, or
/// one of another program).
int StoredSchemaVersion(sqlite3* db);

/// @throws InputError if the DB at `path` has a schema newer than this engine's: "the results DB
/// 'PATH' has schema version N, newer than this ladder's 2; use a newer ladder", followed by
/// " or " + `instead` when it is not empty. Every open of a results DB (run, merge, query, report)
/// refuses a newer schema with this sentence.
void RefuseNewerSchema(sqlite3* db, const std::string& path, const std::string& instead);

/// @throws InputError if `path` exists but is not a regular file (a device such as /dev/null or
/// /dev/full, a pipe, a socket): SQLite would put its journal files beside it. Every command that
/// opens a results DB calls this before opening it, so nothing is created next to such a path.
/// `instead` ends the sentence as in RefuseNewerSchema.
void RefuseNonRegularFile(const std::string& path, const std::string& instead);

/// The one integrity check of a results DB, run by every command that opens one (run, --resume,
/// merge's inputs and output, query, report, render) before it reads or writes anything:
/// `PRAGMA quick_check` finds no damage, and every experiment whose status is `done` holds
/// exactly the runs its `points`, `shard_index` and `shard_count` say. A DB already checked in
/// this process, whose file and WAL have not changed since, is not checked again (a report
/// runs dozens of queries on one DB). A file that is not SQLite at all passes: each caller
/// refuses it in its own words. @throws InputError naming the DB and what is damaged (the DB is
/// left untouched); RuntimeFailure if the DB stays locked by another process.
void VerifyResultsDb(sqlite3* db, const std::string& path, const std::string& instead);

/// A read-only connection to an existing results DB of ladder, closed when it goes: the one way
/// every reader opens one (query, report, render, the claims, merge's inputs). It refuses, with
/// InputError (exit 2) and a sentence naming the file: a path that does not exist or is not a
/// regular file, a file SQLite cannot open or read as a database, an SQLite DB without the
/// tables of a results DB (another program's), a damaged DB (VerifyResultsDb) and a DB of a
/// newer schema (RefuseNewerSchema). A DB locked by another process beyond DbBusyTimeoutMs()
/// is a RuntimeFailure (exit 1).
class ResultsDbReader {
 public:
  explicit ResultsDbReader(const std::string& path);
  ~ResultsDbReader();
  ResultsDbReader(const ResultsDbReader&) = delete;
  ResultsDbReader& operator=(const ResultsDbReader&) = delete;

  sqlite3* handle() const { return db_; }
  const std::string& path() const { return path_; }
  /// The schema version it holds (1 or 2 today; never newer than kResultsSchemaVersion).
  int schema_version() const { return schema_version_; }

 private:
  std::string path_;
  sqlite3* db_ = nullptr;
  int schema_version_ = 0;
};

/// A scene file an experiment's points read (docs/scenes.md): as the config names it, and the
/// SHA-256 of its text when the experiment began.
struct SceneFileRecord {
  std::string path, sha256;
  bool operator==(const SceneFileRecord&) const = default;
  bool operator<(const SceneFileRecord& o) const {
    return std::tie(path, sha256) < std::tie(o.path, o.sha256);
  }
};

/// Provenance of one experiment.
struct ExperimentRecord {
  std::string name;
  std::string config;         ///< the config file's text, unmodified
  std::string config_sha256;  ///< of `config` plus the --set overrides
  std::string engine_version;
  std::string git_describe;  ///< of the source tree the engine was built from, or ""
  std::string host;
  int threads = 1;
  std::string overrides_json = "[]";  ///< the --set overrides, a JSON array of "key=value"
  uint64_t points = 0;                ///< points of the whole sweep (all shards)
  uint32_t shard_index = 0;           ///< this experiment runs points i with i % count == index
  uint32_t shard_count = 1;
  std::vector<SceneFileRecord> scene_files;  ///< the table scene_files (schema 3)
  // Schema 4 (docs/results-db.md).
  std::string sweeps_json = "[]";  ///< the --sweep arguments, a JSON array of "KEY=VALUES"
  std::string tag, note;           ///< --tag and --note ("" stores NULL)
  std::string git_commit;          ///< the engine's source commit (40 hex digits), or ""
  std::optional<bool> git_dirty;   ///< whether its tree had changes; nullopt: unknown
  /// The swept keys, in the sweep's axis order: the columns of the view experiment_<id>.
  std::vector<std::string> swept_keys;
};

/// An experiment as stored, for --resume and merge.
struct StoredExperiment {
  int64_t id = 0;
  std::string name, config, config_sha256, overrides_json, status, host;
  int threads = 1;
  uint64_t points = 0;
  uint32_t shard_index = 0, shard_count = 1;
  std::string sweeps_json = "[]";
};

struct PluginRecord {
  std::string kind, name, version, path, sha256;
  /// How the library was built (PluginBuild); nullopt: unknown (a plugin older than ABI 1.2).
  std::optional<bool> optimised = std::nullopt, ndebug = std::nullopt;
};

/// One row of `robot_metrics`: robot `robot` of a run.
struct RobotRecord {
  double path_length = 0.0;
  std::optional<double> max_sigma, final_error;
};

/// One row of `runs`.
struct RunRecord {
  uint64_t point_index = 0;  ///< position of the point in the sweep's order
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
  std::vector<TrajectorySample> trajectory;  ///< recorded runs only
  std::vector<ReferenceSample> optimal;      ///< recorded runs with a solved reference only
  // Schema 3 (docs/scenes.md).
  int64_t robot_count = 2;
  std::string scene_sha256;  ///< SceneSha256 of the run's scene ("" stores NULL)
  std::string scene_json;    ///< SceneJson, for the table scenes (runs of scenes only; "": none)
  std::optional<double> clearance;  ///< nullopt: nothing to meet (the empty plane)
  std::optional<int64_t> collision_step;
  std::string collision_part;                 ///< "" stores NULL
  std::vector<RobotRecord> robots;            ///< robot_metrics, one per robot
  std::vector<SceneSample> scene_trajectory;  ///< recorded runs of more than two robots
  // Schema 4.
  std::string
      solver_status;  ///< the reference's status (SolutionStatusName, or "failed"); "": none
};

/// The swept keys of a point key (key=value; key=value; ..., as SweepPlan::PointKey writes it), in
/// order; a "; " inside a value's string, array or inline table is part of the value. For stored
/// DBs, where nothing else tells the swept keys.
std::vector<std::string> SweptKeysOfPointKey(const std::string& point_key);

/// An open results DB. Non-copyable; closes the file on destruction.
class ResultsStore {
 public:
  /// Opens or creates `path` (WAL mode). @throws InputError if the path is a folder or not a
  /// regular file, its folder is missing, not a folder or not writable, the file is not writable,
  /// not an SQLite DB or an SQLite DB of another program (tables but no ladder schema; left
  /// untouched), damaged (VerifyResultsDb; left untouched), or its schema is newer than this
  /// engine's. `instead` is the advice that ends those sentences: what else to
  /// give ("another --db" for run, "another OUT.db" for merge).
  explicit ResultsStore(const std::string& path, const std::string& instead = "another --db");
  ~ResultsStore();
  ResultsStore(const ResultsStore&) = delete;
  ResultsStore& operator=(const ResultsStore&) = delete;

  /// Adds an experiment with status "running" and its plugins; returns its id.
  int64_t BeginExperiment(const ExperimentRecord& experiment,
                          const std::vector<PluginRecord>& plugins);
  /// Appends runs (and their trajectories) in one transaction.
  void InsertRuns(int64_t experiment_id, const std::vector<RunRecord>& runs);
  /// Sets the experiment's status ("running", "done", "interrupted", ...); with `elapsed_s`, also
  /// finished_at (now) and adds `elapsed_s` to the experiment's elapsed time (a resumed
  /// experiment's time is the sum of its runs').
  void FinishExperiment(int64_t experiment_id, const std::string& status,
                        std::optional<double> elapsed_s = std::nullopt);
  /// Sets the experiment's tag and note where given (an empty one is left as it is).
  void SetExperimentLabels(int64_t experiment_id, const std::string& tag, const std::string& note);
  /// (Re)creates the view experiment_<id>: one row per run of the experiment, every swept key
  /// of `swept_keys` a column named by the key, and the runs' outcomes (docs/results-db.md).
  void CreateExperimentView(int64_t experiment_id, const std::vector<std::string>& swept_keys);

  /// The newest experiment called `name`, if any.
  std::optional<StoredExperiment> LatestExperiment(const std::string& name);
  /// The point_index of every run stored for the experiment.
  std::vector<uint64_t> StoredPoints(int64_t experiment_id);
  /// The plugins recorded for the experiment when it began (kind, name, version, path, sha256).
  std::vector<PluginRecord> StoredPlugins(int64_t experiment_id);
  /// The scene files recorded for the experiment when it began, sorted.
  std::vector<SceneFileRecord> StoredSceneFiles(int64_t experiment_id);

  /// BeginExperiment's inserts without its transaction, for a caller that opened one.
  int64_t InsertExperiment(const ExperimentRecord& experiment,
                           const std::vector<PluginRecord>& plugins);

  /// The schema version the DB had when it was opened (0: new), and where its copy was kept when
  /// opening it migrated it ("" when it did not).
  int opened_version() const { return opened_version_; }
  const std::string& backup() const { return backup_; }

  /// The underlying connection (for merge, which copies between DBs).
  sqlite3* handle() const { return db_; }
  /// Runs one SQL script. @throws RuntimeFailure naming the DB (a clear sentence when the DB
  /// stays locked by another process beyond the wait).
  void Exec(const char* sql);

  const std::string& path() const { return path_; }

 private:
  void Initialize();                   // pragmas, schema, version check, prepared statements
  void Migrate(int from);              // an older schema brought up to kResultsSchemaVersion
  void Backup(const std::string& to);  // the whole DB copied to `to` (SQLite's backup API)
  void Close();
  [[noreturn]] void Fail(const std::string& what) const;
  std::string path_;
  std::string instead_;
  sqlite3* db_ = nullptr;
  int exec_failure_ = 0;  // SQLite's code of the last Exec that failed (0: none)
  sqlite3_stmt* insert_run_ = nullptr;
  sqlite3_stmt* insert_sample_ = nullptr;
  sqlite3_stmt* insert_optimal_ = nullptr;
  sqlite3_stmt* insert_robot_ = nullptr;
  sqlite3_stmt* insert_scene_sample_ = nullptr;
  sqlite3_stmt* insert_scene_ = nullptr;
  int opened_version_ = 0;
  std::string backup_;
};

}  // namespace ladder

#endif  // LADDER_ENGINE_RESULTS_STORE_H_
