// The experiment lifecycle as an engine API (experiment.h), without the CLI: a single run is the
// one point of a sweep, a sweep's experiment starts and resumes under the refusal rules, and a
// refused resume changes nothing stored.
#include "experiment.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "cli_runner.h"
#include "config.h"
#include "error.h"
#include "plugin_harness.h"

namespace ladder {
namespace {

constexpr const char* kSingle = R"(
name = "single"
[world]
plugin = "kinematic"
[controller]
plugin = "go_to_goal"
[solver]
plugin = "lower_bound"
[instance]
L = 300
alpha_deg = 20
)";

constexpr const char* kSweep = R"(
name = "lifecycle"
[world]
plugin = "kinematic"
[controller]
plugin = "go_to_goal"
[solver]
plugin = "lower_bound"
[instance]
L = 200
alpha_deg = 10
[sweep]
"instance.alpha_deg" = { from = 10, to = 80, step = 10 }
"controller.gain" = [0.25, 1.0]
)";

const PluginRegistry& Registry() {
  return testing::RegistryOf(std::string(LADDER_FIXTURE_ROOT) + "/plugins");
}

// A new results DB in this test program's scratch folder.
std::string NewDb(const std::string& name) {
  return testing::FreshDbPath(testing::ScratchDir(::testing::TempDir(), "ladder-experiment"), name);
}

TEST(Experiment, TheFingerprintChangesWithTheTextAndWithEachOverrideAndTheirOrder) {
  const std::string a = ConfigFingerprint(kSweep, {});
  EXPECT_EQ(a.size(), 64u);
  EXPECT_EQ(a, ConfigFingerprint(kSweep, {}));
  EXPECT_NE(a, ConfigFingerprint(std::string(kSweep) + " ", {}));
  const std::string one = ConfigFingerprint(kSweep, {"instance.L=300"});
  EXPECT_NE(a, one);
  EXPECT_NE(one, ConfigFingerprint(kSweep, {"instance.L=301"}));
  EXPECT_NE(ConfigFingerprint(kSweep, {"instance.L=300", "controller.gain=2"}),
            ConfigFingerprint(kSweep, {"controller.gain=2", "instance.L=300"}));
}

TEST(Experiment, ASingleRunIsTheOnePointOfASweep) {
  const ExperimentConfig config = ParseConfig(kSingle, "single.toml", {}, Registry());
  const PointResult single = RunSingle(config);
  const SweepInput input{kSingle, "single.toml", {}, SweepPlan::Parse(kSingle, "single.toml")};
  ASSERT_EQ(input.plan.size(), 1u);
  const RunRecord point = RunPoint(input, 0, Registry());
  const RunRecord& s = single.row;
  EXPECT_EQ(s.status, "reached");
  EXPECT_EQ(s.status, point.status);
  EXPECT_EQ(s.steps, point.steps);
  EXPECT_EQ(s.reached, point.reached);
  EXPECT_EQ(s.L, point.L);
  EXPECT_EQ(s.alpha_deg, point.alpha_deg);
  EXPECT_EQ(s.beta_deg, point.beta_deg);
  ASSERT_TRUE(s.optimal_time.has_value());
  EXPECT_EQ(s.optimal_time, point.optimal_time);
  ASSERT_TRUE(s.ratio.has_value());
  EXPECT_EQ(s.ratio, point.ratio);
  EXPECT_EQ(*s.ratio, static_cast<double>(s.steps) * config.run.dt / *s.optimal_time);
  EXPECT_EQ(s.max_sigma, point.max_sigma);
  EXPECT_EQ(s.mean_sigma, point.mean_sigma);
  EXPECT_EQ(s.path_length_a, point.path_length_a);
  EXPECT_EQ(s.path_length_b, point.path_length_b);
  ASSERT_TRUE(single.reference.has_value());
  EXPECT_TRUE(single.reference->ok);
  EXPECT_LE(single.final_error_a, config.run.tolerance);
  EXPECT_LE(single.final_error_b, config.run.tolerance);
  EXPECT_TRUE(s.trajectory.empty());
  EXPECT_TRUE(s.optimal.empty());
}

TEST(Experiment, ARecordedSingleRunKeepsEveryStateAndChangesNoNumber) {
  const ExperimentConfig config = ParseConfig(kSingle, "single.toml", {}, Registry());
  const PointResult plain = RunSingle(config);
  const PointResult recorded = RunSingle(config, /*record=*/true);
  EXPECT_EQ(recorded.row.steps, plain.row.steps);
  EXPECT_EQ(recorded.row.max_sigma, plain.row.max_sigma);
  EXPECT_EQ(recorded.row.ratio, plain.row.ratio);
  ASSERT_EQ(recorded.row.trajectory.size(), static_cast<size_t>(recorded.row.steps) + 1);
  EXPECT_EQ(recorded.row.trajectory.front().t, 0.0);
  EXPECT_EQ(recorded.row.trajectory.back().t, static_cast<double>(recorded.row.steps));
}

TEST(Experiment, ProgressReachesTheCallerInIncreasingCountsAndCanStopTheSweep) {
  const SweepInput input{kSweep, "lifecycle.toml", {}, SweepPlan::Parse(kSweep, "l.toml")};
  ExperimentOptions options;
  options.db = NewDb("progress.db");
  std::vector<std::pair<uint64_t, uint64_t>> calls;
  options.on_progress = [&](uint64_t done, uint64_t planned) {
    calls.emplace_back(done, planned);
    return true;
  };
  Experiment e(input, Registry(), options);
  const SweepSummary s = e.Run();
  EXPECT_FALSE(s.interrupted);
  EXPECT_FALSE(s.cancelled);
  ASSERT_FALSE(calls.empty());
  for (size_t i = 0; i < calls.size(); ++i) {
    EXPECT_EQ(calls[i].second, input.plan.size());
    if (i > 0) {
      EXPECT_GT(calls[i].first, calls[i - 1].first);
    }
  }
  EXPECT_EQ(calls.back().first, input.plan.size());

  // A sweep of many points, stopped by the first answer: what finished is stored, no more.
  const std::string many =
      std::string(kSweep) + "\"instance.L\" = { from = 200, to = 2000, step = 5 }\n";
  const SweepInput big{many, "many.toml", {}, SweepPlan::Parse(many, "many.toml")};
  options.db = NewDb("stopped.db");
  options.threads = 1;
  options.on_progress = [](uint64_t, uint64_t) { return false; };
  Experiment stopped(big, Registry(), options);
  const SweepSummary t = stopped.Run();
  ASSERT_LT(t.points, t.planned) << "the sweep ended before the first call";
  EXPECT_TRUE(t.cancelled);
  EXPECT_TRUE(t.interrupted);
  EXPECT_EQ(stopped.status(), "interrupted");
}

TEST(Experiment, ASingleRunOfAnInstanceItCannotBuildNamesTheInstanceTable) {
  const ExperimentConfig config =
      ParseConfig(kSingle, "single.toml", {"instance.L=1e9"}, Registry());
  try {
    RunSingle(config);
    FAIL() << "L beyond a million ladder lengths must be refused";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(config.instance_location + ": ", 0), 0u) << e.what();
  }
}

TEST(Experiment, StartsRunsAndResumesStoringEachPointOnce) {
  const SweepInput input{kSweep, "lifecycle.toml", {}, SweepPlan::Parse(kSweep, "l.toml")};
  ExperimentOptions options;
  options.db = NewDb("starts.db");
  options.threads = 2;
  int64_t id = 0;
  {
    Experiment e(input, Registry(), options);
    EXPECT_EQ(e.db(), options.db);
    EXPECT_EQ(e.threads(), 2);
    EXPECT_EQ(e.already_stored(), 0u);
    EXPECT_EQ(e.status(), "running");
    const SweepSummary s = e.Run();
    EXPECT_EQ(s.points, input.plan.size());
    EXPECT_EQ(e.status(), "done");
    EXPECT_THROW(e.Run(), std::logic_error);
    id = e.id();
  }
  options.resume = true;
  Experiment again(input, Registry(), options);
  EXPECT_EQ(again.id(), id);
  EXPECT_EQ(again.already_stored(), input.plan.size());
  EXPECT_EQ(again.Run().points, 0u);
  EXPECT_EQ(again.status(), "done");
}

TEST(Experiment, ARefusedResumeSaysWhyAndChangesNothingStored) {
  const SweepPlan plan = SweepPlan::Parse(kSweep, "l.toml");
  ExperimentOptions options;
  options.db = NewDb("refused.db");
  options.threads = 1;
  options.shard_count = 2;
  {
    const SweepInput input{kSweep, "lifecycle.toml", {}, plan};
    Experiment(input, Registry(), options).Run();
  }
  const std::string before = testing::ReadWholeFile(options.db);
  options.resume = true;
  auto refusal = [&](const std::vector<std::string>& overrides, const ExperimentOptions& o) {
    const SweepInput input{kSweep, "lifecycle.toml", overrides, plan};
    try {
      Experiment e(input, Registry(), o);
      return std::string("not refused");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
  };
  EXPECT_NE(refusal({"instance.L=300"}, options).find("differ from those experiment 1"),
            std::string::npos);
  ExperimentOptions other_shard = options;
  other_shard.shard_index = 1;
  EXPECT_NE(refusal({}, other_shard).find("resume it with --shard 0/2"), std::string::npos);
  ExperimentOptions missing = options;
  missing.db = NewDb("missing.db");
  EXPECT_NE(refusal({}, missing).find("there is no results DB"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(missing.db));
  EXPECT_EQ(testing::ReadWholeFile(options.db), before);
  // And the right shard still resumes.
  EXPECT_EQ(refusal({}, options), "not refused");
}

TEST(Experiment, WarningsAboutThePluginsReachTheCallerEvenWhenTheResumeIsRefused) {
  // The shadow folder holds a second go_to_goal: a warning names every copy.
  PluginRegistry registry;
  registry.Scan({std::string(LADDER_FIXTURE_ROOT) + "/plugins",
                 std::string(LADDER_FIXTURE_ROOT) + "/shadow"});
  const SweepPlan plan = SweepPlan::Parse(kSweep, "l.toml");
  ExperimentOptions options;
  options.db = NewDb("warnings.db");
  std::vector<std::string> warnings;
  options.warn = [&](const std::string& w) { warnings.push_back(w); };
  {
    const SweepInput input{kSweep, "lifecycle.toml", {}, plan};
    Experiment(input, registry, options).Run();
  }
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("go_to_goal"), std::string::npos) << warnings[0];
  // A refused resume still says it: the copy that won may be why the resume is refused.
  warnings.clear();
  options.resume = true;
  const SweepInput changed{kSweep, "lifecycle.toml", {"instance.L=300"}, plan};
  EXPECT_THROW(Experiment(changed, registry, options), InputError);
  EXPECT_EQ(warnings.size(), 1u);
}

constexpr const char* kExclusive = R"(
name = "exclusive"
[world]
plugin = "exclusive"
[controller]
plugin = "go_to_goal"
[instance]
L = 200
alpha_deg = 10
[sweep]
"instance.alpha_deg" = [10, 20, 30, 40, 50, 60, 70, 80]
)";

// The sweep runner, not the plugin, keeps two runs off one resource (ABI 1.3): the fixture world
// fails any run that finds its resource held, so a wrong schedule shows as error rows.
TEST(Experiment, PointsNamingACommonExclusiveResourceNeverRunAtOnce) {
  PluginRegistry registry;
  registry.Scan({std::string(LADDER_FIXTURE_ROOT) + "/plugins",
                 std::string(LADDER_FIXTURE_ROOT) + "/exclusive"});
  int sweeps = 0;
  auto sweep = [&](const std::string& config, const std::vector<std::string>& overrides) {
    const SweepInput input{config, "exclusive.toml", overrides, SweepPlan::Parse(config, "x")};
    ExperimentOptions options;
    options.db = NewDb("exclusive-" + std::to_string(++sweeps) + ".db");
    options.threads = 4;
    return Experiment(input, registry, options).Run();
  };
  // One resource for all: one run at a time, every run reaches its goal.
  const SweepSummary one = sweep(kExclusive, {});
  EXPECT_EQ(one.points, 8u);
  EXPECT_EQ(one.reached, 8u);
  EXPECT_EQ(one.error, 0u);
  // Two resources, alternating: still never two runs on one.
  const SweepSummary two =
      sweep(std::string(kExclusive) + R"("world.resource" = ["r0", "r1"])" + "\n", {});
  EXPECT_EQ(two.points, 16u);
  EXPECT_EQ(two.reached, 16u);
  // The check is live: undeclared, four threads at once meet on the resource.
  const SweepSummary undeclared = sweep(kExclusive, {"world.declare=false", "world.hold_ms=200"});
  EXPECT_EQ(undeclared.points, 8u);
  EXPECT_GT(undeclared.error, 0u);
}

}  // namespace
}  // namespace ladder
