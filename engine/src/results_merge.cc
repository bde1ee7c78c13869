#include "results_merge.h"

#include <sqlite3.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <memory>
#include <queue>
#include <set>
#include <system_error>

#include "error.h"
#include "results_store.h"

namespace ladder {
namespace {

// The columns of `runs` a merge copies (id and experiment_id are the output's own).
constexpr const char* kRunColumns =
    "point_index, point_key, controller, world, solver, L, alpha_deg, beta_deg, params_json, "
    "status, steps, reached, optimal_time, ratio, max_sigma, mean_sigma, path_length_a, "
    "path_length_b, error, wall_us, robot_count, scene_sha256, clearance, collision_step, "
    "collision_part, solver_status";
constexpr int kRunColumnCount = 26;
// What an input of schema 1 or 2 gives for the columns of schema 3 and 4 (Migrate's values):
// every run of those was one of the paper's two robots.
constexpr const char* kRunColumnsBefore3 =
    "point_index, point_key, controller, world, solver, L, alpha_deg, beta_deg, params_json, "
    "status, steps, reached, optimal_time, ratio, max_sigma, mean_sigma, path_length_a, "
    "path_length_b, error, wall_us, 2, NULL, NULL, NULL, NULL, NULL";
// An input of schema 3: no solver status was stored.
constexpr const char* kRunColumnsBefore4 =
    "point_index, point_key, controller, world, solver, L, alpha_deg, beta_deg, params_json, "
    "status, steps, reached, optimal_time, ratio, max_sigma, mean_sigma, path_length_a, "
    "path_length_b, error, wall_us, robot_count, scene_sha256, clearance, collision_step, "
    "collision_part, NULL";
constexpr const char* kSampleColumns = "t, ax, ay, bx, by, eax, eay, ebx, eby, sigma_a, sigma_b";
constexpr const char* kRobotColumns = "robot, path_length, max_sigma, final_error";
constexpr const char* kSceneSampleColumns = "t, robot, x, y, ex, ey, sigma";
constexpr const char* kOptimalColumns = "t, ax, ay, bx, by";

struct Statement {
  sqlite3_stmt* s = nullptr;
  Statement() = default;
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  ~Statement() { sqlite3_finalize(s); }
};

// One input shard DB, opened read-only (the reader's connection).
struct Shard {
  std::string path;
  std::unique_ptr<ResultsDbReader> reader;
  sqlite3* db = nullptr;
  StoredExperiment experiment;
  std::string engine_version, git_describe;
  // Schema 4: its labels, its engine's commit, the time it ran (NULL/empty before).
  std::string tag, note, git_commit;
  std::optional<bool> git_dirty;
  double elapsed_s = 0.0;
  std::vector<PluginRecord> plugins;
  std::vector<SceneFileRecord> scene_files;  // schema 3; none before
  Statement runs;                            // its runs in point order: run id, then kRunColumns
  bool has_row = false;
  int version = 0;  // its schema version
  ~Shard() {
    sqlite3_finalize(runs.s);
    runs.s = nullptr;
  }
};

std::string Text(sqlite3_stmt* s, int c) {
  const unsigned char* v = sqlite3_column_text(s, c);
  return v ? reinterpret_cast<const char*>(v) : "";
}

[[noreturn]] void Refuse(const std::string& message) {
  throw InputError("merge: " + message);
}

void Prepare(sqlite3* db, const std::string& sql, Statement& st, const std::string& path) {
  if (sqlite3_prepare_v2(db, sql.c_str(), -1, &st.s, nullptr) != SQLITE_OK) {
    Refuse("'" + path + "' is not a results DB written by ladder (" + sqlite3_errmsg(db) + ")");
  }
}

std::unique_ptr<Shard> OpenShard(const std::string& path) {
  auto shard = std::make_unique<Shard>();
  shard->path = path;
  try {  // the one reader's open: missing, foreign, damaged and newer DBs are refused
    shard->reader = std::make_unique<ResultsDbReader>(path);
  } catch (const InputError& e) {
    Refuse(e.what());
  }
  shard->db = shard->reader->handle();
  const int version = shard->reader->schema_version();
  {
    Statement e;
    Prepare(shard->db,
            std::string("SELECT id, name, config, config_sha256, overrides, status, host, "
                        "threads, points, shard_index, shard_count, engine_version, "
                        "git_describe, ") +
                (version >= 4 ? "sweeps, tag, note, git_commit, git_dirty, elapsed_s"
                              : "'[]', NULL, NULL, NULL, NULL, NULL") +
                " FROM experiments ORDER BY id DESC LIMIT 1",
            e, path);
    if (sqlite3_step(e.s) != SQLITE_ROW) Refuse("'" + path + "' holds no experiment");
    StoredExperiment& x = shard->experiment;
    x.id = sqlite3_column_int64(e.s, 0);
    x.name = Text(e.s, 1);
    x.config = Text(e.s, 2);
    x.config_sha256 = Text(e.s, 3);
    x.overrides_json = Text(e.s, 4);
    x.status = Text(e.s, 5);
    x.host = Text(e.s, 6);
    x.threads = sqlite3_column_int(e.s, 7);
    x.points = static_cast<uint64_t>(sqlite3_column_int64(e.s, 8));
    x.shard_index = static_cast<uint32_t>(sqlite3_column_int64(e.s, 9));
    x.shard_count = static_cast<uint32_t>(sqlite3_column_int64(e.s, 10));
    shard->engine_version = Text(e.s, 11);
    shard->git_describe = Text(e.s, 12);
    x.sweeps_json = Text(e.s, 13);
    shard->tag = Text(e.s, 14);
    shard->note = Text(e.s, 15);
    shard->git_commit = Text(e.s, 16);
    if (sqlite3_column_type(e.s, 17) != SQLITE_NULL) {
      shard->git_dirty = sqlite3_column_int(e.s, 17) != 0;
    }
    shard->elapsed_s = sqlite3_column_double(e.s, 18);
  }
  {
    Statement p;
    // Schema 1 has no build columns: those plugins' builds are unknown.
    Prepare(shard->db,
            std::string("SELECT kind, name, version, path, sha256, ") +
                (version >= 2 ? "optimised, ndebug" : "NULL, NULL") +
                " FROM plugins WHERE experiment_id = ?1 ORDER BY kind, name",
            p, path);
    sqlite3_bind_int64(p.s, 1, shard->experiment.id);
    auto flag = [&](int c) -> std::optional<bool> {
      if (sqlite3_column_type(p.s, c) == SQLITE_NULL) return std::nullopt;
      return sqlite3_column_int(p.s, c) != 0;
    };
    while (sqlite3_step(p.s) == SQLITE_ROW) {
      shard->plugins.push_back(
          {Text(p.s, 0), Text(p.s, 1), Text(p.s, 2), Text(p.s, 3), Text(p.s, 4), flag(5), flag(6)});
    }
  }
  shard->version = version;
  if (version >= 3) {
    Statement f;
    Prepare(shard->db,
            "SELECT path, sha256 FROM scene_files WHERE experiment_id = ?1 ORDER BY path, sha256",
            f, path);
    sqlite3_bind_int64(f.s, 1, shard->experiment.id);
    while (sqlite3_step(f.s) == SQLITE_ROW) {
      shard->scene_files.push_back({Text(f.s, 0), Text(f.s, 1)});
    }
  }
  Prepare(shard->db,
          std::string("SELECT id, ") +
              (version >= 4   ? kRunColumns
               : version >= 3 ? kRunColumnsBefore4
                              : kRunColumnsBefore3) +
              " FROM runs WHERE experiment_id = ?1 ORDER BY point_index",
          shard->runs, path);
  sqlite3_bind_int64(shard->runs.s, 1, shard->experiment.id);
  return shard;
}

void Advance(Shard& shard) {
  const int rc = sqlite3_step(shard.runs.s);
  if (rc != SQLITE_ROW && rc != SQLITE_DONE) {
    Refuse("reading the runs of '" + shard.path + "' failed: " + sqlite3_errmsg(shard.db));
  }
  shard.has_row = rc == SQLITE_ROW;
}

std::string ShardName(const StoredExperiment& e) {
  return std::to_string(e.shard_index) + "/" + std::to_string(e.shard_count);
}

// Every input is a shard of the same sweep, each shard once, with the same plugin libraries.
void CheckCompatible(const std::vector<std::unique_ptr<Shard>>& shards) {
  const Shard& first = *shards.front();
  std::map<uint32_t, std::string> seen;
  for (const auto& s : shards) {
    const StoredExperiment& e = s->experiment;
    if (e.config_sha256 != first.experiment.config_sha256) {
      Refuse("'" + s->path + "' holds experiment '" + e.name + "' of another config (SHA-256 " +
             e.config_sha256.substr(0, 12) + "...) than '" + first.path + "' ('" +
             first.experiment.name + "', " + first.experiment.config_sha256.substr(0, 12) +
             "...); merge only shards of one config and --set overrides");
    }
    if (e.shard_count != first.experiment.shard_count || e.points != first.experiment.points) {
      Refuse("'" + s->path + "' is shard " + ShardName(e) + " but '" + first.path + "' is shard " +
             ShardName(first.experiment) + "; merge shards of one split (the same N)");
    }
    if (auto [it, fresh] = seen.emplace(e.shard_index, s->path); !fresh) {
      Refuse("'" + it->second + "' and '" + s->path + "' are both shard " + ShardName(e) +
             "; give each shard once");
    }
    std::map<std::string, std::string> hashes;
    for (const PluginRecord& p : first.plugins) hashes[p.kind + " " + p.name] = p.sha256;
    for (const PluginRecord& p : s->plugins) {
      const auto it = hashes.find(p.kind + " " + p.name);
      if (it != hashes.end() && it->second != p.sha256) {
        Refuse("the " + p.kind + " plugin '" + p.name + "' of '" + s->path +
               "' is another library (SHA-256 " + p.sha256.substr(0, 12) + "...) than that of '" +
               first.path + "' (" + it->second.substr(0, 12) +
               "...); run every shard with the same build");
      }
    }
    std::map<std::string, std::string> files;
    for (const SceneFileRecord& f : first.scene_files) files[f.path] = f.sha256;
    for (const SceneFileRecord& f : s->scene_files) {
      const auto it = files.find(f.path);
      if (it != files.end() && it->second != f.sha256) {
        Refuse("the scene file '" + f.path + "' of '" + s->path + "' had another text (SHA-256 " +
               f.sha256.substr(0, 12) + "...) than that of '" + first.path + "' (" +
               it->second.substr(0, 12) + "...); run every shard with the same scene files");
      }
    }
  }
}

}  // namespace

MergeSummary MergeShards(const std::string& out, const std::vector<std::string>& inputs) {
  namespace fs = std::filesystem;
  if (inputs.empty()) Refuse("give at least one input DB: ladder merge OUT.db IN.db...");
  std::error_code ec;
  const bool out_existed = fs::exists(out, ec);
  std::set<std::string> canonical;
  for (const std::string& in : inputs) {
    const std::string c = fs::weakly_canonical(in, ec).string();
    if (!canonical.insert(c).second) Refuse("the input '" + in + "' is given twice");
  }
  if (out_existed && canonical.count(fs::weakly_canonical(out, ec).string()) > 0) {
    Refuse("the output '" + out + "' is also an input; write the merge to a new file");
  }
  std::vector<std::unique_ptr<Shard>> shards;
  shards.reserve(inputs.size());
  for (const std::string& in : inputs) shards.push_back(OpenShard(in));
  CheckCompatible(shards);

  const StoredExperiment& first = shards.front()->experiment;
  ExperimentRecord record;
  record.name = first.name;
  record.config = first.config;
  record.config_sha256 = first.config_sha256;
  record.overrides_json = first.overrides_json;
  record.sweeps_json = first.sweeps_json;
  record.engine_version = shards.front()->engine_version;
  record.git_describe = shards.front()->git_describe;
  record.tag = shards.front()->tag;
  record.note = shards.front()->note;
  record.git_commit = shards.front()->git_commit;
  record.git_dirty = shards.front()->git_dirty;
  double elapsed = 0.0;
  for (const auto& s : shards) elapsed += s->elapsed_s;
  std::set<std::string> hosts;
  for (const auto& s : shards) {
    if (hosts.insert(s->experiment.host).second) {
      record.host += (record.host.empty() ? "" : ",") + s->experiment.host;
    }
  }
  record.threads = first.threads;
  record.points = first.points;
  std::map<std::string, PluginRecord> plugins;
  for (const auto& s : shards) {
    for (const PluginRecord& p : s->plugins) plugins.emplace(p.kind + " " + p.name, p);
  }
  std::vector<PluginRecord> plugin_list;
  plugin_list.reserve(plugins.size());
  for (const auto& [key, p] : plugins) plugin_list.push_back(p);
  std::set<SceneFileRecord> files;
  for (const auto& s : shards) files.insert(s->scene_files.begin(), s->scene_files.end());
  record.scene_files.assign(files.begin(), files.end());

  MergeSummary summary;
  summary.points = first.points;
  try {
    ResultsStore store(out, "another OUT.db");
    sqlite3* db = store.handle();
    store.Exec("BEGIN IMMEDIATE");
    try {
      const int64_t id = store.InsertExperiment(record, plugin_list);
      summary.experiment_id = id;
      Statement insert_run, insert_sample, insert_optimal, insert_robot, insert_scene_sample;
      std::string params;
      for (int i = 0; i < kRunColumnCount; ++i) params += ", ?" + std::to_string(i + 2);
      auto prepare = [&](const std::string& sql, Statement& st) {
        if (sqlite3_prepare_v2(db, sql.c_str(), -1, &st.s, nullptr) != SQLITE_OK) {
          throw RuntimeFailure("merge: results DB '" + out + "': " + sqlite3_errmsg(db));
        }
      };
      prepare(std::string("INSERT INTO runs (experiment_id, ") + kRunColumns + ") VALUES (?1" +
                  params + ")",
              insert_run);
      prepare(std::string("INSERT INTO trajectories (run_id, ") + kSampleColumns +
                  ") VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12)",
              insert_sample);
      prepare(std::string("INSERT INTO optimal_trajectories (run_id, ") + kOptimalColumns +
                  ") VALUES (?1, ?2, ?3, ?4, ?5, ?6)",
              insert_optimal);
      prepare(std::string("INSERT INTO robot_metrics (run_id, ") + kRobotColumns +
                  ") VALUES (?1, ?2, ?3, ?4, ?5)",
              insert_robot);
      prepare(std::string("INSERT INTO scene_trajectories (run_id, ") + kSceneSampleColumns +
                  ") VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)",
              insert_scene_sample);
      auto step = [&](sqlite3_stmt* s, const std::string& what) {
        const int rc = sqlite3_step(s);
        if (rc != SQLITE_DONE) {
          throw RuntimeFailure("merge: results DB '" + out + "': " + what + ": " +
                               DescribeSqliteError(db, rc));
        }
      };
      // Copies the samples of one input run to the new run, in their stored order.
      auto copy_samples = [&](Shard& shard, int64_t from, int64_t to, const char* table,
                              const char* columns, int count, Statement& insert) {
        Statement select;
        Prepare(shard.db,
                std::string("SELECT ") + columns + " FROM " + table +
                    " WHERE run_id = ?1 ORDER BY rowid",
                select, shard.path);
        sqlite3_bind_int64(select.s, 1, from);
        while (sqlite3_step(select.s) == SQLITE_ROW) {
          sqlite3_reset(insert.s);
          sqlite3_bind_int64(insert.s, 1, to);
          for (int c = 0; c < count; ++c) {
            sqlite3_bind_value(insert.s, c + 2, sqlite3_column_value(select.s, c));
          }
          step(insert.s, std::string("copying ") + table);
        }
      };
      // The stored scene of a run's hash, once (INSERT OR IGNORE); none for the paper's instance.
      Statement insert_scene;
      prepare("INSERT OR IGNORE INTO scenes (sha256, scene_json) VALUES (?1, ?2)", insert_scene);
      auto copy_scene = [&](Shard& shard, const unsigned char* sha) {
        if (sha == nullptr) return;
        Statement select;
        Prepare(shard.db, "SELECT sha256, scene_json FROM scenes WHERE sha256 = ?1", select,
                shard.path);
        sqlite3_bind_text(select.s, 1, reinterpret_cast<const char*>(sha), -1, SQLITE_TRANSIENT);
        if (sqlite3_step(select.s) != SQLITE_ROW) return;
        sqlite3_reset(insert_scene.s);
        sqlite3_bind_value(insert_scene.s, 1, sqlite3_column_value(select.s, 0));
        sqlite3_bind_value(insert_scene.s, 2, sqlite3_column_value(select.s, 1));
        step(insert_scene.s, "copying a scene");
      };
      // A k-way merge of the inputs' runs by point_index gives the single-run order.
      using Head = std::pair<int64_t, size_t>;  // (point_index, shard)
      std::priority_queue<Head, std::vector<Head>, std::greater<>> heads;
      for (size_t i = 0; i < shards.size(); ++i) {
        Advance(*shards[i]);
        if (shards[i]->has_row) heads.push({sqlite3_column_int64(shards[i]->runs.s, 1), i});
      }
      int64_t previous = -1;
      while (!heads.empty()) {
        const auto [point, i] = heads.top();
        heads.pop();
        Shard& shard = *shards[i];
        if (point == previous) {
          Refuse("point " + std::to_string(point) + " ('" + Text(shard.runs.s, 2) +
                 "') is stored in more than one input; merge shards that do not overlap");
        }
        previous = point;
        // A run at a point its experiment does not have (outside its points, or of another
        // shard) would make a merged experiment that ladder itself refuses as damaged.
        const StoredExperiment& x = shard.experiment;
        const int64_t count = std::max<int64_t>(1, x.shard_count);
        if (point < 0 || static_cast<uint64_t>(point) >= x.points ||
            point % count != static_cast<int64_t>(x.shard_index)) {
          Refuse("'" + shard.path + "' is damaged: its experiment " + std::to_string(x.id) +
                 " holds a run at point " + std::to_string(point) + ", which is not one of its " +
                 std::to_string(x.points) + " points" +
                 (count > 1 ? " of shard " + ShardName(x) : std::string()) +
                 "; restore it from a copy or run that shard again");
        }
        sqlite3_stmt* row = shard.runs.s;
        sqlite3_reset(insert_run.s);
        sqlite3_bind_int64(insert_run.s, 1, id);
        for (int c = 0; c < kRunColumnCount; ++c) {
          sqlite3_bind_value(insert_run.s, c + 2, sqlite3_column_value(row, c + 1));
        }
        step(insert_run.s, "copying a run");
        const int64_t new_id = sqlite3_last_insert_rowid(db);
        const int64_t old_id = sqlite3_column_int64(row, 0);
        copy_samples(shard, old_id, new_id, "trajectories", kSampleColumns, 11, insert_sample);
        copy_samples(shard, old_id, new_id, "optimal_trajectories", kOptimalColumns, 5,
                     insert_optimal);
        if (shard.version >= 3) {
          copy_scene(shard, sqlite3_column_text(row, 22));
          copy_samples(shard, old_id, new_id, "robot_metrics", kRobotColumns, 4, insert_robot);
          copy_samples(shard, old_id, new_id, "scene_trajectories", kSceneSampleColumns, 7,
                       insert_scene_sample);
        } else {
          // As Migrate fills them: the two robots' path lengths, the rest not recorded.
          for (int robot = 0; robot < 2; ++robot) {
            sqlite3_reset(insert_robot.s);
            sqlite3_bind_int64(insert_robot.s, 1, new_id);
            sqlite3_bind_int(insert_robot.s, 2, robot);
            sqlite3_bind_value(insert_robot.s, 3, sqlite3_column_value(row, 17 + robot));
            sqlite3_bind_null(insert_robot.s, 4);
            sqlite3_bind_null(insert_robot.s, 5);
            step(insert_robot.s, "copying the robots' metrics");
          }
        }
        ++summary.runs;
        Advance(shard);
        if (shard.has_row) heads.push({sqlite3_column_int64(shard.runs.s, 1), i});
      }
      for (const auto& s : shards) {
        if (s->experiment.status != "done") {
          summary.notes.push_back("'" + s->path + "' (shard " + ShardName(s->experiment) + ") is " +
                                  s->experiment.status +
                                  "; finish it with ladder run --resume --shard " +
                                  ShardName(s->experiment) + " and merge again");
        }
      }
      if (summary.runs < summary.points) {
        summary.notes.push_back(std::to_string(summary.points - summary.runs) + " of the " +
                                std::to_string(summary.points) +
                                " points are in none of the inputs (shards missing or unfinished)");
      }
      summary.status = summary.notes.empty() ? "done" : "partial";
      // The merged experiment's time is its shards' summed (the machine time its points took),
      // its view that of its points' keys.
      store.FinishExperiment(id, summary.status, elapsed);
      std::vector<std::string> swept_keys;
      {
        Statement first_key;
        prepare("SELECT point_key FROM runs WHERE experiment_id = ?1 ORDER BY point_index LIMIT 1",
                first_key);
        sqlite3_bind_int64(first_key.s, 1, id);
        if (sqlite3_step(first_key.s) == SQLITE_ROW) {
          swept_keys = SweptKeysOfPointKey(Text(first_key.s, 0));
        }
      }
      store.CreateExperimentView(id, swept_keys);
      store.Exec("COMMIT");
    } catch (...) {
      sqlite3_exec(db, "ROLLBACK", nullptr, nullptr, nullptr);
      throw;
    }
  } catch (...) {
    if (!out_existed) {
      for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(out + suffix, ec);
    }
    throw;
  }
  return summary;
}

}  // namespace ladder
