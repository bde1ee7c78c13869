// pacer through its built library and the real C ABI (docs/capabilities.md): alone on random
// states of robots of different speeds, and driven through the ideal_spring world's scene
// functions.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "instance.h"
#include "plugin_harness.h"
#include "scene_model.h"
#include "simulation.h"

namespace ladder {
namespace {

using testing::ControllerUnderTest;
using testing::Observe;

TEST(PacerController, DeclaresItsLeadAndRobotsOfDifferentCapabilities) {
  ControllerUnderTest c(LADDER_PLUGIN_FILE);
  EXPECT_EQ(c.info().name(), "pacer");
  ASSERT_NE(c.info().FindParam("lead"), nullptr);
  EXPECT_EQ(c.info().FindParam("lead")->default_value, 1.25);
  EXPECT_EQ(c.info().SceneSupport(), LADDER_SCENE_UNEQUAL_ROBOTS);
}

// The robot with the longer time to goal paces: straight for its goal at its own speed.
TEST(PacerController, TheRobotWithTheLongerTimeToGoalPacesStraightAtItsSpeed) {
  ControllerUnderTest c(LADDER_PLUGIN_FILE);
  // self 300 from its goal, other 223.6 from its; the ladder turns a quarter.
  const ladder_observation self = Observe({0, 0}, {0, 100}, {300, 0}, {200, 0});
  const ladder_observation other = Observe({0, 100}, {0, 0}, {200, 0}, {300, 0});
  // At equal speeds self paces; with self at 2 and other at 0.5 the other does (447 > 150).
  const Vec2 paced = c.ComputeScene(self, 1.0, 1.0);
  EXPECT_NEAR(paced.x(), 1.0, 1e-15);
  EXPECT_EQ(paced.y(), 0.0);
  const Vec2 to_goal = Vec2(200, 0) - Vec2(0, 100);
  const Vec2 slow = c.ComputeScene(other, 0.5, 2.0);
  EXPECT_NEAR(slow.norm(), 0.5, 1e-12);
  EXPECT_NEAR(slow.normalized().dot(to_goal.normalized()), 1.0, 1e-12);
}

// From both robots' views of the same state: neither exceeds its own speed, and the two commands
// move the ladder rigidly (their difference is perpendicular to it) away from the goals.
TEST(PacerController, EachRobotWithinItsSpeedAndTheLadderMovedRigidly) {
  ControllerUnderTest c(LADDER_PLUGIN_FILE);
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(0.25, 4.0);
  int rigid = 0;
  for (const ladder_observation& o : testing::RandomPairStates(31, 2000)) {
    const double v_self = u(rng), v_other = u(rng);
    const auto [a, b, away] = c.ComputeBothScene(o, v_self, v_other);
    EXPECT_LE(a.norm(), v_self * (1 + 1e-12));
    EXPECT_LE(b.norm(), v_other * (1 + 1e-12));
    if (away) {
      const Vec2 ladder = ToVec2(o.other_position) - ToVec2(o.self_position);
      EXPECT_NEAR((b - a).dot(ladder) / ladder.norm(), 0.0, 1e-9 * (v_self + v_other));
      ++rigid;
    }
    // At equal speeds the paper's entry point and the scene's agree bit for bit.
    const Vec2 paper = c.Compute(o), scene = c.ComputeScene(o, o.max_speed, o.max_speed);
    ASSERT_EQ(paper.x(), scene.x());
    ASSERT_EQ(paper.y(), scene.y());
  }
  EXPECT_GT(rigid, 500);
}

// Driven through ideal_spring's scene functions: the paper's family with B at a quarter, half,
// equal, twice and four times A's speed arrives, within 1.6 times the lower bound
// max(|AA'| / v_A, |BB'| / v_B) plus the time of half a turn at the slower speed.
TEST(PacerRun, ReachesTheGoalForRobotsOfDifferentSpeeds) {
  const PluginInfo world = LoadPluginLibrary(LADDER_WORLD_FILE);
  const PluginInfo controller = LoadPluginLibrary(LADDER_PLUGIN_FILE);
  for (double ratio : {0.25, 0.5, 1.0, 2.0, 4.0}) {
    for (double L : {200.0, 800.0}) {
      for (double alpha : {1.0, 10.0, 45.0, 90.0}) {
        Scene scene = SceneOfInstance(PaperFamilyInstance(L, alpha, 100, 10, 1, 1));
        scene.robots[1].max_speed = ratio;
        const RunMetrics m = SimulateScene(world, testing::ParamVector(world, {}), controller,
                                           testing::ParamVector(controller, {}), scene,
                                           SimulationOptions{0.5, 50000});
        ASSERT_EQ(m.status, RunStatus::kReached) << ratio << " " << L << " " << alpha << m.error;
        const double bound = std::max((scene.goal[0] - scene.start[0]).norm(),
                                      (scene.goal[1] - scene.start[1]).norm() / ratio);
        const double turn = 3.14159 * 50 / std::min(1.0, ratio);
        EXPECT_LE(static_cast<double>(m.steps), 1.6 * bound + turn)
            << ratio << " " << L << " " << alpha;
        EXPECT_LT(m.max_sigma, 20.0) << ratio << " " << L << " " << alpha;
      }
    }
  }
}

}  // namespace
}  // namespace ladder
