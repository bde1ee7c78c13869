// The points of a sweep computed concurrently, as the pipeline's workers do, from plain threads
// sharing one SweepInput, registry and ReferenceCache: the same rows as one by one. scripts/test
// also runs this under ThreadSanitizer, where it checks the concurrent part of a sweep (plugin
// objects, the reference cache, the record filter) for data races.
#include "sweep_runner.h"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "plugin_harness.h"
#include "reference.h"

namespace ladder {
namespace {

constexpr const char* kConfig = R"(
[world]
plugin = "kinematic"
[controller]
plugin = "go_to_goal"
[solver]
plugin = "lower_bound"
[instance]
L = 200
alpha_deg = 10
[run]
record = "instance.alpha_deg in [20, 70] || controller.gain < 0.5"
[sweep]
"instance.alpha_deg" = { from = 10, to = 80, step = 10 }
"instance.L" = [200, 300, 400]
"controller.gain" = [0.25, 1.0]
)";

void ExpectSameRow(const RunRecord& a, const RunRecord& b) {
  EXPECT_EQ(a.point_index, b.point_index);
  EXPECT_EQ(a.point_key, b.point_key);
  EXPECT_EQ(a.params_json, b.params_json);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.error, b.error);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.optimal_time, b.optimal_time);
  EXPECT_EQ(a.ratio, b.ratio);
  EXPECT_EQ(a.max_sigma, b.max_sigma);
  EXPECT_EQ(a.path_length_a, b.path_length_a);
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (size_t t = 0; t < a.trajectory.size(); ++t) ASSERT_EQ(a.trajectory[t].a, b.trajectory[t].a);
}

TEST(SweepRunner, PointsComputedOnSeveralThreadsAtOnceEqualThoseComputedOneByOne) {
  const PluginRegistry& registry =
      testing::RegistryOf(std::string(LADDER_FIXTURE_ROOT) + "/plugins");
  const SweepInput input{kConfig, "concurrent.toml", {}, SweepPlan::Parse(kConfig, "c.toml")};
  const uint64_t n = input.plan.size();
  ASSERT_EQ(n, 48u);

  std::vector<RunRecord> serial;
  for (uint64_t i = 0; i < n; ++i) serial.push_back(RunPoint(input, i, registry));

  // Four threads, interleaved points, one shared cache: every instance is solved by whichever
  // thread meets it first, and the threads meet the same instances at about the same time.
  ReferenceCache cache;
  std::vector<RunRecord> parallel(n);
  std::vector<std::thread> threads;
  for (uint64_t t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (uint64_t i = t; i < n; i += 4) parallel[i] = RunPoint(input, i, registry, &cache);
    });
  }
  for (std::thread& thread : threads) thread.join();

  int recorded = 0;
  for (uint64_t i = 0; i < n; ++i) {
    SCOPED_TRACE(serial[i].point_key);
    ExpectSameRow(serial[i], parallel[i]);
    EXPECT_EQ(serial[i].status, "reached");
    recorded += serial[i].trajectory.empty() ? 0 : 1;
  }
  EXPECT_EQ(recorded, 24 + 12 - 6);  // gain 0.25 (24) or alpha 20 or 70 (12), both (6)
}

// The stop flag that RunSweep raises on a signal ends a run at its next step as "interrupted" (a
// row RunSweep never stores); left down, it changes nothing. run.max_wall_s ends a run as
// "timeout" with a message saying which limit and how to lift it.
TEST(SweepRunner, TheStopFlagInterruptsARunAndMaxWallSEndsItAsATimeout) {
  const PluginRegistry& registry =
      testing::RegistryOf(std::string(LADDER_FIXTURE_ROOT) + "/plugins");
  const SweepInput input{kConfig, "concurrent.toml", {}, SweepPlan::Parse(kConfig, "c.toml")};
  std::atomic<bool> stop{false};
  for (uint64_t i : {0, 7, 47}) {
    SCOPED_TRACE(i);
    ExpectSameRow(RunPoint(input, i, registry, nullptr, &stop), RunPoint(input, i, registry));
  }
  stop = true;
  const RunRecord stopped = RunPoint(input, 5, registry, nullptr, &stop);
  EXPECT_EQ(stopped.status, "interrupted");
  EXPECT_EQ(stopped.steps, 0);

  // 2 x 2 ms a step for about 200 steps (0.8 s), limited to 0.1 s.
  const std::string slow = R"(
[world]
plugin = "kinematic"
[controller]
plugin = "stubborn"
sleep_ms = 2
[instance]
L = 200
alpha_deg = 10
[run]
max_wall_s = 0.1
)";
  const SweepInput wall{slow, "slow.toml", {}, SweepPlan::Parse(slow, "slow.toml")};
  const RunRecord timed_out = RunPoint(wall, 0, registry);
  EXPECT_EQ(timed_out.status, "timeout");
  EXPECT_GT(timed_out.steps, 0);
  EXPECT_LT(timed_out.steps, 190);
  EXPECT_GE(timed_out.wall_us, 100000);
  EXPECT_EQ(timed_out.error,
            "the run took longer than run.max_wall_s = 0.1 s and was stopped after " +
                std::to_string(timed_out.steps) +
                " steps; raise run.max_wall_s, or set it to 0 for no limit");
}

constexpr const char* kLong = R"(
[world]
plugin = "kinematic"
[controller]
plugin = "go_to_goal"
[solver]
plugin = "lower_bound"
[instance]
L = 3000000
alpha_deg = 90
[run]
max_steps = 10
)";

// Recording solved the optimal time again with its motion sampled every dt: 3e6 samples here, and
// on a longer instance gigabytes, with the time lost (NULL) when memory ran out. The time is now
// the one every run gets; the motion is sampled every k dt with at most kMaxReferenceSamples.
TEST(RunPoint, RecordingChangesNoNumberAndSamplesTheOptimalMotionWithinTheCap) {
  const PluginRegistry& registry =
      testing::RegistryOf(std::string(LADDER_FIXTURE_ROOT) + "/plugins");
  const std::string plain = kLong;
  const std::string recorded = plain + "record = \"all\"\n";
  const SweepInput a{plain, "long.toml", {}, SweepPlan::Parse(plain, "long.toml")};
  const SweepInput b{recorded, "long.toml", {}, SweepPlan::Parse(recorded, "long.toml")};
  const RunRecord without = RunPoint(a, 0, registry);
  const RunRecord with = RunPoint(b, 0, registry);
  ASSERT_EQ(with.status, "timeout") << with.error;
  EXPECT_EQ(with.optimal_time, without.optimal_time);
  EXPECT_EQ(with.optimal_time, 3e6);
  EXPECT_EQ(with.ratio, without.ratio);
  EXPECT_EQ(with.steps, without.steps);
  EXPECT_EQ(with.trajectory.size(), 11u);
  EXPECT_TRUE(without.optimal.empty());
  ASSERT_GE(with.optimal.size(), 2u);
  EXPECT_LE(with.optimal.size(), static_cast<size_t>(kMaxReferenceSamples) + 1);
  EXPECT_EQ(with.optimal[1].t - with.optimal[0].t, 3.0);  // a whole number of steps dt = 1
  EXPECT_EQ(with.optimal.back().t, 3e6);
}

TEST(RunPoint, ARecordedRunOverTheStepCapIsAnErrorRowSayingTheKeyToRaise) {
  const PluginRegistry& registry =
      testing::RegistryOf(std::string(LADDER_FIXTURE_ROOT) + "/plugins");
  const std::string text = std::string(kLong) + "record = \"all\"\nmax_recorded_steps = 9\n";
  const SweepInput input{text, "long.toml", {}, SweepPlan::Parse(text, "long.toml")};
  const RunRecord row = RunPoint(input, 0, registry);
  EXPECT_EQ(row.status, "error");
  EXPECT_NE(row.error.find("more than run.max_recorded_steps = 9"), std::string::npos) << row.error;
  EXPECT_TRUE(row.trajectory.empty());
}

// Each point used to parse the config text again; the text is parsed when the input is made.
TEST(RunPoint, ReadsEveryPointFromTheDocumentParsedOnce) {
  const PluginRegistry& registry =
      testing::RegistryOf(std::string(LADDER_FIXTURE_ROOT) + "/plugins");
  const SweepInput input{kConfig, "c.toml", {}, SweepPlan::Parse(kConfig, "c.toml")};
  const uint64_t before = ConfigDocument::TextParses();
  for (uint64_t i = 0; i < input.plan.size(); ++i) {
    EXPECT_EQ(RunPoint(input, i, registry).status, "reached");
  }
  EXPECT_EQ(ConfigDocument::TextParses(), before);
}

}  // namespace
}  // namespace ladder
