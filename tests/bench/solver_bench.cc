// Time per solve of the reference solver (chen_optimal) through the plugin ABI, single thread,
// on instances that need Theorem 2 (the elliptic-integral equations, both senses, validation by
// integration); and the 720 solves of configs/paper.toml's instances, all statuses, as a sweep
// does them once each. Target (issue 14): under 0.2 ms per Theorem 2 solve; what limits it while
// the paper's results stay the same bit for bit is in docs/reference-solver.md section 9.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <random>

#include "instance.h"
#include "plugin_registry.h"
#include "reference.h"

namespace ladder {
namespace {

const PluginInfo& Solver() {
  static const PluginInfo* info = [] {
    auto* r = new PluginRegistry;
    r->Scan({LADDER_PLUGIN_DIR});
    return &r->Require(LADDER_KIND_SOLVER, "chen_optimal");
  }();
  return *info;
}

void SolveAll(benchmark::State& state, const std::vector<Instance>& instances) {
  const std::vector<double> values = Solver().DefaultValues();
  int64_t solves = 0;
  for (auto _ : state) {
    for (const Instance& i : instances) {
      const ReferenceResult r = SolveReference(Solver(), values, i);
      if (r.status != LADDER_SOLUTION_THEOREM2) state.SkipWithError(r.message.c_str());
      benchmark::DoNotOptimize(r.optimal_time);
      ++solves;
    }
  }
  state.SetItemsProcessed(solves);
  state.counters["ms_per_solve"] = benchmark::Counter(
      static_cast<double>(solves), benchmark::Counter::kIsRate | benchmark::Counter::kInvert,
      benchmark::Counter::kIs1000);
}

// The paper's family below the Theorem 1 boundary: L = 100..400, alpha = 0.5..12 deg.
void BM_PaperFamilyTheorem2(benchmark::State& state) {
  std::vector<Instance> instances;
  for (double L : {100.0, 200.0, 300.0, 400.0}) {
    for (double alpha : {0.5, 1.0, 2.0, 5.0, 8.0, 12.0}) {
      const Instance i = PaperFamilyInstance(L, alpha, 100, 10, 1, 1);
      const double edge = 2 * std::atan(std::exp(-L / 100)) * 180 / std::numbers::pi;
      if (alpha < edge) instances.push_back(i);
    }
  }
  SolveAll(state, instances);
}

// Random asymmetric instances whose answer is a Theorem 2 motion.
void BM_RandomTheorem2(benchmark::State& state) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const std::vector<double> values = Solver().DefaultValues();
  std::vector<Instance> instances;
  while (instances.size() < 40) {
    const double t0 = 2 * std::numbers::pi * u(rng), t1 = 2 * std::numbers::pi * u(rng);
    const double r = 300 * u(rng), h = 2 * std::numbers::pi * u(rng);
    const Vec2 b(0, 0), bg(r * std::cos(h), r * std::sin(h));
    const Instance i{b + 100 * Vec2(std::cos(t0), std::sin(t0)),
                     b,
                     bg + 100 * Vec2(std::cos(t1), std::sin(t1)),
                     bg,
                     100,
                     10,
                     1,
                     1};
    if (SolveReference(Solver(), values, i).status == LADDER_SOLUTION_THEOREM2) {
      instances.push_back(i);
    }
  }
  SolveAll(state, instances);
}

// The instances of configs/paper.toml (L = 200..1600 step 200, alpha = 1..90 deg): 17 need
// Theorem 2, the others are Theorem 1 or a translation.
void BM_PaperSweepInstances(benchmark::State& state) {
  std::vector<Instance> instances;
  for (int L = 200; L <= 1600; L += 200) {
    for (int alpha = 1; alpha <= 90; ++alpha) {
      instances.push_back(PaperFamilyInstance(L, alpha, 100, 10, 1, 1));
    }
  }
  const std::vector<double> values = Solver().DefaultValues();
  int64_t sweeps = 0;
  for (auto _ : state) {
    for (const Instance& i : instances) {
      const ReferenceResult r = SolveReference(Solver(), values, i);
      if (!r.ok) state.SkipWithError(r.message.c_str());
      benchmark::DoNotOptimize(r.optimal_time);
    }
    ++sweeps;
  }
  state.counters["ms_per_sweep"] = benchmark::Counter(
      static_cast<double>(sweeps), benchmark::Counter::kIsRate | benchmark::Counter::kInvert,
      benchmark::Counter::kIs1000);
}

BENCHMARK(BM_PaperFamilyTheorem2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperSweepInstances)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RandomTheorem2)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace ladder

BENCHMARK_MAIN();
