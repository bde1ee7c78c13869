// libFuzzer target for the openers of the results DB (engine/src/results_store.h,
// results_query.h, results_merge.h): the input is the content of a DB file, as a user could give
// it to `ladder query`, `ladder merge` or `ladder run --db`: a real DB, cut short, with bytes
// changed, or anything else. It is written to a file in the process's scratch folder
// (db_support.h) and opened by each opener in turn:
//   1. QueryResultsDb (read-only): the experiment summary and a few reads of runs and samples;
//   2. MergeShards with the file as the only input, into a new DB;
//   3. ResultsStore (read-write), then LatestExperiment, StoredPoints and the writes of a sweep:
//      BeginExperiment, InsertRuns (two runs, one with samples), FinishExperiment.
// Properties:
//   - every call returns or throws an error of the engine's own (ladder::InputError or
//     ladder::RuntimeFailure) with a message; never another exception, a crash, a hang or a
//     sanitizer report;
//   - a query's result has one cell per column in every row;
//   - the read-only openers (query, and merge for its inputs) leave the file byte for byte as it
//     was;
//   - a merge that succeeds stored as many runs as it says, at distinct points, in a DB that
//     query reads; one that fails leaves no output file behind (it did not exist before);
//   - when an input is done, SQLite holds no more memory than after the first one: every
//     connection and statement was closed, on the error paths too (SQLite allocates from the C
//     library directly here, beneath AddressSanitizer, for speed: db_support.h);
//   - a DB the store opens is usable: if the writes succeed and the file is sound afterwards
//     (PRAGMA integrity_check, run here), the experiment reads back as written: status "done",
//     two runs, their three samples and two optimal samples.
// SQLite's work per input is bounded (BoundSqliteWork), so an input cannot hang the target with
// a huge or looping file. The same function replays the checked-in corpus as a plain test
// (replay_main.cc).
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "db_support.h"
#include "fuzz_support.h"
#include "results_merge.h"
#include "results_query.h"
#include "results_store.h"

namespace ladder::fuzz {
namespace {

namespace fs = std::filesystem;

// Bigger inputs than this are skipped: the seeds are DBs of 512-byte pages of a few KiB.
constexpr size_t kMaxInput = size_t{1} << 20;
constexpr int64_t kSqliteInstructions = 2'000'000;

struct Paths {
  fs::path in, out;
};

const Paths& ThePaths() {
  static const Paths paths{ScratchFolder() / "in.db", ScratchFolder() / "out.db"};
  return paths;
}

void CheckShape(const QueryResult& r) {
  for (const auto& row : r.rows) FUZZ_CHECK(row.size() == r.columns.size());
}

// Runs `sql` on `db` through the read-only opener; the result if there is one.
std::optional<QueryResult> Query(const fs::path& db, const std::string& sql) {
  QueryResult r;
  if (!FUZZ_ONLY_ENGINE_ERROR("QueryResultsDb", r = QueryResultsDb(db.string(), sql)).ok) {
    return std::nullopt;
  }
  CheckShape(r);
  return r;
}

int64_t Integer(const QueryResult& r, size_t row, size_t column) {
  FUZZ_CHECK(row < r.rows.size() && column < r.columns.size());
  const auto& cell = r.rows[row][column];
  FUZZ_CHECK_MSG(cell.is_number_integer(), cell.dump());
  return cell.get<int64_t>();
}

bool IntegrityOk(const fs::path& db) {
  const std::optional<QueryResult> r = Query(db, "PRAGMA integrity_check");
  return r && r->rows.size() == 1 && r->rows[0].size() == 1 && r->rows[0][0] == "ok";
}

void ReadOnlyOpeners(const std::string& bytes) {
  const Paths& p = ThePaths();
  Query(p.in, kExperimentSummarySql);
  Query(p.in, "SELECT * FROM run_summary ORDER BY id LIMIT 20");
  Query(p.in,
        "SELECT r.id, count(t.t), min(t.t), max(t.sigma_a) FROM runs r JOIN trajectories t ON "
        "t.run_id = r.id GROUP BY r.id");
  Query(p.in, "SELECT * FROM plugins");
  FUZZ_CHECK_MSG(FileHolds(p.in, bytes), "a read-only query changed the DB file");
}

void Merge(const std::string& bytes) {
  const Paths& p = ThePaths();
  MergeSummary summary;
  const Outcome merged =
      FUZZ_ONLY_ENGINE_ERROR("MergeShards", summary = MergeShards(p.out.string(), {p.in.string()}));
  FUZZ_CHECK_MSG(FileHolds(p.in, bytes), "merge changed its input DB file");
  std::error_code ec;
  if (!merged.ok) {
    for (const char* suffix : {"", "-wal", "-shm"}) {
      FUZZ_CHECK_MSG(
          !fs::exists(p.out.string() + suffix, ec),
          "a failed merge left " + p.out.string() + suffix + " behind: " + merged.message);
    }
    return;
  }
  FUZZ_CHECK(summary.status == "done" || summary.status == "partial");
  FUZZ_CHECK(summary.status == "done" || !summary.notes.empty());
  const std::string id = std::to_string(summary.experiment_id);
  BoundSqliteWork(kSqliteInstructions);  // the check's own budget: what it reads is small
  const std::optional<QueryResult> counts = Query(
      p.out, "SELECT count(*), count(DISTINCT point_index) FROM runs WHERE experiment_id = " + id);
  FUZZ_CHECK_MSG(counts.has_value(), "the merged DB cannot be read");
  FUZZ_CHECK(Integer(*counts, 0, 0) == static_cast<int64_t>(summary.runs));
  FUZZ_CHECK(Integer(*counts, 0, 1) == static_cast<int64_t>(summary.runs));
}

std::vector<RunRecord> Runs() {
  RunRecord a;
  a.point_index = 0;
  a.point_key = "instance.L=200";
  a.controller = "go_to_goal";
  a.world = "kinematic";
  a.solver = "lower_bound";
  a.L = 200;
  a.alpha_deg = 45;
  a.params_json = R"({"controller":{"plugin":"go_to_goal"}})";
  a.status = "reached";
  a.steps = 3;
  a.reached = true;
  a.optimal_time = 2.5;
  a.ratio = 1.2;
  const Vec2 o = Vec2::Zero(), x = Vec2::UnitX();
  for (int i = 0; i < 3; ++i) a.trajectory.push_back({1.0 * i, o, x, o, x, 0.0, 0.5 * i});
  for (int i = 0; i < 2; ++i) a.optimal.push_back({1.0 * i, o, x});
  RunRecord b = a;
  b.point_index = 1;
  b.point_key = "instance.L=400";
  b.status = "error";
  b.reached = false;
  b.error = "the controller failed";
  b.trajectory.clear();
  b.optimal.clear();
  return {a, b};
}

void Store() {
  const Paths& p = ThePaths();
  std::optional<ResultsStore> store;
  if (!FUZZ_ONLY_ENGINE_ERROR("ResultsStore", store.emplace(p.in.string())).ok) return;
  int64_t id = 0;
  const Outcome wrote = FUZZ_ONLY_ENGINE_ERROR("writing to the results DB", {
    (void)store->LatestExperiment("fuzz");
    (void)store->StoredPoints(1);
    ExperimentRecord e;
    e.name = "fuzz";
    e.config = "name = \"fuzz\"\n";
    e.config_sha256 = "0123";
    e.engine_version = "fuzz";
    e.host = "fuzz";
    e.points = 2;
    id = store->BeginExperiment(e, {{"controller", "go_to_goal", "1", "go_to_goal.so", "ab"}});
    store->InsertRuns(id, Runs());
    store->FinishExperiment(id, "done");
  });
  FUZZ_NO_THROW("closing the results DB", store.reset());
  // A DB the opener took but that is not sound (the input was damaged where the writes did not
  // look) may read back anything; the opener's own checks decide what it takes.
  BoundSqliteWork(kSqliteInstructions);  // the checks' own budget
  if (!wrote.ok || !IntegrityOk(p.in)) return;
  const std::string experiment = "experiment_id = " + std::to_string(id);
  const std::optional<QueryResult> back =
      Query(p.in, "SELECT (SELECT status FROM experiments WHERE id = " + std::to_string(id) +
                      "), (SELECT count(*) FROM runs WHERE " + experiment +
                      "), (SELECT count(*) FROM trajectories WHERE run_id IN (SELECT id FROM runs "
                      "WHERE " +
                      experiment +
                      ")), (SELECT count(*) FROM optimal_trajectories WHERE run_id IN (SELECT id "
                      "FROM runs WHERE " +
                      experiment + "))");
  FUZZ_CHECK_MSG(back.has_value(), "a DB the store wrote to cannot be read back");
  FUZZ_CHECK_MSG(back->rows.size() == 1 && back->rows[0][0] == "done",
                 "the experiment written reads back as " + back->rows.at(0).at(0).dump());
  FUZZ_CHECK(Integer(*back, 0, 1) == 2);
  FUZZ_CHECK(Integer(*back, 0, 2) == 3);
  FUZZ_CHECK(Integer(*back, 0, 3) == 2);
}

}  // namespace
}  // namespace ladder::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace ladder::fuzz;
  UseFastSqliteMemory();
  if (size > kMaxInput) return -1;
  const Paths& p = ThePaths();
  RemoveDb(p.in);
  RemoveDb(p.out);
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  WriteBytes(p.in, bytes);
  BoundSqliteWork(kSqliteInstructions);
  ReadOnlyOpeners(bytes);
  Merge(bytes);
  Store();
  SqliteMemoryBalanced();
  return 0;
}
