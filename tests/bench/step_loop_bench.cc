// Steps per second of the engine's instance loop through the plugin ABI, single thread: one step
// is both controllers plus the world update plus the engine's bookkeeping (arrival test, sigma,
// path lengths). Plugins are the real built libraries, loaded with dlopen as in production.
#include <benchmark/benchmark.h>

#include "instance.h"
#include "plugin_registry.h"
#include "simulation.h"

namespace ladder {
namespace {

const PluginRegistry& Registry() {
  static const PluginRegistry* registry = [] {
    auto* r = new PluginRegistry;
    r->Scan({LADDER_PLUGIN_DIR});
    return r;
  }();
  return *registry;
}

// Runs whole instances; reports steps/s over all of them. `instances` is the workload.
void RunInstances(benchmark::State& state, const char* controller,
                  const std::vector<Instance>& instances) {
  const PluginInfo& world = Registry().Require(LADDER_KIND_WORLD, "ideal_spring");
  const PluginInfo& ctrl = Registry().Require(LADDER_KIND_CONTROLLER, controller);
  const std::vector<double> wv = world.DefaultValues(), cv = ctrl.DefaultValues();
  int64_t steps = 0;
  for (auto _ : state) {
    for (const Instance& i : instances) {
      const RunMetrics m = Simulate(world, wv, ctrl, cv, i, SimulationOptions{0.5, 100000});
      if (m.status == RunStatus::kError) state.SkipWithError(m.error.c_str());
      steps += m.steps;
      benchmark::DoNotOptimize(m.max_sigma);
    }
  }
  state.SetItemsProcessed(steps);
  state.counters["steps_per_run"] =
      static_cast<double>(steps) / static_cast<double>(state.iterations() * instances.size());
}

// One long instance: L = 1600, alpha = 10 deg.
void BM_LongInstance(benchmark::State& state, const char* controller) {
  RunInstances(state, controller, {PaperFamilyInstance(1600, 10, 100, 10, 1, 1)});
}

// A slice of the paper's grid: L = 200..1600 step 200, alpha = 1, 10, 20, ..., 90.
void BM_PaperGrid(benchmark::State& state, const char* controller) {
  std::vector<Instance> grid;
  for (double L = 200; L <= 1600; L += 200) {
    for (double alpha : {1.0, 10.0, 20.0, 30.0, 40.0, 50.0, 60.0, 70.0, 80.0, 90.0}) {
      grid.push_back(PaperFamilyInstance(L, alpha, 100, 10, 1, 1));
    }
  }
  RunInstances(state, controller, grid);
}

BENCHMARK_CAPTURE(BM_LongInstance, alg1, "alg1")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_LongInstance, alg2, "alg2")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PaperGrid, alg1, "alg1")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PaperGrid, alg2, "alg2")->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace ladder

BENCHMARK_MAIN();
