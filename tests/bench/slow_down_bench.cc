// ALG1's slow-down factor x^s: repeated squaring for integer s (alg1::SlowDown) against std::pow,
// measured in the same run so the ratio is meaningful.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "alg1_law.h"

namespace {

std::vector<double> Ratios() {
  std::vector<double> x(1024);
  for (size_t i = 0; i < x.size(); ++i) x[i] = (static_cast<double>(i) + 0.5) / 1024.0;
  return x;
}

void BM_StdPow(benchmark::State& state) {
  const std::vector<double> x = Ratios();
  const double s = static_cast<double>(state.range(0));
  for (auto _ : state) {
    double sum = 0.0;
    for (double r : x) sum += std::pow(r, s);
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(x.size()));
}

void BM_SlowDown(benchmark::State& state) {
  const std::vector<double> x = Ratios();
  const ladder::alg1::SlowDown slow_down(static_cast<double>(state.range(0)));
  for (auto _ : state) {
    double sum = 0.0;
    for (double r : x) sum += slow_down(r);
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(x.size()));
}

BENCHMARK(BM_StdPow)->Arg(3);
BENCHMARK(BM_SlowDown)->Arg(3);

}  // namespace

BENCHMARK_MAIN();
