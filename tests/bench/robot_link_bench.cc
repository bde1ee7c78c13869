// The hardware path's costs: one control-loop round trip over loopback (both robots' commands out,
// both states back) against ladder-robotd's emulator in lockstep, with its median and 99th
// percentile; and the spring-damper world's steps per second.
//   build/release/bin/robot_link_bench --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <algorithm>
#include <thread>

#include "emulator.h"
#include "instance.h"
#include "robot_driver.h"
#include "spring_damper_model.h"

namespace ladder::link {
namespace {

using namespace std::chrono_literals;

void BM_LockstepRoundTrip(benchmark::State& state) {
  std::unique_ptr<Emulator> emulator;
  for (uint16_t port = static_cast<uint16_t>(23000 + (getpid() * 13) % 30000);; port += 2) {
    EmulatorOptions o;
    o.port = port;
    o.watchdog_ms = 1e6;
    try {
      emulator = std::make_unique<Emulator>(o);
      break;
    } catch (const LinkError&) {
    }
  }
  std::atomic<bool> stop{false};
  std::thread server([&] { emulator->Run(stop); });
  const Instance i = PaperFamilyInstance(1e6, 45, 100, 10, 1, 1);  // far goals: never arrives
  Configure c;
  c.a_start = i.a_start;
  c.b_start = i.b_start;
  c.lockstep = true;
  RobotDriver a("robot A", Endpoint{"127.0.0.1", emulator->port()}, 2000ms);
  RobotDriver b("robot B", Endpoint{"127.0.0.1", static_cast<uint16_t>(emulator->port() + 1)},
                2000ms);
  a.Connect(0);
  b.Connect(1);
  a.Configure(c);
  b.Configure(c);
  a.Activate();
  b.Activate();
  std::vector<double> us;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    a.Write(Velocity{Vec2(1, 0)});
    b.Write(Velocity{Vec2(1, 0)});
    benchmark::DoNotOptimize(a.Read());
    benchmark::DoNotOptimize(b.Read());
    us.push_back(
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(us.begin(), us.end());
  state.counters["median_us"] = us[us.size() / 2];
  state.counters["p99_us"] = us[std::min(us.size() - 1, us.size() * 99 / 100)];
  a.Close();
  b.Close();
  stop = true;
  server.join();
}
BENCHMARK(BM_LockstepRoundTrip)->Unit(benchmark::kMicrosecond)->UseRealTime()->Iterations(5000);

void BM_SpringDamperSteps(benchmark::State& state) {
  gsl_set_error_handler_off();
  spring_damper::Model m(spring_damper::Parameters{});
  const Instance i = PaperFamilyInstance(1e6, 45, 100, 10, 1, 1);
  m.Reset(i);
  int64_t steps = 0;
  for (auto _ : state) {
    m.Step(Vec2(1, 0), Vec2(1, 0));
    ++steps;
  }
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SpringDamperSteps);

}  // namespace
}  // namespace ladder::link

BENCHMARK_MAIN();
