// Time per solve of the collocation solver's transcription (collocation_math, without the plugin
// ABI), single thread, on instances of the paper's family (B from (0, 0) to (L, 0), A at
// distance 100 at angle alpha, goal angle 180 - alpha) and on random two-robot instances.
// Target: under 50 ms per paper-family solve. Counters: Ipopt's iterations summed over every
// solve, the last mesh's intervals, and the status (1 optimal, 0 local, -1 failed).
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "collocation_math.h"

namespace ladder::collocation {
namespace {

constexpr double kPi = std::numbers::pi;

// As the plugin sets up the paper's instance: robot 0 is A at (100, 0) in the payload's frame,
// robot 1 is B at its origin.
Problem Paper(double L, double alpha_deg) {
  const double a = alpha_deg * kPi / 180.0;
  Problem p;
  p.body = {Vec2(100, 0), Vec2(0, 0)};
  p.speed = {1.0, 1.0};
  p.start = Pose{Vec2(0, 0), a};
  p.goal = Pose{Vec2(L, 0), kPi - a};
  return p;
}

void Report(benchmark::State& state, const Result& r) {
  state.counters["iterations"] = r.iterations;
  state.counters["intervals"] = r.intervals;
  state.counters["status"] = r.status == Status::kOptimal ? 1 : r.status == Status::kLocal ? 0 : -1;
}

void BM_Paper(benchmark::State& state) {
  const Problem p = Paper(static_cast<double>(state.range(0)), static_cast<double>(state.range(1)));
  Result r;
  for (auto _ : state) {
    r = Solve(p, Options{});
    benchmark::DoNotOptimize(r.time);
  }
  if (r.status == Status::kFailed) state.SkipWithError(r.message.c_str());
  Report(state, r);
}

// Random two-robot instances of equal speeds (unit ladder length and speed: the solver scales
// them away), distances up to 8 ladder lengths, any turns: the mean time per solve.
void BM_Random(benchmark::State& state) {
  std::mt19937 rng(16);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Problem> problems;
  for (int k = 0; k < state.range(0); ++k) {
    const double t0 = 2 * kPi * u(rng), t1 = 2 * kPi * u(rng), heading = 2 * kPi * u(rng);
    const double r = 8 * u(rng);
    Problem p;
    p.body = {Vec2(1, 0), Vec2(0, 0)};
    p.speed = {1.0, 1.0};
    p.start = Pose{Vec2(0, 0), t0};
    p.goal = Pose{r * Vec2(std::cos(heading), std::sin(heading)), t1};
    problems.push_back(p);
  }
  int64_t solves = 0, iterations = 0;
  for (auto _ : state) {
    for (const Problem& p : problems) {
      const Result r = Solve(p, Options{});
      if (r.status == Status::kFailed) state.SkipWithError(r.message.c_str());
      iterations += r.iterations;
      ++solves;
    }
  }
  state.counters["ms_per_solve"] = benchmark::Counter(
      static_cast<double>(solves), benchmark::Counter::kIsRate | benchmark::Counter::kInvert,
      benchmark::Counter::kIs1000);
  state.counters["iterations_per_solve"] =
      static_cast<double>(iterations) / static_cast<double>(std::max<int64_t>(solves, 1));
}

BENCHMARK(BM_Paper)
    ->ArgNames({"L", "alpha"})
    ->ArgsProduct({{200, 400, 800, 1600}, {1, 10, 45}})
    ->Unit(benchmark::kMillisecond);
// With accelerations (v = 1, a = accel_x1000 / 1000), L = 400, alpha = 45, from rest to rest
// (not named Paper: collocation_bench_smoke runs the Paper cases only).
void BM_Accelerated(benchmark::State& state) {
  Problem p = Paper(400, 45);
  p.accel.assign(2, static_cast<double>(state.range(0)) / 1000.0);
  Result r;
  for (auto _ : state) {
    r = Solve(p, Options{});
    benchmark::DoNotOptimize(r);
  }
  if (r.status == Status::kFailed) state.SkipWithError(r.message.c_str());
  Report(state, r);
  state.counters["motion_time"] = r.time;
}

BENCHMARK(BM_Accelerated)
    ->ArgName("accel_x1000")
    ->Arg(10)
    ->Arg(100)
    ->Arg(1000)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK(BM_Random)->ArgName("instances")->Arg(20)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
}  // namespace ladder::collocation

BENCHMARK_MAIN();
