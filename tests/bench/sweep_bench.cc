// End-to-end sweep throughput, results DB included: configs/paper.toml (10080 points, reference
// solver, 4 recorded runs) run by RunSweep at 1 and 2 threads into a fresh DB, and the raw insert
// rate of `runs` rows. Targets (docs/performance.md): the paper sweep in under 10 s with 2
// threads, a 2-thread speed-up of at least 1.7, at least 200 000 rows/s into the DB. And the check
// of every point of a sweep of 10^4 listed values in under 1 s (BM_ValidateList).
//   build/release/bin/sweep_bench --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "plugin_registry.h"
#include "results_store.h"
#include "sweep.h"
#include "sweep_runner.h"

namespace ladder {
namespace {

namespace fs = std::filesystem;

const PluginRegistry& Registry() {
  static const PluginRegistry* registry = [] {
    auto* r = new PluginRegistry;
    r->Scan({LADDER_PLUGIN_DIR});
    return r;
  }();
  return *registry;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A DB file of its own for each use, removed with its WAL afterwards.
struct ScratchDb {
  std::string path;
  ScratchDb() {
    path =
        (fs::temp_directory_path() / ("ladder-bench-" + std::to_string(getpid()) + ".db")).string();
    Remove();
  }
  ~ScratchDb() { Remove(); }
  void Remove() const {
    for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(path + suffix);
  }
};

ExperimentRecord Record(const std::string& text, uint64_t points, int threads) {
  ExperimentRecord e;
  e.name = "bench";
  e.config = text;
  e.config_sha256 = std::string(64, '0');
  e.engine_version = "bench";
  e.host = "bench";
  e.threads = threads;
  e.points = points;
  return e;
}

void BM_PaperSweep(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  const std::string text = ReadFile(LADDER_SOURCE_DIR "/configs/paper.toml");
  const SweepInput input{text, "paper.toml", {}, SweepPlan::Parse(text, "paper.toml")};
  uint64_t points = 0;
  int64_t steps = 0;
  for (auto _ : state) {
    ScratchDb db;
    ResultsStore store(db.path);
    const int64_t id = store.BeginExperiment(Record(text, input.plan.size(), threads), {});
    SweepOptions options;
    options.threads = threads;
    const SweepSummary s = RunSweep(input, Registry(), store, id, options);
    if (s.points != input.plan.size() || s.error != 0) state.SkipWithError("sweep incomplete");
    points += s.points;
    steps += s.steps;
  }
  state.counters["points_per_s"] =
      benchmark::Counter(static_cast<double>(points), benchmark::Counter::kIsRate);
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PaperSweep)
    ->Arg(1)
    ->Arg(2)
    ->ArgName("threads")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);

// `runs` rows of the size a sweep writes, in transactions of 1024 rows as the runner commits.
void BM_InsertRuns(benchmark::State& state) {
  std::vector<RunRecord> batch(static_cast<size_t>(state.range(0)));
  for (size_t i = 0; i < batch.size(); ++i) {
    RunRecord& r = batch[i];
    r.point_key =
        "controller={plugin = \"alg2\", s = 3, c = 0.5}; instance.L=" + std::to_string(200 + i) +
        "; instance.alpha_deg=45";
    r.controller = "alg2";
    r.world = "ideal_spring";
    r.solver = "chen_optimal";
    r.L = 200 + i;
    r.alpha_deg = 45;
    r.beta_deg = 135;
    // As a paper sweep stores it.
    r.params_json =
        R"({"world":{"plugin":"ideal_spring","k":10.0,"normalize_by_length":true},"controller":)"
        R"({"plugin":"alg2","s":3.0,"c":0.5},"solver":{"plugin":"chen_optimal","end_tolerance":)"
        R"(1e-06},"instance":{"ladder_length":100.0,"robot_radius":10.0,"max_speed":1.0,"L":)"
        R"(200.0,"alpha_deg":45.0},"run":{"tolerance":0.5,"max_steps":100000,"dt":1.0}})";
    r.status = "reached";
    r.steps = 250;
    r.reached = true;
    r.optimal_time = 240.5;
    r.ratio = 1.04;
  }
  ScratchDb db;
  ResultsStore store(db.path);
  const int64_t id = store.BeginExperiment(Record("", 0, 1), {});
  uint64_t next = 0, rows = 0;
  for (auto _ : state) {
    for (RunRecord& r : batch) {
      r.point_index = next;
      r.point_key.replace(0, r.point_key.find(';'), "p" + std::to_string(next++));
    }
    store.InsertRuns(id, batch);
    rows += batch.size();
  }
  state.counters["rows_per_s"] =
      benchmark::Counter(static_cast<double>(rows), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_InsertRuns)->Unit(benchmark::kMillisecond)->UseRealTime()->Arg(1024)->Arg(8192);

// Checking every point of a sweep that lists N values of one key, as `ladder run --dry-run` and
// every sweep do before anything runs (the config text parsed once, N points on all cores).
void BM_ValidateList(benchmark::State& state) {
  const auto n = static_cast<int>(state.range(0));
  std::string values;
  for (int i = 0; i < n; ++i) values += (i > 0 ? ", " : "") + std::to_string(200 + i);
  const std::string text = ReadFile(LADDER_SOURCE_DIR "/configs/quick.toml") +
                           "\n[sweep]\n\"instance.L\" = [" + values + "]\n";
  uint64_t points = 0;
  for (auto _ : state) {
    const SweepPlan plan = SweepPlan::Parse(text, "list.toml");
    const SweepCheck check = ValidateSweep(plan, text, "list.toml", {}, Registry());
    if (!check.every_point) state.SkipWithError("not every point was checked");
    points += check.checked;
  }
  state.counters["points_per_s"] =
      benchmark::Counter(static_cast<double>(points), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ValidateList)
    ->Arg(1000)
    ->Arg(3000)
    ->Arg(10000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace ladder

BENCHMARK_MAIN();
