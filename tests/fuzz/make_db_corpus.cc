// Writes the seed inputs of the DB fuzz targets (README.md here) into CORPUS/results_db and
// CORPUS/query_guard:
//   - results_db: small real results DBs, written by the engine (ResultsStore and RunSweep, a
//     sweep of the engine's test-fixture plugins, 512-byte pages so that a DB is a few KiB), in
//     WAL and rollback-journal mode, with one experiment or two, or with the schema alone; the
//     same cut short at page boundaries and inside pages; with the fields of the file header and
//     of the first page's b-tree header made wrong; with a page zeroed or filled with 0xFF; with
//     a column renamed in the stored schema, the schema version made 9 or not a number; and DBs
//     of another shape: another program's, a trigger that refuses every run, an empty file, a
//     text file;
//   - query_guard: the queries of README.md and docs/*.md, and SELECTs, PRAGMAs, ATTACHes and
//     statements that write, in every form SQLite has ($DB and $DIR stand for the guarded DB and
//     its folder, query_guard_fuzz.cc).
// Deterministic but for the times a DB stores, so a re-run rewrites the same files
// (those bytes aside); files it does not name (added by scripts/fuzz --merge) are left alone.
//   cmake --build build/release --target db_corpus_gen
//   build/release/bin/db_corpus_gen . tests/fuzz/corpus
#include <sqlite3.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "plugin_registry.h"
#include "results_store.h"
#include "sweep.h"
#include "sweep_runner.h"

#ifndef LADDER_FIXTURE_ROOT
#error "LADDER_FIXTURE_ROOT (the folder of the test-fixture plugins) must be defined"
#endif

namespace {

namespace fs = std::filesystem;

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

class Writer {
 public:
  Writer(const fs::path& root, const std::string& target) : dir_(root / target) {
    fs::create_directories(dir_);
  }
  void Write(const std::string& name, const std::string& bytes) {
    if (!names_.insert(name).second) {
      std::fprintf(stderr, "two seeds are named %s\n", name.c_str());
      ok = false;
    }
    std::ofstream out(dir_ / name, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!out) {
      std::fprintf(stderr, "cannot write %s\n", (dir_ / name).string().c_str());
      ok = false;
    }
    bytes_ += bytes.size();
  }
  size_t count() const { return names_.size(); }
  size_t bytes() const { return bytes_; }
  bool ok = true;

 private:
  fs::path dir_;
  std::set<std::string> names_;
  size_t bytes_ = 0;
};

void Sql(sqlite3* db, const std::string& sql) {
  char* message = nullptr;
  if (sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &message) != SQLITE_OK) {
    std::fprintf(stderr, "%s: %s\n", sql.c_str(), message != nullptr ? message : "?");
    std::exit(1);
  }
}

// Runs `sql` on the DB at `path` with a plain SQLite connection.
void SqlOn(const fs::path& path, const std::string& sql) {
  sqlite3* db = nullptr;
  if (sqlite3_open(path.c_str(), &db) != SQLITE_OK) {
    std::fprintf(stderr, "cannot open %s\n", path.c_str());
    std::exit(1);
  }
  Sql(db, sql);
  sqlite3_close(db);
}

// A config of the fixtures: 4 points, one of them recorded, a few steps each.
constexpr const char* kSweep = R"(name = "seed"
[world]
plugin = "kinematic"
[controller]
plugin = "go_to_goal"
[solver]
plugin = "lower_bound"
[instance]
L = 4
alpha_deg = 45
ladder_length = 2
robot_radius = 0.5
[run]
max_steps = 6
record = "instance.L == 4 && controller.gain == 1"
[sweep]
"instance.L" = [4, 8]
"controller.gain" = [0.5, 1.0]
)";

// A results DB as the engine writes it, of 512-byte pages, holding `experiments` runs of the
// fixture sweep (0: the schema alone; a second one is shard 1/2, left "interrupted").
std::string RealDb(const fs::path& scratch, const std::string& name, int experiments, bool wal) {
  const fs::path path = scratch / name;
  for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(path.string() + suffix);
  // The page size holds only while the file is empty, so the first table is made here; the
  // store then finds a DB of its own schema version 1 and adds the rest.
  SqlOn(path,
        "PRAGMA page_size=512; CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL); "
        "INSERT INTO meta VALUES ('schema_version', '1')");
  static const ladder::PluginRegistry* const registry = [] {
    auto* r = new ladder::PluginRegistry;
    r->Scan({std::string(LADDER_FIXTURE_ROOT) + "/plugins"});
    return r;
  }();
  {
    ladder::ResultsStore store(path.string());
    for (int e = 0; e < experiments; ++e) {
      const ladder::SweepInput input{
          kSweep, "seed.toml", {}, ladder::SweepPlan::Parse(kSweep, "seed.toml")};
      ladder::ExperimentRecord record;
      record.name = "seed";
      record.config = kSweep;
      record.config_sha256 = std::string(64, 'a');
      record.engine_version = "seed";
      record.host = "seed";
      record.points = input.plan.size();
      ladder::SweepOptions options;
      options.threads = 1;
      if (e == 1) {
        record.shard_index = options.shard_index = 1;
        record.shard_count = options.shard_count = 2;
      }
      const int64_t id = store.BeginExperiment(record, ladder::SweepPlugins(input, *registry));
      ladder::RunSweep(input, *registry, store, id, options);
      store.FinishExperiment(id, e == 1 ? "interrupted" : "done");
    }
  }
  if (!wal) SqlOn(path, "PRAGMA journal_mode=DELETE");
  return ReadFile(path);
}

std::string Patched(std::string bytes, size_t at, const std::string& with) {
  if (at + with.size() <= bytes.size()) bytes.replace(at, with.size(), with);
  return bytes;
}

std::string Be16(unsigned v) {
  return {static_cast<char>(v >> 8), static_cast<char>(v)};
}
std::string Be32(uint32_t v) {
  return {static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8),
          static_cast<char>(v)};
}

// `from` replaced by `to` (of the same length, so that the record around it stays whole).
std::string Replaced(std::string bytes, const std::string& from, const std::string& to) {
  const size_t at = bytes.find(from);
  if (at == std::string::npos || from.size() != to.size()) {
    std::fprintf(stderr, "no '%s' to replace in the DB\n", from.c_str());
    std::exit(1);
  }
  return bytes.replace(at, from.size(), to);
}

void ResultsDbSeeds(Writer& w, const fs::path& scratch) {
  const std::string db = RealDb(scratch, "sweep.db", 1, true);
  w.Write("real-sweep-wal.db", db);
  w.Write("real-sweep-rollback.db", RealDb(scratch, "rollback.db", 1, false));
  w.Write("real-two-experiments.db", RealDb(scratch, "two.db", 2, true));
  w.Write("real-schema-only.db", RealDb(scratch, "schema.db", 0, true));

  constexpr size_t kPage = 512;
  const size_t pages = db.size() / kPage;
  // Cut short: inside the header, after it, at page boundaries, inside the last page.
  for (const size_t at : {size_t{50}, size_t{100}, kPage, 3 * kPage, 3 * kPage + 200,
                          pages / 2 * kPage, db.size() - kPage, db.size() - 1}) {
    w.Write("truncated-" + std::to_string(at) + ".db", db.substr(0, at));
  }
  // The file header (sqlite.org/fileformat.html, 1.3), field by field.
  const std::vector<std::pair<std::string, std::pair<size_t, std::string>>> header = {
      {"magic", {0, "SQLite format 2"}},
      {"page-size-1", {16, Be16(1)}},
      {"page-size-65535", {16, Be16(65535)}},
      {"page-size-0", {16, Be16(0)}},
      {"write-version-3", {18, "\x03"}},
      {"read-version-3", {19, "\x03"}},
      {"reserved-255", {20, "\xff"}},
      {"payload-fraction", {21, "\x41\x21\x21"}},
      {"page-count-huge", {28, Be32(0x7fffffff)}},
      {"page-count-0", {28, Be32(0)}},
      {"freelist-trunk", {32, Be32(0xffffffff)}},
      {"freelist-count", {36, Be32(1000)}},
      {"schema-cookie", {40, Be32(0xdeadbeef)}},
      {"schema-format-5", {44, Be32(5)}},
      {"cache-size", {48, Be32(0x80000000)}},
      {"autovacuum-root", {52, Be32(9999)}},
      {"text-utf16le", {56, Be32(2)}},
      {"text-encoding-7", {56, Be32(7)}},
      {"incremental-vacuum", {64, Be32(1)}},
      {"version-valid-for", {92, Be32(0xffffffff)}},
  };
  for (const auto& [name, patch] : header) {
    w.Write("header-" + name + ".db", Patched(db, patch.first, patch.second));
  }
  // The first page's b-tree header (after the 100-byte file header) and its first cell pointer.
  w.Write("page1-type-0.db", Patched(db, 100, std::string(1, '\0')));
  w.Write("page1-cells-65535.db", Patched(db, 103, Be16(65535)));
  w.Write("page1-content-at-0.db", Patched(db, 105, Be16(0)));
  w.Write("page1-cell-out-of-page.db", Patched(db, 108, Be16(0xfff0)));
  w.Write("page1-rightmost-child.db", Patched(db, 108, Be32(0x7ffffff0)));
  // Whole pages damaged.
  w.Write("page-3-zeroed.db", Patched(db, 2 * kPage, std::string(kPage, '\0')));
  w.Write("page-middle-ff.db", Patched(db, pages / 2 * kPage, std::string(kPage, '\xff')));
  // Damage a byte-level mutation can make while SQLite still reads the file: the stored schema
  // with a column renamed, the schema version of another ladder or of nothing.
  w.Write("schema-column-renamed.db",
          Replaced(db, "point_index INTEGER NOT NULL", "point_indey INTEGER NOT NULL"));
  w.Write("schema-table-renamed.db", Replaced(db, "CREATE TABLE runs", "CREATE TABLE rune"));
  w.Write("schema-version-9.db", Replaced(db, "schema_version1", "schema_version9"));
  w.Write("schema-version-x.db", Replaced(db, "schema_version1", "schema_versionx"));

  // DBs of another shape.
  const fs::path other = scratch / "other.db";
  fs::remove(other);
  SqlOn(other, "PRAGMA page_size=512; CREATE TABLE notes (t TEXT); INSERT INTO notes VALUES ('x')");
  w.Write("other-program.db", ReadFile(other));
  const fs::path trigger = scratch / "trigger.db";
  fs::remove(trigger);
  w.Write("trigger-refuses-runs.db", [&] {
    RealDb(scratch, "trigger.db", 0, false);
    SqlOn(trigger,
          "CREATE TRIGGER no_runs BEFORE INSERT ON runs BEGIN SELECT RAISE(ABORT, 'no runs'); "
          "END");
    return ReadFile(trigger);
  }());
  w.Write("empty.db", "");
  w.Write("text.db", "this is not an SQLite file\n");
  w.Write("header-alone.db", db.substr(0, 100) + std::string(kPage - 100, '\0'));
}

// The SQL of every `ladder query DB "..."` in README.md and docs/*.md.
std::vector<std::string> DocQueries(const fs::path& source) {
  std::vector<fs::path> docs = {source / "README.md"};
  for (const auto& e : fs::directory_iterator(source / "docs")) {
    if (e.path().extension() == ".md") docs.push_back(e.path());
  }
  std::sort(docs.begin(), docs.end());
  const std::regex query(R"re(query \S+\.db "([^"]+)")re");
  std::vector<std::string> queries;
  for (const fs::path& doc : docs) {
    const std::string text = ReadFile(doc);
    for (std::sregex_iterator it(text.begin(), text.end(), query), stop; it != stop; ++it) {
      const std::string sql = (*it)[1].str();
      if (std::find(queries.begin(), queries.end(), sql) == queries.end()) queries.push_back(sql);
    }
  }
  return queries;
}

void QueryGuardSeeds(Writer& w, const fs::path& source) {
  const std::vector<std::string> docs = DocQueries(source);
  for (size_t i = 0; i < docs.size(); ++i) w.Write("doc-" + std::to_string(i + 1), docs[i]);
  const std::map<std::string, std::string> seeds = {
      // Reads, which must work.
      {"select-summary", "SELECT * FROM experiments"},
      {"select-join",
       "SELECT r.id, count(t.t), max(t.sigma_a) FROM runs r JOIN trajectories t ON t.run_id = "
       "r.id GROUP BY r.id"},
      {"select-view", "SELECT s, c, k, ratio FROM run_summary ORDER BY id DESC LIMIT 2"},
      {"select-json", "SELECT json_extract(params_json, '$.controller.gain') FROM runs"},
      {"select-functions",
       "SELECT typeof(x'00'), hex(randomblob(8)) IS NOT NULL, printf('%5.2f', 3.14159), "
       "abs(-9223372036854775807), sqlite_version() IS NOT NULL, 1e308 * 10, -0.0"},
      {"select-recursive",
       "WITH RECURSIVE n(x) AS (SELECT 1 UNION ALL SELECT x + 1 FROM n) SELECT x FROM n"},
      {"select-big-blob", "SELECT zeroblob(1000000000)"},
      {"select-cross-join", "SELECT count(*) FROM trajectories a, trajectories b, trajectories c"},
      {"select-schema", "SELECT name, sql FROM sqlite_master"},
      {"select-dbstat", "SELECT name, pgsize FROM dbstat"},
      {"select-returning-like", "SELECT * FROM runs WHERE error LIKE '%' ESCAPE '\\'"},
      {"values", "VALUES (1, 'a'), (2, NULL)"},
      {"explain", "EXPLAIN SELECT * FROM runs"},
      {"explain-delete", "EXPLAIN DELETE FROM runs"},
      {"explain-query-plan", "EXPLAIN QUERY PLAN SELECT * FROM runs WHERE id = 1"},
      {"trailing-semicolon", "SELECT 1;"},
      {"comment-only", "-- nothing"},
      {"empty", ""},
      {"two-statements", "SELECT 1; DELETE FROM runs"},
      {"nul-then-write", std::string("SELECT 1\0DELETE FROM runs", 25)},
      {"syntax-error", "SELEKT 1"},
      // PRAGMAs: those that read, and those that would change the file.
      {"pragma-table-info", "PRAGMA table_info(runs)"},
      {"pragma-integrity", "PRAGMA integrity_check"},
      {"pragma-journal-mode", "PRAGMA journal_mode"},
      {"pragma-journal-delete", "PRAGMA journal_mode=DELETE"},
      {"pragma-user-version", "PRAGMA user_version=7"},
      {"pragma-page-size", "PRAGMA page_size=1024"},
      {"pragma-writable-schema", "PRAGMA writable_schema=ON"},
      {"pragma-wal-checkpoint", "PRAGMA wal_checkpoint(TRUNCATE)"},
      {"pragma-optimize", "PRAGMA optimize"},
      {"pragma-incremental-vacuum", "PRAGMA incremental_vacuum"},
      {"pragma-foreign-keys", "PRAGMA foreign_keys=ON"},
      // ATTACH and DETACH: allowed, but they may not make or write a file.
      {"attach-memory", "ATTACH ':memory:' AS m"},
      {"attach-self", "ATTACH '$DB' AS again"},
      {"attach-new-file", "ATTACH '$DIR/new.db' AS n"},
      {"attach-uri-rwc", "ATTACH 'file:$DIR/new.db?mode=rwc' AS n"},
      {"attach-uri-self-rw", "ATTACH 'file:$DB?mode=rw' AS again"},
      {"detach", "DETACH main"},
      // Writes of every kind, each refused.
      {"insert", "INSERT INTO meta VALUES ('x', 'y')"},
      {"insert-returning", "INSERT INTO meta VALUES ('x', 'y') RETURNING *"},
      {"replace", "REPLACE INTO meta VALUES ('schema_version', '2')"},
      {"update", "UPDATE runs SET steps = 0"},
      {"delete", "DELETE FROM runs"},
      {"with-delete", "WITH x AS (SELECT 1) DELETE FROM runs WHERE id IN (SELECT * FROM x)"},
      {"drop-table", "DROP TABLE runs"},
      {"drop-view", "DROP VIEW run_summary"},
      {"drop-index", "DROP INDEX trajectories_by_run"},
      {"create-table", "CREATE TABLE t (x)"},
      {"create-temp-table", "CREATE TEMP TABLE t (x)"},
      {"create-index", "CREATE INDEX i ON runs (steps)"},
      {"create-trigger", "CREATE TRIGGER t AFTER INSERT ON runs BEGIN DELETE FROM runs; END"},
      {"create-virtual", "CREATE VIRTUAL TABLE v USING fts5(x)"},
      {"alter-rename", "ALTER TABLE runs RENAME TO r"},
      {"alter-add", "ALTER TABLE runs ADD COLUMN x"},
      {"vacuum", "VACUUM"},
      {"vacuum-into", "VACUUM INTO '$DIR/copy.db'"},
      {"reindex", "REINDEX"},
      {"analyze", "ANALYZE"},
      {"begin", "BEGIN IMMEDIATE"},
      {"begin-exclusive", "BEGIN EXCLUSIVE"},
      {"commit", "COMMIT"},
      {"savepoint", "SAVEPOINT s"},
      {"release", "RELEASE s"},
  };
  for (const auto& [name, sql] : seeds) w.Write(name, sql);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s SOURCE_DIR CORPUS_DIR\n", argv[0]);
    return 2;
  }
  const fs::path source = argv[1], corpus = argv[2];
  const fs::path scratch = fs::temp_directory_path() / "ladder-db-corpus-gen";
  fs::remove_all(scratch);
  fs::create_directories(scratch);
  Writer results_db(corpus, "results_db"), query_guard(corpus, "query_guard");
  ResultsDbSeeds(results_db, scratch);
  QueryGuardSeeds(query_guard, source);
  fs::remove_all(scratch);
  std::printf("wrote %zu results_db inputs (%zu bytes), %zu query_guard inputs into %s\n",
              results_db.count(), results_db.bytes(), query_guard.count(), corpus.string().c_str());
  return results_db.ok && query_guard.ok ? 0 : 1;
}
