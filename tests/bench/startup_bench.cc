// What a process of the CLI costs to start, measured as a user sees it: each iteration forks and
// execs the real executable, waits for it, and takes its wall time and peak RSS (wait4's
// rusage). `ladder-robotd --help` is the baseline: a small executable on the same libraries of
// the C++ runtime. Run (docs/performance.md):
//   build/release/bin/startup_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only
// Counters: rss_mb is the child's peak resident set in MB (the largest over the iterations).
#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

// Runs `argv` with stdout and stderr to /dev/null; its peak RSS in kB. Aborts the benchmark if
// it does not exit 0.
long RunOnce(benchmark::State& state, const std::vector<std::string>& argv) {
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    const int null = open("/dev/null", O_WRONLY);
    dup2(null, 1);
    dup2(null, 2);
    execv(args[0], args.data());
    _exit(127);
  }
  int status = 0;
  struct rusage usage {};
  if (pid < 0 || wait4(pid, &status, 0, &usage) != pid || !WIFEXITED(status) ||
      WEXITSTATUS(status) != 0) {
    state.SkipWithError((argv[0] + " did not exit 0").c_str());
    return 0;
  }
  return usage.ru_maxrss;
}

void Measure(benchmark::State& state, const std::vector<std::string>& argv) {
  long peak_kb = 0;
  for (auto _ : state) peak_kb = std::max(peak_kb, RunOnce(state, argv));
  state.counters["rss_mb"] = static_cast<double>(peak_kb) / 1024.0;
}

const std::string kBin = LADDER_BIN_DIR;

void BM_RobotdHelp(benchmark::State& state) {
  Measure(state, {kBin + "/ladder-robotd", "--help"});
}
void BM_LadderVersion(benchmark::State& state) {
  Measure(state, {kBin + "/ladder", "--version"});
}
void BM_LadderRunQuick(benchmark::State& state) {
  Measure(state,
          {kBin + "/ladder", "run", std::string(LADDER_SOURCE_DIR) + "/configs/quick.toml", "-q"});
}

BENCHMARK(BM_RobotdHelp)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_LadderVersion)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_LadderRunQuick)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
