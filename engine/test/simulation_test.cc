#include "simulation.h"

#include <gtest/gtest.h>

#include <cmath>

#include "instance.h"
#include "plugin_harness.h"

namespace ladder {
namespace {

class SimulationTest : public ::testing::Test {
 protected:
  RunMetrics Run(const std::string& controller, const Instance& instance,
                 SimulationOptions options = {},
                 std::vector<TrajectorySample>* trajectory = nullptr) {
    const PluginInfo& w = registry().Require(LADDER_KIND_WORLD, "kinematic");
    const PluginInfo& c = registry().Require(LADDER_KIND_CONTROLLER, controller);
    return Simulate(w, testing::ParamVector(w), c, testing::ParamVector(c), instance, options,
                    trajectory);
  }
  static const PluginRegistry& registry() {
    return testing::RegistryOf(std::string(LADDER_FIXTURE_ROOT) + "/plugins");
  }
};

// Translation by (L, 0) at speed 1: the run ends at the first step within the tolerance,
// N = ceil(L - tolerance), here 250 steps with 0.3 left.
TEST_F(SimulationTest, StraightTranslationTakesTheDistanceInSteps) {
  const Instance i{{0, 100}, {0, 0}, {250.3, 100}, {250.3, 0}, 100, 10, 1, 1};
  const RunMetrics m = Run("go_to_goal", i);
  EXPECT_EQ(m.status, RunStatus::kReached);
  EXPECT_TRUE(m.reached);
  EXPECT_EQ(m.steps, 250);
  EXPECT_NEAR(m.path_length_a, 250.0, 1e-9);
  EXPECT_NEAR(m.final_error_a, 0.3, 1e-9);
  EXPECT_EQ(m.max_sigma, 0.0);
  EXPECT_TRUE(m.error.empty());
}

TEST_F(SimulationTest, StartAtGoalTakesZeroSteps) {
  const Instance i{{0, 100}, {0, 0}, {0, 100}, {0, 0}, 100, 10, 1, 1};
  EXPECT_EQ(Run("go_to_goal", i).steps, 0);
}

TEST_F(SimulationTest, MaxStepsGivesTimeout) {
  const Instance i{{0, 100}, {0, 0}, {500, 100}, {500, 0}, 100, 10, 1, 1};
  const RunMetrics m = Run("go_to_goal", i, {0.5, 100});
  EXPECT_EQ(m.status, RunStatus::kTimeout);
  EXPECT_FALSE(m.reached);
  EXPECT_EQ(m.steps, 100);
  EXPECT_NEAR(m.final_error_b, 400.0, 1e-9);
}

TEST_F(SimulationTest, TrajectoryHasOneSamplePerVisitedState) {
  const Instance i{{0, 100}, {0, 0}, {10, 100}, {10, 0}, 100, 10, 1, 1};
  std::vector<TrajectorySample> trajectory;
  const RunMetrics m = Run("go_to_goal", i, {}, &trajectory);
  ASSERT_EQ(static_cast<int64_t>(trajectory.size()), m.steps + 1);
  EXPECT_EQ(trajectory.front().a, Vec2(0, 100));
  EXPECT_NEAR((trajectory.back().b - Vec2(10, 0)).norm(), 0, 0.5);
}

TEST_F(SimulationTest, ThrowingControllerEndsTheRunWithItsMessage) {
  const Instance i{{0, 100}, {0, 0}, {50, 100}, {50, 0}, 100, 10, 1, 1};
  const RunMetrics m = Run("throws_in_compute", i);
  EXPECT_EQ(m.status, RunStatus::kError);
  EXPECT_NE(m.error.find("compute failed on purpose"), std::string::npos) << m.error;
  EXPECT_NE(m.error.find("robot A"), std::string::npos) << m.error;
  EXPECT_NE(m.error.find("step 3"), std::string::npos) << m.error;
  // The states visited before the fault are still summarised.
  EXPECT_EQ(m.steps, 3);
  EXPECT_NEAR(m.path_length_a, 3.0, 1e-12);
  EXPECT_NEAR(m.final_error_a, 47.0, 1e-12);
}

TEST_F(SimulationTest, NonFiniteVelocityEndsTheRunWithAnError) {
  const Instance i{{0, 100}, {0, 0}, {50, 100}, {50, 0}, 100, 10, 1, 1};
  const RunMetrics m = Run("nan_velocity", i);
  EXPECT_EQ(m.status, RunStatus::kError);
  EXPECT_NE(m.error.find("non-finite velocity (nan, 0)"), std::string::npos) << m.error;
}

TEST_F(SimulationTest, ControllerThatCannotBeCreatedIsAnErrorRun) {
  const Instance i{{0, 100}, {0, 0}, {50, 100}, {50, 0}, 100, 10, 1, 1};
  const RunMetrics m = Run("throws_in_create", i);
  EXPECT_EQ(m.status, RunStatus::kError);
  EXPECT_NE(m.error.find("constructor refused on purpose"), std::string::npos) << m.error;
}

// The texts of string parameters reach the plugin's constructor unchanged, and a plugin of ABI 1.0
// (no create_with_texts) is still created through create.
TEST_F(SimulationTest, StringParametersReachThePluginAndSteerIt) {
  const Instance i{{0, 100}, {0, 0}, {50, 100}, {50, 0}, 100, 10, 1, 1};
  const PluginInfo& w = registry().Require(LADDER_KIND_WORLD, "kinematic");
  const PluginInfo& c = registry().Require(LADDER_KIND_CONTROLLER, "text_param");
  auto run = [&](const std::string& route, const std::string& label) {
    const ParamArguments args({1.0, 0.0, 0.0}, {"", route, label});
    return Simulate(w, testing::ParamVector(w), c, args, i, SimulationOptions{20, 100});
  };
  EXPECT_EQ(run("direct", "x").status, RunStatus::kReached);
  EXPECT_EQ(run("stay", "x").status, RunStatus::kTimeout);
  const RunMetrics bad = run("sideways", "a label with \"quotes\" and ünïcode");
  EXPECT_EQ(bad.status, RunStatus::kError);
  EXPECT_NE(
      bad.error.find("unknown route 'sideways' (label 'a label with \"quotes\" and ünïcode')"),
      std::string::npos)
      << bad.error;
  // Without texts the plugin sees its defaults.
  EXPECT_EQ(Simulate(w, testing::ParamVector(w), c, testing::ParamVector(c), i, {20, 100}).status,
            RunStatus::kReached);
  const PluginInfo old =
      LoadPluginLibrary(std::string(LADDER_FIXTURE_ROOT) + "/abi_1_0/abi_1_0.so");
  EXPECT_EQ(
      Simulate(w, testing::ParamVector(w), old, testing::ParamVector(old), i, {20, 100}).status,
      RunStatus::kTimeout);  // raw_table stands still
}

// A ladder so short that sigma's scale 100 / l is infinite: the spring's 0 gives NaN. Such a
// metric used to be stored with the run's status (reached); the run now ends with an error.
TEST_F(SimulationTest, ANonFiniteMetricEndsTheRunWithAnError) {
  const double l = 1e-320;
  const Instance i{{0, l}, {0, 0}, {10, l}, {10, 0}, l, 0, 1, 1};
  const RunMetrics m = Run("go_to_goal", i);
  EXPECT_EQ(m.status, RunStatus::kError);
  EXPECT_FALSE(m.reached);
  EXPECT_NE(m.error.find("the run's mean_sigma came out as nan"), std::string::npos) << m.error;
  EXPECT_TRUE(std::isnan(m.mean_sigma));
  EXPECT_TRUE(std::isfinite(m.path_length_a));
}

}  // namespace
}  // namespace ladder
