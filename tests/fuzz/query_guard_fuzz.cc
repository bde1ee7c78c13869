// libFuzzer target for the read-only guard of `ladder query` (ladder::QueryResultsDb,
// engine/src/results_query.h): the input is the SQL text a user gives, run on a small results DB
// that the target writes once, with the engine's own writer (ResultsStore: an experiment, its
// plugin, three runs, samples and optimal samples; WAL mode, as every results DB). In the text,
// "$DB" stands for the DB's path and "$DIR" for its folder, so that seeds can ATTACH the DB again,
// ATTACH or VACUUM INTO a new file beside it. Properties:
//   - QueryResultsDb returns a result or throws ladder::InputError with a message; never another
//     exception, a crash, a hang or a sanitizer report;
//   - a result has one cell per column in every row;
//   - whatever the SQL, the DB file keeps its bytes, no write-ahead log with content appears
//     beside it, and no other file appears in its folder.
// SQLite's work per input is bounded (BoundSqliteWork: a recursive query that never ends is
// interrupted, and refused with InputError). The same function replays the checked-in corpus as
// a plain test (replay_main.cc).
#include <cstdint>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "db_support.h"
#include "fuzz_support.h"
#include "results_query.h"
#include "results_store.h"

namespace ladder::fuzz {
namespace {

namespace fs = std::filesystem;

constexpr size_t kMaxInput = size_t{1} << 16;
constexpr int64_t kSqliteInstructions = 1'000'000;

struct GuardedDb {
  fs::path folder, db;
  std::string bytes;  ///< the DB file as written
};

RunRecord Run(uint64_t index, double L, int samples) {
  RunRecord r;
  r.point_index = index;
  r.point_key = "instance.L=" + std::to_string(static_cast<int>(L));
  r.controller = "go_to_goal";
  r.world = "kinematic";
  r.solver = "lower_bound";
  r.L = L;
  r.alpha_deg = 45;
  r.params_json = R"({"controller":{"plugin":"go_to_goal","gain":0.5},"world":{"k":1}})";
  r.status = "reached";
  r.steps = samples;
  r.reached = true;
  r.optimal_time = L / 2;
  r.ratio = 1.25;
  const Vec2 o = Vec2::Zero(), x = Vec2::UnitX();
  for (int i = 0; i < samples; ++i) {
    r.trajectory.push_back({1.0 * i, o, x, o, x, 0.5 * i, 0.25 * i});
    r.optimal.push_back({1.0 * i, o, x});
  }
  return r;
}

const GuardedDb& TheDb() {
  static const GuardedDb* const guarded = [] {
    auto* g = new GuardedDb;  // never freed: used until the process exits
    g->folder = ScratchFolder() / "guarded";
    fs::create_directories(g->folder);
    g->db = g->folder / "results.db";
    FUZZ_NO_THROW("writing the guarded DB", {
      ResultsStore store(g->db.string());
      ExperimentRecord e;
      e.name = "guarded";
      e.config = "name = \"guarded\"\n";
      e.config_sha256 = "0123";
      e.engine_version = "fuzz";
      e.host = "fuzz";
      e.points = 3;
      const int64_t id =
          store.BeginExperiment(e, {{"controller", "go_to_goal", "1", "go_to_goal.so", "ab"}});
      store.InsertRuns(id, {Run(0, 200, 3), Run(1, 400, 0), Run(2, 800, 2)});
      store.FinishExperiment(id, "done");
    });
    g->bytes = ReadBytes(g->db);
    FUZZ_CHECK(!g->bytes.empty());
    return g;
  }();
  return *guarded;
}

void ReplaceAll(std::string& text, const std::string& from, const std::string& to) {
  for (size_t at = 0; (at = text.find(from, at)) != std::string::npos; at += to.size()) {
    text.replace(at, from.size(), to);
  }
}

// The DB's bytes are as written, a log beside it holds nothing, and nothing else is in the folder.
void CheckUntouched(const GuardedDb& g, const std::string& sql) {
  FUZZ_CHECK_MSG(FileHolds(g.db, g.bytes), "the query changed the DB: " + sql);
  std::error_code ec;
  const std::string name = g.db.filename().string();
  for (const fs::directory_entry& e : fs::directory_iterator(g.folder, ec)) {
    const std::string file = e.path().filename().string();
    if (file == name || file == name + "-shm") continue;
    FUZZ_CHECK_MSG(file == name + "-wal", "the query made the file " + file + ": " + sql);
    FUZZ_CHECK_MSG(fs::file_size(e.path(), ec) == 0, "the query wrote to the WAL: " + sql);
  }
  FUZZ_CHECK(!ec);
}

}  // namespace
}  // namespace ladder::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace ladder;
  using namespace ladder::fuzz;
  if (size > kMaxInput) return -1;
  const GuardedDb& g = TheDb();
  std::string sql(reinterpret_cast<const char*>(data), size);
  ReplaceAll(sql, "$DB", g.db.string());
  ReplaceAll(sql, "$DIR", g.folder.string());
  BoundSqliteWork(kSqliteInstructions);
  QueryResult result;
  if (FUZZ_ONLY_INPUT_ERROR("QueryResultsDb", result = QueryResultsDb(g.db.string(), sql)).ok) {
    for (const auto& row : result.rows) FUZZ_CHECK(row.size() == result.columns.size());
  }
  CheckUntouched(g, sql);
  return 0;
}
