#include "results_store.h"

#include <sqlite3.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <system_error>

#include <sys/stat.h>
#include <unistd.h>

#include "error.h"
#include "text.h"

namespace ladder {
namespace {

constexpr const char* kSchema = R"sql(
CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS experiments (
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL,
  created_at TEXT NOT NULL,
  config TEXT NOT NULL,
  config_sha256 TEXT NOT NULL,
  engine_version TEXT NOT NULL,
  git_describe TEXT NOT NULL,
  host TEXT NOT NULL,
  threads INTEGER NOT NULL,
  status TEXT NOT NULL,
  overrides TEXT NOT NULL DEFAULT '[]',
  points INTEGER NOT NULL DEFAULT 0,
  shard_index INTEGER NOT NULL DEFAULT 0,
  shard_count INTEGER NOT NULL DEFAULT 1,
  sweeps TEXT NOT NULL DEFAULT '[]', tag TEXT, note TEXT, finished_at TEXT, elapsed_s REAL,
  git_commit TEXT, git_dirty INTEGER);
CREATE TABLE IF NOT EXISTS plugins (
  experiment_id INTEGER NOT NULL REFERENCES experiments(id),
  kind TEXT NOT NULL, name TEXT NOT NULL, version TEXT NOT NULL,
  path TEXT NOT NULL, sha256 TEXT NOT NULL,
  optimised INTEGER, ndebug INTEGER);
CREATE TABLE IF NOT EXISTS runs (
  id INTEGER PRIMARY KEY,
  experiment_id INTEGER NOT NULL REFERENCES experiments(id),
  point_index INTEGER NOT NULL,
  point_key TEXT NOT NULL,
  controller TEXT NOT NULL, world TEXT NOT NULL, solver TEXT,
  L REAL, alpha_deg REAL, beta_deg REAL,
  params_json TEXT NOT NULL,
  status TEXT NOT NULL,
  steps INTEGER NOT NULL,
  reached INTEGER NOT NULL,
  optimal_time REAL, ratio REAL,
  max_sigma REAL, mean_sigma REAL, path_length_a REAL, path_length_b REAL,
  error TEXT,
  wall_us INTEGER NOT NULL,
  robot_count INTEGER, scene_sha256 TEXT, clearance REAL, collision_step INTEGER,
  collision_part TEXT, solver_status TEXT,
  UNIQUE (experiment_id, point_index));
CREATE TABLE IF NOT EXISTS trajectories (
  run_id INTEGER NOT NULL REFERENCES runs(id),
  t REAL NOT NULL, ax REAL, ay REAL, bx REAL, by REAL,
  eax REAL, eay REAL, ebx REAL, eby REAL, sigma_a REAL, sigma_b REAL);
CREATE TABLE IF NOT EXISTS optimal_trajectories (
  run_id INTEGER NOT NULL REFERENCES runs(id),
  t REAL NOT NULL, ax REAL, ay REAL, bx REAL, by REAL);
CREATE TABLE IF NOT EXISTS robot_metrics (
  run_id INTEGER NOT NULL REFERENCES runs(id),
  robot INTEGER NOT NULL, path_length REAL, max_sigma REAL, final_error REAL);
CREATE TABLE IF NOT EXISTS scene_trajectories (
  run_id INTEGER NOT NULL REFERENCES runs(id),
  t REAL NOT NULL, robot INTEGER NOT NULL, x REAL, y REAL, ex REAL, ey REAL, sigma REAL);
CREATE TABLE IF NOT EXISTS scenes (sha256 TEXT PRIMARY KEY, scene_json TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS scene_files (
  experiment_id INTEGER NOT NULL REFERENCES experiments(id),
  path TEXT NOT NULL, sha256 TEXT NOT NULL);
CREATE INDEX IF NOT EXISTS robot_metrics_by_run ON robot_metrics (run_id, robot);
CREATE INDEX IF NOT EXISTS scene_trajectories_by_run ON scene_trajectories (run_id, t, robot);
CREATE INDEX IF NOT EXISTS trajectories_by_run ON trajectories (run_id, t);
CREATE INDEX IF NOT EXISTS optimal_trajectories_by_run ON optimal_trajectories (run_id, t);
CREATE VIEW IF NOT EXISTS run_summary AS
  SELECT r.id, r.experiment_id, r.point_key, r.controller, r.world, r.solver,
         json_extract(r.params_json, '$.controller.s') AS s,
         json_extract(r.params_json, '$.controller.c') AS c,
         json_extract(r.params_json, '$.world.k') AS k,
         r.L, r.alpha_deg, r.beta_deg, r.status, r.steps, r.optimal_time, r.ratio,
         r.max_sigma, r.mean_sigma
  FROM runs r;
)sql";

std::string NowUtc() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buffer;
}

// The view experiment_<id> (docs/results-db.md): a run per row, its swept keys as columns.
std::string ExperimentViewSql(int64_t experiment_id, const std::vector<std::string>& swept_keys) {
  const auto identifier = [](const std::string& name) {
    std::string out = "\"";
    for (char c : name) out += c == '"' ? std::string("\"\"") : std::string(1, c);
    return out + "\"";
  };
  const auto literal = [](const std::string& text) {
    std::string out = "'";
    for (char c : text) out += c == '\'' ? std::string("''") : std::string(1, c);
    return out + "'";
  };
  // A key's value: a number or text as it is, a table (a swept [controller]) as its JSON text.
  std::string columns;
  for (const std::string& key : swept_keys) {
    std::string path = "$";
    for (const std::string& part : Split(key, '.')) {
      std::string quoted = "\"";
      for (char c : part)
        quoted += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
      path += "." + quoted + "\"";
    }
    columns +=
        "json_extract(r.params_json, " + literal(path) + ") AS " + identifier(key) + ",\n         ";
  }
  // The runs' outcomes; a swept key of the same name (a swept table `controller`, say) takes
  // the place of such a column, so that no two columns share a name.
  static const std::vector<std::pair<std::string, std::string>> kOutcomes = {
      {"controller", "r.controller"},
      {"world", "r.world"},
      {"solver", "r.solver"},
      {"status", "r.status"},
      {"reached", "r.reached"},
      {"steps", "r.steps"},
      {"optimal_time", "r.optimal_time"},
      {"ratio", "r.ratio"},
      {"solver_status", "r.solver_status"},
      {"max_sigma", "r.max_sigma"},
      {"mean_sigma", "r.mean_sigma"},
      {"path_length_a", "r.path_length_a"},
      {"path_length_b", "r.path_length_b"},
      {"final_error", "(SELECT max(m.final_error) FROM robot_metrics m WHERE m.run_id = r.id)"},
      {"final_error_a",
       "(SELECT m.final_error FROM robot_metrics m WHERE m.run_id = r.id AND m.robot = 0)"},
      {"final_error_b",
       "(SELECT m.final_error FROM robot_metrics m WHERE m.run_id = r.id AND m.robot = 1)"},
      {"wall_s", "r.wall_us / 1e6"},
      {"error", "r.error"},
      {"L", "r.L"},
      {"alpha_deg", "r.alpha_deg"},
      {"beta_deg", "r.beta_deg"},
      {"robot_count", "r.robot_count"},
      {"clearance", "r.clearance"},
      {"collision_step", "r.collision_step"},
      {"collision_part", "r.collision_part"}};
  std::vector<std::string> outcomes;
  for (const auto& [name, expression] : kOutcomes) {
    if (std::find(swept_keys.begin(), swept_keys.end(), name) != swept_keys.end()) continue;
    outcomes.push_back(expression + " AS " + identifier(name));
  }
  std::string outcome_columns;
  for (size_t k = 0; k < outcomes.size(); ++k) {
    outcome_columns += (k > 0 ? ",\n         " : "") + outcomes[k];
  }
  const std::string id = std::to_string(experiment_id);
  return "CREATE VIEW experiment_" + id +
         " AS\n  SELECT r.id AS run_id, r.point_index, r.point_key,\n         " + columns +
         outcome_columns + "\n  FROM runs r WHERE r.experiment_id = " + id;
}

void BindText(sqlite3_stmt* s, int i, const std::string& v) {
  sqlite3_bind_text(s, i, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
}
// For strings that outlive the statement's next step (the fields of a RunRecord): no copy.
void BindStaticText(sqlite3_stmt* s, int i, const std::string& v) {
  sqlite3_bind_text(s, i, v.c_str(), static_cast<int>(v.size()), SQLITE_STATIC);
}
void BindOptionalBool(sqlite3_stmt* s, int i, const std::optional<bool>& v) {
  if (v) {
    sqlite3_bind_int(s, i, *v ? 1 : 0);
  } else {
    sqlite3_bind_null(s, i);
  }
}
void BindOptional(sqlite3_stmt* s, int i, const std::optional<double>& v) {
  if (v) {
    sqlite3_bind_double(s, i, *v);
  } else {
    sqlite3_bind_null(s, i);
  }
}

void Finalize(sqlite3_stmt*& s) {
  sqlite3_finalize(s);
  s = nullptr;
}

// A file's identity and state (device, inode, size, modification time), or "-" when missing.
std::string FileStamp(const std::string& path) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0) return "-";
  return std::to_string(st.st_dev) + ":" + std::to_string(st.st_ino) + ":" +
         std::to_string(st.st_size) + ":" + std::to_string(st.st_mtim.tv_sec) + "." +
         std::to_string(st.st_mtim.tv_nsec);
}

// The DB files as VerifyResultsDb saw them: a committed write changes the WAL or the file.
std::string DbStamp(const std::string& path) {
  return FileStamp(path) + "|" + FileStamp(path + "-wal");
}

// The DBs this process has verified, by DbStamp; guarded by the mutex.
std::mutex verified_mutex;
std::set<std::string>& VerifiedDbs() {
  static std::set<std::string> verified;
  return verified;
}

// One line of at most 200 characters of a quick_check message (which may span lines).
std::string OneLine(std::string text) {
  for (char& c : text) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return text.size() > 200 ? text.substr(0, 197) + "..." : text;
}

// Byte 18 of an SQLite file's header: the file format's write version (1 rollback journal,
// 2 WAL). SQLite opens a file with a higher one read-only; 0 when the file is not SQLite.
int HeaderWriteVersion(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char header[20] = {};
  if (!in.read(header, sizeof header)) return 0;
  if (std::string(header, 16) != std::string("SQLite format 3\0", 16)) return 0;
  return static_cast<unsigned char>(header[18]);
}

// Whether the DB has the tables of a results DB of ladder (whatever their state).
bool HasLadderTables(sqlite3* db) {
  sqlite3_stmt* s = nullptr;
  int64_t found = 0;
  if (sqlite3_prepare_v2(db,
                         "SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name IN "
                         "('meta', 'experiments', 'runs')",
                         -1, &s, nullptr) == SQLITE_OK &&
      sqlite3_step(s) == SQLITE_ROW) {
    found = sqlite3_column_int64(s, 0);
  }
  sqlite3_finalize(s);
  return found == 3;
}

}  // namespace

std::vector<std::string> SweptKeysOfPointKey(const std::string& point_key) {
  // The parts are "key=value", joined by "; ". A value is a TOML value's text: a "; " inside a
  // string ("...", with escapes, or '...') or inside an array or inline table does not end it.
  std::vector<std::string> keys;
  size_t begin = 0, depth = 0;
  char quote = 0;  // the open string's quote character, or 0
  const auto add = [&](size_t end) {
    const std::string part = point_key.substr(begin, end - begin);
    const size_t eq = part.find('=');
    if (eq != std::string::npos && eq > 0) keys.push_back(part.substr(0, eq));
  };
  for (size_t i = 0; i < point_key.size(); ++i) {
    const char c = point_key[i];
    if (quote != 0) {
      if (quote == '"' && c == '\\') {
        ++i;  // an escaped character, a quote among them
      } else if (c == quote) {
        quote = 0;
      }
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '[' || c == '{') {
      ++depth;
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    } else if (c == ';' && depth == 0 && i + 1 < point_key.size() && point_key[i + 1] == ' ') {
      add(i);
      begin = i + 2;
      ++i;
    }
  }
  if (begin < point_key.size()) add(point_key.size());
  return keys;
}

int DbBusyTimeoutMs() {
  if (const char* v = std::getenv("LADDER_DB_TIMEOUT_MS")) {
    char* end = nullptr;
    const long ms = std::strtol(v, &end, 10);
    if (end != v && *end == '\0' && ms >= 0 && ms <= 3'600'000) return static_cast<int>(ms);
  }
  return 5000;
}

std::string DescribeSqliteError(sqlite3* db, int rc) {
  const int primary = rc & 0xff;
  if (primary == SQLITE_BUSY || primary == SQLITE_LOCKED) {
    return "the DB is locked by another process (waited " +
           FormatNumber(DbBusyTimeoutMs() / 1000.0) +
           " s); wait for the other writer to finish, or use another --db "
           "(LADDER_DB_TIMEOUT_MS sets the wait)";
  }
  if (primary == SQLITE_FULL) {
    return "the disk is full (" + std::string(sqlite3_errmsg(db)) +
           "); free space and run again with --resume: what was stored is intact";
  }
  if (primary == SQLITE_IOERR) {
    // SQLite does not always keep the errno (ENOSPC, EFBIG, EIO) by the time it reports.
    return "the DB file could not be written (" + std::string(sqlite3_errmsg(db)) +
           ": the disk may be full, a file-size limit reached, or the device failing); fix "
           "that and run again with --resume: what was stored is intact";
  }
  return sqlite3_errmsg(db);
}

int StoredSchemaVersion(sqlite3* db) {
  sqlite3_stmt* version = nullptr;
  int found = 0;
  if (sqlite3_prepare_v2(db, "SELECT value FROM meta WHERE key = 'schema_version'", -1, &version,
                         nullptr) == SQLITE_OK &&
      sqlite3_step(version) == SQLITE_ROW) {
    const unsigned char* text = sqlite3_column_text(version, 0);
    found = text ? std::atoi(reinterpret_cast<const char*>(text)) : 0;
  }
  sqlite3_finalize(version);
  return found;
}

void RefuseNewerSchema(sqlite3* db, const std::string& path, const std::string& instead) {
  const int found = StoredSchemaVersion(db);
  if (found > kResultsSchemaVersion) {
    throw InputError("the results DB '" + path + "' has schema version " + std::to_string(found) +
                     ", newer than this ladder's " + std::to_string(kResultsSchemaVersion) +
                     "; use a newer ladder" + (instead.empty() ? "" : " or " + instead));
  }
}

void RefuseNonRegularFile(const std::string& path, const std::string& instead) {
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(st) || std::filesystem::is_regular_file(st) ||
      std::filesystem::is_directory(st)) {
    return;  // a folder gets its own sentence where it matters
  }
  throw InputError("the results DB '" + path +
                   "' is not a regular file (a device, a pipe or a socket) and SQLite cannot keep "
                   "its journal beside it; nothing was created; give the path of a file" +
                   (instead.empty() ? "" : ", or choose " + instead));
}

void VerifyResultsDb(sqlite3* db, const std::string& path, const std::string& instead) {
  {
    const std::lock_guard<std::mutex> lock(verified_mutex);
    if (VerifiedDbs().count(DbStamp(path)) > 0) return;
  }
  const std::string untouched =
      "; it is left untouched; restore it from a copy or run the sweep again" +
      (instead.empty() ? std::string() : " into " + instead);
  auto damaged = [&](const std::string& what) {
    throw InputError("the results DB '" + path + "' is damaged: " + what + untouched);
  };
  auto failed = [&](int rc) {
    const int primary = rc & 0xff;
    if (primary == SQLITE_BUSY || primary == SQLITE_LOCKED) {
      throw RuntimeFailure("results DB '" + path + "': " + DescribeSqliteError(db, rc));
    }
    damaged(std::string("SQLite cannot read it (") + sqlite3_errmsg(db) + ")");
  };
  // Not SQLite at all is not damage: each caller refuses such a file in its own words.
  auto not_sqlite = [](int rc) { return (rc & 0xff) == SQLITE_NOTADB; };
  // quick_check reads every page and checks the b-trees (not that indexes match their tables:
  // that is integrity_check, at up to twice the cost, docs/results-db.md); at most 10
  // problems are listed.
  sqlite3_stmt* s = nullptr;
  int rc = sqlite3_prepare_v2(db, "PRAGMA quick_check(10)", -1, &s, nullptr);
  if (not_sqlite(rc)) {
    sqlite3_finalize(s);
    return;
  }
  if (rc != SQLITE_OK) failed(rc);
  std::vector<std::string> problems;
  while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
    const unsigned char* text = sqlite3_column_text(s, 0);
    problems.emplace_back(text ? reinterpret_cast<const char*>(text) : "");
  }
  sqlite3_finalize(s);
  if (not_sqlite(rc)) return;
  if (rc != SQLITE_DONE) failed(rc);
  if (problems.size() != 1 || problems[0] != "ok") {
    damaged("PRAGMA quick_check finds " +
            (problems.size() == 1 ? std::string("1 problem: '")
                                  : std::to_string(problems.size()) + " problems, the first: '") +
            OneLine(problems.empty() ? "" : problems[0]) + "'");
  }
  // A `done` experiment holds every point of its shard: fewer or more runs mean rows were lost
  // or added behind ladder's back. Only a DB of this schema has them to count (a new, empty DB
  // or one of another program or a newer ladder is the caller's to refuse or fill).
  if (StoredSchemaVersion(db) == kResultsSchemaVersion) {
    rc = sqlite3_prepare_v2(
        db,
        "SELECT e.id, e.name, e.points, e.shard_index, e.shard_count, "
        "(SELECT count(*) FROM runs r WHERE r.experiment_id = e.id) FROM experiments e "
        "WHERE e.status = 'done' ORDER BY e.id",
        -1, &s, nullptr);
    if (rc != SQLITE_OK) {
      sqlite3_finalize(s);
      damaged(std::string("its experiments or runs cannot be read (") + sqlite3_errmsg(db) + ")");
    }
    while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
      const int64_t points = sqlite3_column_int64(s, 2);
      const int64_t index = sqlite3_column_int64(s, 3);
      const int64_t count = std::max<int64_t>(1, sqlite3_column_int64(s, 4));
      const int64_t runs = sqlite3_column_int64(s, 5);
      // Points i with i % count == index, 0 <= i < points.
      const int64_t expected = points > index ? (points - index + count - 1) / count : 0;
      if (runs == expected) continue;
      const unsigned char* name = sqlite3_column_text(s, 1);
      const std::string what =
          "experiment " + std::to_string(sqlite3_column_int64(s, 0)) + " ('" +
          (name ? reinterpret_cast<const char*>(name) : "") + "') is marked done but holds " +
          std::to_string(runs) + " runs where its " + std::to_string(points) + " points" +
          (count > 1 ? " (shard " + std::to_string(index) + "/" + std::to_string(count) + ")"
                     : std::string()) +
          " call for " + std::to_string(expected);
      sqlite3_finalize(s);
      damaged(what);
    }
    sqlite3_finalize(s);
    if (rc != SQLITE_DONE) failed(rc);
  }
  const std::lock_guard<std::mutex> lock(verified_mutex);
  VerifiedDbs().insert(DbStamp(path));
}

namespace {

// Whether a read-only connection finds the DB in need of a recovery it cannot do, rather than
// damaged: a write-ahead log to recover, or a hot rollback journal to roll back (its writer was
// killed).
bool NeedsRecovery(sqlite3* db) {
  sqlite3_stmt* probe = nullptr;
  const int rc = sqlite3_prepare_v2(db, "SELECT count(*) FROM sqlite_master", -1, &probe, nullptr);
  if (rc == SQLITE_OK) sqlite3_step(probe);
  sqlite3_finalize(probe);
  const int code = sqlite3_extended_errcode(db);
  return code == SQLITE_READONLY_RECOVERY || code == SQLITE_READONLY_CANTINIT ||
         code == SQLITE_READONLY_ROLLBACK;
}

// Recovers `path` (its write-ahead log, or its hot journal) through a read-write connection that
// reads only.
// @throws InputError when the DB cannot be opened for writing (with what to do instead).
void Recover(const std::string& path) {
  const std::string cannot =
      "the results DB '" + path +
      "' was left open by a process that was killed while writing it, and SQLite must recover "
      "it (keeping every committed row, dropping what was never committed) before it can be "
      "read, which needs write access to the DB and its folder";
  if (access(path.c_str(), W_OK) != 0) {
    throw InputError(cannot + "; make it writable for once (chmod u+w '" + path +
                     "'), or read a copy of it with its -wal or -journal file beside it");
  }
  sqlite3* rw = nullptr;
  int rc = sqlite3_open_v2(path.c_str(), &rw, SQLITE_OPEN_READWRITE, nullptr);
  if (rc == SQLITE_OK) sqlite3_busy_timeout(rw, DbBusyTimeoutMs());
  sqlite3_stmt* read = nullptr;
  if (rc == SQLITE_OK)
    rc = sqlite3_prepare_v2(rw, "SELECT count(*) FROM sqlite_master", -1, &read, nullptr);
  if (rc == SQLITE_OK) rc = sqlite3_step(read) == SQLITE_ROW ? SQLITE_OK : sqlite3_errcode(rw);
  sqlite3_finalize(read);
  const std::string why = rw != nullptr ? sqlite3_errmsg(rw) : "out of memory";
  sqlite3_close(rw);
  if (rc != SQLITE_OK) throw InputError(cannot + ", and that failed: " + why);
}

}  // namespace

ResultsDbReader::ResultsDbReader(const std::string& path) : path_(path) {
  RefuseNonRegularFile(path, "");
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError("the results DB '" + path + "' is a folder; give the path of a DB file");
  }
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw InputError("the results DB '" + path + "' does not exist; check the path");
  }
  if (access(path.c_str(), R_OK) != 0) {
    throw InputError("the results DB '" + path +
                     "' is not readable; make it readable (chmod u+r '" + path + "')");
  }
  const auto open = [&] {
    if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
      const std::string why = db_ ? sqlite3_errmsg(db_) : "out of memory";
      sqlite3_close(db_);
      db_ = nullptr;
      throw InputError("cannot open the results DB '" + path + "' read-only: " + why +
                       "; check that it is readable");
    }
    sqlite3_busy_timeout(db_, DbBusyTimeoutMs());
  };
  open();
  if (NeedsRecovery(db_)) {
    // A writer killed while it held the DB open (a sweep, a migration) leaves its write-ahead log
    // or journal for the next connection to recover, which a read-only one cannot. SQLite's
    // recovery keeps every committed row and drops what was never committed; a read-write
    // connection that only reads does it, and the DB is read read-only from then on.
    sqlite3_close(db_);
    db_ = nullptr;
    Recover(path);
    open();
  }
  try {
    // A file that is not SQLite fails on the first read of its header.
    sqlite3_stmt* probe = nullptr;
    int rc = sqlite3_prepare_v2(db_,
                                "SELECT count(*) FROM sqlite_master WHERE type = 'table' AND "
                                "name IN ('meta', 'experiments', 'runs')",
                                -1, &probe, nullptr);
    const int step = rc == SQLITE_OK ? sqlite3_step(probe) : rc;
    const int64_t tables = step == SQLITE_ROW ? sqlite3_column_int64(probe, 0) : 0;
    sqlite3_finalize(probe);
    if (step != SQLITE_ROW) {
      const int primary = step & 0xff;
      if (primary == SQLITE_BUSY || primary == SQLITE_LOCKED) {
        throw RuntimeFailure("results DB '" + path + "': " + DescribeSqliteError(db_, step));
      }
      if (primary == SQLITE_NOTADB) {
        throw InputError("'" + path +
                         "' is not a results DB written by ladder: it is not an SQLite file (" +
                         sqlite3_errmsg(db_) + "); check the path");
      }
    }
    // Damage first: a damaged DB may hide its tables (VerifyResultsDb names what is wrong).
    VerifyResultsDb(db_, path, "");
    if (step != SQLITE_ROW) {
      throw InputError("the results DB '" + path + "' is damaged: SQLite cannot read it (" +
                       sqlite3_errmsg(db_) + "); restore it from a copy or run the sweep again");
    }
    // A newer ladder may keep other tables: its version is what to tell the user.
    RefuseNewerSchema(db_, path, "");
    if (tables < 3) {
      throw InputError("'" + path +
                       "' is not a results DB written by ladder (it lacks the tables meta, "
                       "experiments and runs); give a DB that 'ladder run' wrote");
    }
    schema_version_ = StoredSchemaVersion(db_);
    if (schema_version_ == 0) {
      throw InputError("the results DB '" + path +
                       "' is damaged: it has the tables of a results DB of ladder but its meta "
                       "table holds no schema version that can be read; it is left untouched; "
                       "restore it from a copy or run the sweep again");
    }
  } catch (...) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
}

ResultsDbReader::~ResultsDbReader() {
  sqlite3_close(db_);
}

ResultsStore::ResultsStore(const std::string& path, const std::string& instead)
    : path_(path), instead_(instead) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    throw InputError("the results DB '" + path + "' is a folder; give the path of a file, e.g. '" +
                     (fs::path(path) / "results.db").string() + "'");
  }
  RefuseNonRegularFile(path, instead_);
  const fs::path parent = fs::path(path).parent_path();
  if (!parent.empty() && fs::exists(parent, ec) && !fs::is_directory(parent, ec)) {
    throw InputError("cannot create the results DB '" + path + "': '" + parent.string() +
                     "' is not a folder; move that file away or choose " + instead_);
  }
  if (!parent.empty() && !fs::is_directory(parent, ec)) {
    throw InputError("cannot create the results DB '" + path + "': the folder '" + parent.string() +
                     "' does not exist; create it or choose " + instead_);
  }
  if (fs::exists(path, ec) && access(path.c_str(), W_OK) != 0) {
    throw InputError("the results DB '" + path +
                     "' is not writable; make it writable (chmod u+w '" + path + "') or choose " +
                     instead_);
  }
  // NOMUTEX: one connection per store, used by one thread at a time (the sweep's writer stage).
  if (sqlite3_open_v2(path.c_str(), &db_,
                      SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX,
                      nullptr) != SQLITE_OK) {
    const std::string why = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw InputError("cannot open the results DB '" + path + "': " + why +
                     "; check that the folder is writable");
  }
  sqlite3_busy_timeout(db_, DbBusyTimeoutMs());  // locked by another writer: wait, then fail
  // A file that is not SQLite fails on the first read of its header.
  sqlite3_stmt* probe = nullptr;
  const int rc = sqlite3_prepare_v2(db_, "SELECT count(*) FROM sqlite_master", -1, &probe, nullptr);
  const int step = rc == SQLITE_OK ? sqlite3_step(probe) : rc;
  const int64_t objects = step == SQLITE_ROW ? sqlite3_column_int64(probe, 0) : 0;
  sqlite3_finalize(probe);
  if (step != SQLITE_ROW) {
    const int primary = step & 0xff;
    if (primary == SQLITE_BUSY || primary == SQLITE_LOCKED) {
      const std::string why = DescribeSqliteError(db_, step);
      sqlite3_close(db_);
      db_ = nullptr;
      throw RuntimeFailure("results DB '" + path + "': " + why);
    }
    const std::string why = sqlite3_errmsg(db_);
    sqlite3_close(db_);
    db_ = nullptr;
    throw InputError("'" + path + "' cannot be used as a results DB: " + why +
                     " (is it an SQLite file written by ladder?); choose " + instead_);
  }
  // A damaged DB is refused before anything else is read from it or written to it (not even
  // the pragmas below).
  if (objects > 0) {
    try {
      VerifyResultsDb(db_, path_, instead_);
    } catch (...) {
      sqlite3_close(db_);
      db_ = nullptr;
      throw;
    }
  }
  // An SQLite DB of another program: tables, but no schema version of ours. Nothing is written
  // to it (not even the pragmas below). One with ladder's tables and no readable version has
  // lost it (its meta page damaged or edited), which is not the same thing to the user.
  if (objects > 0 && StoredSchemaVersion(db_) == 0) {
    const bool ours = HasLadderTables(db_);
    sqlite3_close(db_);
    db_ = nullptr;
    if (ours) {
      throw InputError("the results DB '" + path +
                       "' is damaged: it has the tables of a results DB of ladder but its meta "
                       "table holds no schema version that can be read; it is left untouched; "
                       "restore it from a copy or run the sweep again into " +
                       instead_);
    }
    throw InputError("'" + path +
                     "' is an SQLite DB of another program, not a results DB written by ladder "
                     "(it has tables but no ladder schema); it is left untouched; choose " +
                     instead_);
  }
  // SQLite opens a file whose header asks for a newer SQLite to write it read-only; every write
  // would fail. Refused before the first one.
  if (const int write_version = HeaderWriteVersion(path); write_version > 2) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw InputError("the results DB '" + path + "' cannot be written: its header gives file " +
                     "format write version " + std::to_string(write_version) +
                     " (SQLite writes versions 1 and 2), so SQLite opens it read-only; it is "
                     "left untouched; choose " +
                     instead_);
  }
  try {
    Initialize();
  } catch (const RuntimeFailure&) {
    // Damage that only a write meets (a wrong freelist or autovacuum page in the header) is a
    // damaged file, not a failure of the run: bad input, refused before any row is written.
    // The code Exec saw: the ROLLBACK after it resets SQLite's own.
    const int primary = exec_failure_ & 0xff;
    const std::string why = sqlite3_errstr(exec_failure_);
    Close();
    if (primary == SQLITE_CORRUPT || primary == SQLITE_NOTADB) {
      throw InputError("the results DB '" + path + "' is damaged: SQLite cannot write it (" + why +
                       "); restore it from a copy or run the sweep again into " + instead_);
    }
    throw;
  } catch (...) {
    // Nothing may stay open when the constructor fails (a locked DB, a newer schema, ...).
    Close();
    throw;
  }
}

void ResultsStore::Backup(const std::string& to) {
  // The copy is written under a name of its own and renamed when complete, so that a process
  // killed while copying leaves "....bak.partial" (and perhaps its journal), never a ".bak" that
  // is not the whole DB. A partial copy a killed process left is replaced.
  const std::string partial = to + ".partial";
  std::error_code ec;
  std::filesystem::remove(partial, ec);
  std::filesystem::remove(partial + "-journal", ec);
  sqlite3* copy = nullptr;
  int rc =
      sqlite3_open_v2(partial.c_str(), &copy, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr);
  sqlite3_backup* backup =
      rc == SQLITE_OK ? sqlite3_backup_init(copy, "main", db_, "main") : nullptr;
  if (backup != nullptr) {
    rc = sqlite3_backup_step(backup, -1);
    sqlite3_backup_finish(backup);
  }
  bool ok = backup != nullptr && rc == SQLITE_DONE && sqlite3_errcode(copy) == SQLITE_OK;
  std::string why = copy != nullptr ? sqlite3_errmsg(copy) : "out of memory";
  sqlite3_close(copy);
  if (ok) {
    std::filesystem::rename(partial, to, ec);
    if (ec) {
      ok = false;
      why = ec.message();
    }
  }
  if (!ok) {
    std::filesystem::remove(partial, ec);
    std::filesystem::remove(partial + "-journal", ec);
    throw RuntimeFailure(
        "results DB '" + path_ + "' has schema version " + std::to_string(opened_version_) +
        " and is migrated to " + std::to_string(kResultsSchemaVersion) +
        " only after a copy is kept, but the copy '" + to + "' could not be written (" + why +
        "); nothing was changed; free space or make the folder writable");
  }
  backup_ = to;
}

std::string MigrationNote(const ResultsStore& store) {
  return "the results DB '" + store.path() + "' had schema version " +
         std::to_string(store.opened_version()) + " and was migrated to " +
         std::to_string(kResultsSchemaVersion) + " (docs/results-db.md); its copy as it was is '" +
         store.backup() + "', which older versions of ladder can still write to";
}

std::string MigrationBackupPath(const std::string& path, int from) {
  const std::string stem = path + ".schema-" + std::to_string(from);
  std::error_code ec;
  if (!std::filesystem::exists(stem + ".bak", ec)) return stem + ".bak";
  for (int k = 1;; ++k) {
    std::string candidate = stem + "." + std::to_string(k) + ".bak";
    if (!std::filesystem::exists(candidate, ec)) return candidate;
  }
}

void ResultsStore::Close() {
  Finalize(insert_robot_);
  Finalize(insert_scene_);
  Finalize(insert_scene_sample_);
  Finalize(insert_run_);
  Finalize(insert_sample_);
  Finalize(insert_optimal_);
  if (db_ != nullptr) sqlite3_close(db_);
  db_ = nullptr;
}

void ResultsStore::Initialize() {
  // Larger pages mean fewer page writes per row (set only while the file is still empty).
  Exec("PRAGMA page_size=16384");
  Exec("PRAGMA journal_mode=WAL");
  Exec("PRAGMA synchronous=NORMAL");
  // A sweep writes long runs of rows: keep the pages it touches in memory (64 MB at most)
  // instead of reading them back from the file.
  Exec("PRAGMA cache_size=-65536");
  Exec("PRAGMA wal_autocheckpoint=4096");
  Exec("PRAGMA foreign_keys=ON");
  // An older DB is copied whole before anything of it changes: the migration is one transaction,
  // and the copy keeps what an older ladder can still read.
  opened_version_ = StoredSchemaVersion(db_);
  if (opened_version_ > 0 && opened_version_ < kResultsSchemaVersion) {
    Backup(MigrationBackupPath(path_, opened_version_));
  }
  Exec("BEGIN IMMEDIATE");
  try {
    Exec(kSchema);
    RefuseNewerSchema(db_, path_, instead_);
    const int stored = StoredSchemaVersion(db_);
    if (stored == 0) {
      Exec(("INSERT INTO meta (key, value) VALUES ('schema_version', '" +
            std::to_string(kResultsSchemaVersion) + "')")
               .c_str());
    } else if (stored < kResultsSchemaVersion) {
      Migrate(stored);
    }
    Exec("COMMIT");
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
  if (sqlite3_prepare_v2(
          db_,
          "INSERT INTO runs (experiment_id, point_key, controller, world, solver, L, alpha_deg, "
          "beta_deg, params_json, status, steps, reached, optimal_time, ratio, max_sigma, "
          "mean_sigma, path_length_a, path_length_b, error, wall_us, point_index, robot_count, "
          "scene_sha256, clearance, collision_step, collision_part, solver_status) VALUES "
          "(?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17, ?18, ?19, "
          "?20, ?21, ?22, ?23, ?24, ?25, ?26, ?27)",
          -1, &insert_run_, nullptr) != SQLITE_OK ||
      sqlite3_prepare_v2(db_,
                         "INSERT INTO robot_metrics (run_id, robot, path_length, max_sigma, "
                         "final_error) VALUES (?1, ?2, ?3, ?4, ?5)",
                         -1, &insert_robot_, nullptr) != SQLITE_OK ||
      sqlite3_prepare_v2(db_,
                         "INSERT INTO scene_trajectories (run_id, t, robot, x, y, ex, ey, sigma) "
                         "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)",
                         -1, &insert_scene_sample_, nullptr) != SQLITE_OK ||
      sqlite3_prepare_v2(db_, "INSERT OR IGNORE INTO scenes (sha256, scene_json) VALUES (?1, ?2)",
                         -1, &insert_scene_, nullptr) != SQLITE_OK ||
      sqlite3_prepare_v2(db_,
                         "INSERT INTO trajectories (run_id, t, ax, ay, bx, by, eax, eay, ebx, eby, "
                         "sigma_a, sigma_b) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, "
                         "?12)",
                         -1, &insert_sample_, nullptr) != SQLITE_OK ||
      sqlite3_prepare_v2(db_,
                         "INSERT INTO optimal_trajectories (run_id, t, ax, ay, bx, by) VALUES "
                         "(?1, ?2, ?3, ?4, ?5, ?6)",
                         -1, &insert_optimal_, nullptr) != SQLITE_OK) {
    Fail("preparing the inserts");
  }
}

void ResultsStore::Migrate(int from) {
  // Inside Initialize's transaction: an older DB is brought up to date whole or not at all.
  // Rows already stored keep every value; a new column is NULL for them ("not recorded").
  // A column is added only where it is missing, so a DB whose version says less than it holds
  // (edited by hand, or by a tool) is brought up to date too.
  auto add = [&](const char* table, const std::string& column, const char* type) {
    sqlite3_stmt* s = nullptr;
    bool present = false;
    if (sqlite3_prepare_v2(db_, ("PRAGMA table_info(" + std::string(table) + ")").c_str(), -1, &s,
                           nullptr) == SQLITE_OK) {
      while (sqlite3_step(s) == SQLITE_ROW) {
        const unsigned char* name = sqlite3_column_text(s, 1);
        present = present || (name != nullptr && column == reinterpret_cast<const char*>(name));
      }
    }
    sqlite3_finalize(s);
    if (!present) {
      Exec(("ALTER TABLE " + std::string(table) + " ADD COLUMN " + column + " " + type).c_str());
    }
  };
  if (from < 2) {
    add("plugins", "optimised", "INTEGER");
    add("plugins", "ndebug", "INTEGER");
  }
  if (from < 3) {
    // Every run before scenes was a run of the paper's two robots: its robot count is known, and
    // so are the robots' path lengths; their largest sigma and final error were not recorded.
    add("runs", "robot_count", "INTEGER");
    add("runs", "scene_sha256", "TEXT");
    add("runs", "clearance", "REAL");
    add("runs", "collision_step", "INTEGER");
    add("runs", "collision_part", "TEXT");
    Exec("UPDATE runs SET robot_count = 2 WHERE robot_count IS NULL");
    Exec(
        "INSERT INTO robot_metrics (run_id, robot, path_length) "
        "SELECT id, 0, path_length_a FROM runs WHERE id NOT IN (SELECT run_id FROM robot_metrics) "
        "UNION ALL "
        "SELECT id, 1, path_length_b FROM runs WHERE id NOT IN (SELECT run_id FROM robot_metrics) "
        "ORDER BY 1, 2");
  }
  if (from < 4) {
    // Experiments before schema 4 had no command-line sweeps, tags, notes, end times or commits;
    // their runs no stored solver status. Each gets its view, its swept keys read off its first
    // run's point key (key=value; key=value; ...).
    add("experiments", "sweeps", "TEXT NOT NULL DEFAULT '[]'");
    for (const char* c : {"tag", "note", "finished_at", "git_commit"})
      add("experiments", c, "TEXT");
    add("experiments", "elapsed_s", "REAL");
    add("experiments", "git_dirty", "INTEGER");
    add("runs", "solver_status", "TEXT");
    std::vector<std::pair<int64_t, std::string>> keys_of;
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(db_,
                           "SELECT e.id, (SELECT r.point_key FROM runs r WHERE r.experiment_id = "
                           "e.id ORDER BY r.point_index LIMIT 1) FROM experiments e ORDER BY e.id",
                           -1, &s, nullptr) != SQLITE_OK) {
      sqlite3_finalize(s);
      Fail("reading the experiments to migrate");
    }
    while (sqlite3_step(s) == SQLITE_ROW) {
      const unsigned char* key = sqlite3_column_text(s, 1);
      keys_of.emplace_back(sqlite3_column_int64(s, 0),
                           key != nullptr ? reinterpret_cast<const char*>(key) : "");
    }
    sqlite3_finalize(s);
    for (const auto& [id, point_key] : keys_of)
      CreateExperimentView(id, SweptKeysOfPointKey(point_key));
  }
  Exec(("UPDATE meta SET value = '" + std::to_string(kResultsSchemaVersion) +
        "' WHERE key = 'schema_version'")
           .c_str());
}

ResultsStore::~ResultsStore() {
  Close();
}

void ResultsStore::Exec(const char* sql) {
  char* message = nullptr;
  const int rc = sqlite3_exec(db_, sql, nullptr, nullptr, &message);
  if (rc != SQLITE_OK) {
    exec_failure_ = rc;
    // A locked DB or a full disk gets its own sentence; otherwise SQLite's message.
    std::string why = DescribeSqliteError(db_, rc);
    if (message != nullptr && why == sqlite3_errmsg(db_)) why = message;
    sqlite3_free(message);
    throw RuntimeFailure("results DB '" + path_ + "': " + why);
  }
}

void ResultsStore::Fail(const std::string& what) const {
  throw RuntimeFailure("results DB '" + path_ + "': " + what + ": " +
                       DescribeSqliteError(db_, sqlite3_errcode(db_)));
}

int64_t ResultsStore::BeginExperiment(const ExperimentRecord& e,
                                      const std::vector<PluginRecord>& plugins) {
  Exec("BEGIN IMMEDIATE");
  try {
    const int64_t id = InsertExperiment(e, plugins);
    Exec("COMMIT");
    return id;
  } catch (...) {
    // Nothing half-written stays behind: the experiment and its plugins land together or not.
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

int64_t ResultsStore::InsertExperiment(const ExperimentRecord& e,
                                       const std::vector<PluginRecord>& plugins) {
  sqlite3_stmt* s = nullptr;
  sqlite3_prepare_v2(db_,
                     "INSERT INTO experiments (name, created_at, config, config_sha256, "
                     "engine_version, git_describe, host, threads, status, overrides, points, "
                     "shard_index, shard_count, sweeps, tag, note, git_commit, git_dirty) VALUES "
                     "(?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, 'running', ?9, ?10, ?11, ?12, ?13, ?14, "
                     "?15, ?16, ?17)",
                     -1, &s, nullptr);
  BindText(s, 1, e.name);
  BindText(s, 2, NowUtc());
  BindText(s, 3, e.config);
  BindText(s, 4, e.config_sha256);
  BindText(s, 5, e.engine_version);
  BindText(s, 6, e.git_describe);
  BindText(s, 7, e.host);
  sqlite3_bind_int(s, 8, e.threads);
  BindText(s, 9, e.overrides_json);
  sqlite3_bind_int64(s, 10, static_cast<int64_t>(e.points));
  sqlite3_bind_int64(s, 11, e.shard_index);
  sqlite3_bind_int64(s, 12, e.shard_count);
  BindText(s, 13, e.sweeps_json);
  const auto text_or_null = [&](int i, const std::string& v) {
    if (v.empty()) {
      sqlite3_bind_null(s, i);
    } else {
      BindText(s, i, v);
    }
  };
  text_or_null(14, e.tag);
  text_or_null(15, e.note);
  text_or_null(16, e.git_commit);
  if (e.git_dirty) {
    sqlite3_bind_int(s, 17, *e.git_dirty ? 1 : 0);
  } else {
    sqlite3_bind_null(s, 17);
  }
  const int rc = sqlite3_step(s);
  sqlite3_finalize(s);
  if (rc != SQLITE_DONE) Fail("adding the experiment");
  const int64_t id = sqlite3_last_insert_rowid(db_);
  CreateExperimentView(id, e.swept_keys);
  sqlite3_prepare_v2(db_,
                     "INSERT INTO plugins (experiment_id, kind, name, version, path, sha256, "
                     "optimised, ndebug) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)",
                     -1, &s, nullptr);
  for (const PluginRecord& p : plugins) {
    sqlite3_reset(s);
    sqlite3_bind_int64(s, 1, id);
    BindText(s, 2, p.kind);
    BindText(s, 3, p.name);
    BindText(s, 4, p.version);
    BindText(s, 5, p.path);
    BindText(s, 6, p.sha256);
    BindOptionalBool(s, 7, p.optimised);
    BindOptionalBool(s, 8, p.ndebug);
    if (sqlite3_step(s) != SQLITE_DONE) {
      sqlite3_finalize(s);
      Fail("adding the plugins");
    }
  }
  sqlite3_finalize(s);
  sqlite3_prepare_v2(db_,
                     "INSERT INTO scene_files (experiment_id, path, sha256) VALUES (?1, ?2, ?3)",
                     -1, &s, nullptr);
  for (const SceneFileRecord& f : e.scene_files) {
    sqlite3_reset(s);
    sqlite3_bind_int64(s, 1, id);
    BindText(s, 2, f.path);
    BindText(s, 3, f.sha256);
    if (sqlite3_step(s) != SQLITE_DONE) {
      sqlite3_finalize(s);
      Fail("adding the scene files");
    }
  }
  sqlite3_finalize(s);
  return id;
}

std::vector<SceneFileRecord> ResultsStore::StoredSceneFiles(int64_t experiment_id) {
  sqlite3_stmt* s = nullptr;
  sqlite3_prepare_v2(db_,
                     "SELECT path, sha256 FROM scene_files WHERE experiment_id = ?1 "
                     "ORDER BY path, sha256",
                     -1, &s, nullptr);
  sqlite3_bind_int64(s, 1, experiment_id);
  std::vector<SceneFileRecord> out;
  while (sqlite3_step(s) == SQLITE_ROW) {
    auto text = [&](int c) {
      const unsigned char* v = sqlite3_column_text(s, c);
      return v != nullptr ? std::string(reinterpret_cast<const char*>(v)) : std::string();
    };
    out.push_back({text(0), text(1)});
  }
  sqlite3_finalize(s);
  return out;
}

void ResultsStore::InsertRuns(int64_t experiment_id, const std::vector<RunRecord>& runs) {
  Exec("BEGIN IMMEDIATE");
  auto fail = [&](const RunRecord& r) {
    const std::string why = DescribeSqliteError(db_, sqlite3_errcode(db_));
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw RuntimeFailure("results DB '" + path_ + "': storing run '" + r.point_key + "': " + why);
  };
  for (const RunRecord& r : runs) {
    sqlite3_stmt* s = insert_run_;
    sqlite3_reset(s);
    sqlite3_bind_int64(s, 1, experiment_id);
    BindStaticText(s, 2, r.point_key);
    BindStaticText(s, 3, r.controller);
    BindStaticText(s, 4, r.world);
    if (r.solver.empty()) {
      sqlite3_bind_null(s, 5);
    } else {
      BindStaticText(s, 5, r.solver);
    }
    sqlite3_bind_double(s, 6, r.L);
    sqlite3_bind_double(s, 7, r.alpha_deg);
    sqlite3_bind_double(s, 8, r.beta_deg);
    BindStaticText(s, 9, r.params_json);
    BindStaticText(s, 10, r.status);
    sqlite3_bind_int64(s, 11, r.steps);
    sqlite3_bind_int(s, 12, r.reached ? 1 : 0);
    BindOptional(s, 13, r.optimal_time);
    BindOptional(s, 14, r.ratio);
    sqlite3_bind_double(s, 15, r.max_sigma);
    sqlite3_bind_double(s, 16, r.mean_sigma);
    sqlite3_bind_double(s, 17, r.path_length_a);
    sqlite3_bind_double(s, 18, r.path_length_b);
    if (r.error.empty()) {
      sqlite3_bind_null(s, 19);
    } else {
      BindStaticText(s, 19, r.error);
    }
    sqlite3_bind_int64(s, 20, r.wall_us);
    sqlite3_bind_int64(s, 21, static_cast<int64_t>(r.point_index));
    sqlite3_bind_int64(s, 22, r.robot_count);
    if (r.scene_sha256.empty()) {
      sqlite3_bind_null(s, 23);
    } else {
      BindStaticText(s, 23, r.scene_sha256);
    }
    BindOptional(s, 24, r.clearance);
    if (r.collision_step) {
      sqlite3_bind_int64(s, 25, *r.collision_step);
    } else {
      sqlite3_bind_null(s, 25);
    }
    if (r.collision_part.empty()) {
      sqlite3_bind_null(s, 26);
    } else {
      BindStaticText(s, 26, r.collision_part);
    }
    if (r.solver_status.empty()) {
      sqlite3_bind_null(s, 27);
    } else {
      BindStaticText(s, 27, r.solver_status);
    }
    if (sqlite3_step(s) != SQLITE_DONE) fail(r);
    const int64_t run_id = sqlite3_last_insert_rowid(db_);
    if (!r.scene_json.empty() && !r.scene_sha256.empty()) {
      sqlite3_reset(insert_scene_);
      BindStaticText(insert_scene_, 1, r.scene_sha256);
      BindStaticText(insert_scene_, 2, r.scene_json);
      if (sqlite3_step(insert_scene_) != SQLITE_DONE) fail(r);
    }
    for (size_t i = 0; i < r.robots.size(); ++i) {
      sqlite3_stmt* t = insert_robot_;
      sqlite3_reset(t);
      sqlite3_bind_int64(t, 1, run_id);
      sqlite3_bind_int64(t, 2, static_cast<int64_t>(i));
      sqlite3_bind_double(t, 3, r.robots[i].path_length);
      BindOptional(t, 4, r.robots[i].max_sigma);
      BindOptional(t, 5, r.robots[i].final_error);
      if (sqlite3_step(t) != SQLITE_DONE) fail(r);
    }
    for (const SceneSample& p : r.scene_trajectory) {
      for (size_t i = 0; i < p.position.size(); ++i) {
        sqlite3_stmt* t = insert_scene_sample_;
        sqlite3_reset(t);
        sqlite3_bind_int64(t, 1, run_id);
        sqlite3_bind_double(t, 2, p.t);
        sqlite3_bind_int64(t, 3, static_cast<int64_t>(i));
        const double v[] = {p.position[i].x(), p.position[i].y(), p.attachment[i].x(),
                            p.attachment[i].y(), i < p.sigma.size() ? p.sigma[i] : 0.0};
        for (int k = 0; k < 5; ++k) sqlite3_bind_double(t, k + 4, v[k]);
        if (sqlite3_step(t) != SQLITE_DONE) fail(r);
      }
    }
    if (r.trajectory.empty() && r.optimal.empty()) continue;
    for (const TrajectorySample& p : r.trajectory) {
      sqlite3_stmt* t = insert_sample_;
      sqlite3_reset(t);
      sqlite3_bind_int64(t, 1, run_id);
      const double v[] = {p.t,         p.a.x(),     p.a.y(),     p.b.x(),   p.b.y(),  p.end_a.x(),
                          p.end_a.y(), p.end_b.x(), p.end_b.y(), p.sigma_a, p.sigma_b};
      for (int i = 0; i < 11; ++i) sqlite3_bind_double(t, i + 2, v[i]);
      if (sqlite3_step(t) != SQLITE_DONE) fail(r);
    }
    for (const ReferenceSample& p : r.optimal) {
      sqlite3_stmt* t = insert_optimal_;
      sqlite3_reset(t);
      sqlite3_bind_int64(t, 1, run_id);
      const double v[] = {p.t, p.a.x(), p.a.y(), p.b.x(), p.b.y()};
      for (int i = 0; i < 5; ++i) sqlite3_bind_double(t, i + 2, v[i]);
      if (sqlite3_step(t) != SQLITE_DONE) fail(r);
    }
  }
  Exec("COMMIT");
}

void ResultsStore::SetExperimentLabels(int64_t experiment_id, const std::string& tag,
                                       const std::string& note) {
  for (const auto& [column, value] : {std::pair{"tag", &tag}, std::pair{"note", &note}}) {
    if (value->empty()) continue;
    sqlite3_stmt* s = nullptr;
    sqlite3_prepare_v2(
        db_, ("UPDATE experiments SET " + std::string(column) + " = ?1 WHERE id = ?2").c_str(), -1,
        &s, nullptr);
    BindText(s, 1, *value);
    sqlite3_bind_int64(s, 2, experiment_id);
    const int rc = sqlite3_step(s);
    sqlite3_finalize(s);
    if (rc != SQLITE_DONE) Fail("setting the experiment's " + std::string(column));
  }
}

void ResultsStore::CreateExperimentView(int64_t experiment_id,
                                        const std::vector<std::string>& swept_keys) {
  const std::string id = std::to_string(experiment_id);
  Exec(("DROP VIEW IF EXISTS experiment_" + id).c_str());
  Exec(ExperimentViewSql(experiment_id, swept_keys).c_str());
}

void ResultsStore::FinishExperiment(int64_t experiment_id, const std::string& status,
                                    std::optional<double> elapsed_s) {
  sqlite3_stmt* s = nullptr;
  sqlite3_prepare_v2(db_,
                     elapsed_s
                         ? "UPDATE experiments SET status = ?1, finished_at = ?3, elapsed_s = "
                           "coalesce(elapsed_s, 0) + ?4 WHERE id = ?2"
                         : "UPDATE experiments SET status = ?1 WHERE id = ?2",
                     -1, &s, nullptr);
  BindStaticText(s, 1, status);
  sqlite3_bind_int64(s, 2, experiment_id);
  if (elapsed_s) {
    BindText(s, 3, NowUtc());
    sqlite3_bind_double(s, 4, *elapsed_s);
  }
  const int rc = sqlite3_step(s);
  sqlite3_finalize(s);
  if (rc != SQLITE_DONE) Fail("finishing the experiment");
}

std::optional<StoredExperiment> ResultsStore::LatestExperiment(const std::string& name) {
  sqlite3_stmt* s = nullptr;
  if (sqlite3_prepare_v2(
          db_,
          "SELECT id, name, config, config_sha256, overrides, status, host, threads, "
          "points, shard_index, shard_count, sweeps FROM experiments WHERE name = ?1 "
          "ORDER BY id DESC LIMIT 1",
          -1, &s, nullptr) != SQLITE_OK) {
    Fail("reading the experiments");
  }
  BindText(s, 1, name);
  std::optional<StoredExperiment> out;
  const int rc = sqlite3_step(s);
  if (rc == SQLITE_ROW) {
    auto text = [&](int c) {
      return std::string(reinterpret_cast<const char*>(sqlite3_column_text(s, c)));
    };
    StoredExperiment e;
    e.id = sqlite3_column_int64(s, 0);
    e.name = text(1);
    e.config = text(2);
    e.config_sha256 = text(3);
    e.overrides_json = text(4);
    e.status = text(5);
    e.host = text(6);
    e.threads = sqlite3_column_int(s, 7);
    e.points = static_cast<uint64_t>(sqlite3_column_int64(s, 8));
    e.shard_index = static_cast<uint32_t>(sqlite3_column_int64(s, 9));
    e.shard_count = static_cast<uint32_t>(sqlite3_column_int64(s, 10));
    e.sweeps_json = text(11);
    out = e;
  }
  sqlite3_finalize(s);
  if (rc != SQLITE_ROW && rc != SQLITE_DONE) Fail("reading the experiments");
  return out;
}

std::vector<PluginRecord> ResultsStore::StoredPlugins(int64_t experiment_id) {
  sqlite3_stmt* s = nullptr;
  if (sqlite3_prepare_v2(db_,
                         "SELECT kind, name, version, path, sha256 FROM plugins "
                         "WHERE experiment_id = ?1 ORDER BY kind, name",
                         -1, &s, nullptr) != SQLITE_OK) {
    Fail("reading the plugins");
  }
  sqlite3_bind_int64(s, 1, experiment_id);
  std::vector<PluginRecord> out;
  auto text = [&](int c) {
    const unsigned char* v = sqlite3_column_text(s, c);
    return std::string(v ? reinterpret_cast<const char*>(v) : "");
  };
  int rc;
  while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
    out.push_back({text(0), text(1), text(2), text(3), text(4)});
  }
  sqlite3_finalize(s);
  if (rc != SQLITE_DONE) Fail("reading the plugins");
  return out;
}

std::vector<uint64_t> ResultsStore::StoredPoints(int64_t experiment_id) {
  sqlite3_stmt* s = nullptr;
  if (sqlite3_prepare_v2(db_, "SELECT point_index FROM runs WHERE experiment_id = ?1", -1, &s,
                         nullptr) != SQLITE_OK) {
    Fail("reading the stored runs");
  }
  sqlite3_bind_int64(s, 1, experiment_id);
  std::vector<uint64_t> out;
  int rc;
  while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
    out.push_back(static_cast<uint64_t>(sqlite3_column_int64(s, 0)));
  }
  sqlite3_finalize(s);
  if (rc != SQLITE_DONE) Fail("reading the stored runs");
  return out;
}

}  // namespace ladder
