// ALG1 through its built library and the real C ABI (docs/model.md section 4).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "plugin_harness.h"

namespace ladder {
namespace {

using testing::ControllerUnderTest;
using testing::Observe;

TEST(Alg1Controller, DeclaresSWithThePaperDefault) {
  ControllerUnderTest c(LADDER_PLUGIN_FILE);
  EXPECT_EQ(c.info().name(), "alg1");
  ASSERT_EQ(c.info().table->param_count, 1u);
  EXPECT_EQ(std::string(c.info().table->params[0].name), "s");
  EXPECT_EQ(c.info().table->params[0].default_value, 3.0);
  EXPECT_EQ(c.info().table->params[0].min_value, 0.0);
}

TEST(Alg1Controller, RobotFartherFromItsGoalMovesAtFullSpeedTowardsIt) {
  ControllerUnderTest c(LADDER_PLUGIN_FILE);
  // self: 300 from goal along (3,4)/5; other: 100 from goal.
  const Vec2 v = c.Compute(Observe({0, 0}, {100, 0}, {180, 240}, {200, 0}));
  EXPECT_NEAR(v.norm(), 1.0, 1e-15);
  EXPECT_NEAR(v.x(), 0.6, 1e-15);
  EXPECT_NEAR(v.y(), 0.8, 1e-15);
}

TEST(Alg1Controller, RobotNearerItsGoalSlowsByTheDistanceRatioToThePowerS) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (double s : {0.0, 0.5, 1.0, 3.0, 4.0}) {
    ControllerUnderTest c(LADDER_PLUGIN_FILE, {{"s", s}});
    for (int k = 0; k < 50; ++k) {
      const double d_other = 50 + 500 * u(rng);
      const double d_self = d_other * (0.01 + 0.98 * u(rng));  // nearer, > 1 step from goal
      const double v = 0.5 + u(rng);
      const Vec2 out =
          c.Compute(Observe({0, 0}, {0, 100}, {d_self, 0}, {0, 100 + d_other}, 100, v, 1.0));
      const double expected = std::min(v * std::pow(d_self / d_other, s), d_self);
      EXPECT_NEAR(out.norm(), expected, 1e-12 * v) << "s=" << s;
      EXPECT_NEAR(out.y(), 0.0, 1e-15);
      EXPECT_GT(out.x(), 0.0);
    }
  }
}

TEST(Alg1Controller, EqualDistancesGiveBothFullSpeedAndAtGoalGivesZero) {
  ControllerUnderTest c(LADDER_PLUGIN_FILE);
  EXPECT_NEAR(c.Compute(Observe({0, 0}, {0, 100}, {50, 0}, {50, 100})).norm(), 1.0, 1e-15);
  const Vec2 zero = c.Compute(Observe({7, 7}, {0, 100}, {7, 7}, {50, 100}));
  EXPECT_EQ(zero, Vec2::Zero());
}

TEST(Alg1Controller, ArrivalRuleNeverCommandsAStepPastTheGoal) {
  ControllerUnderTest c(LADDER_PLUGIN_FILE);
  // 0.3 from the goal, farther than the partner: full speed would overshoot.
  Vec2 out = c.Compute(Observe({0, 0}, {0, 100}, {0.3, 0}, {0.1, 100}));
  EXPECT_NEAR(out.norm(), 0.3, 1e-15);
  // With dt = 2, the step out * dt must be 0.3.
  out = c.Compute(Observe({0, 0}, {0, 100}, {0.3, 0}, {0.1, 100}, 100, 1.0, 2.0));
  EXPECT_NEAR(out.norm() * 2.0, 0.3, 1e-15);
}

TEST(Alg1Controller, OutputRotatesAndTranslatesWithTheObservation) {
  ControllerUnderTest c(LADDER_PLUGIN_FILE);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-300.0, 300.0);
  for (int k = 0; k < 100; ++k) {
    const Vec2 p(u(rng), u(rng)), q(u(rng), u(rng)), g(u(rng), u(rng)), h(u(rng), u(rng));
    const double th = u(rng) / 50;
    const Eigen::Matrix2d R{{std::cos(th), -std::sin(th)}, {std::sin(th), std::cos(th)}};
    const Vec2 t(u(rng), u(rng));
    const Vec2 a = c.Compute(Observe(p, q, g, h));
    const Vec2 b = c.Compute(Observe(R * p + t, R * q + t, R * g + t, R * h + t));
    EXPECT_NEAR((R * a - b).norm(), 0.0, 1e-9);
  }
}

// Through the scene function (two robots of any speeds, docs/capabilities.md) at equal speeds,
// ALG1 is the paper's law bit for bit.
TEST(Alg1Controller, TheSceneFunctionAtEqualSpeedsIsThePapersLawBitForBit) {
  ControllerUnderTest c(LADDER_PLUGIN_FILE);
  for (const ladder_observation& o : testing::RandomPairStates(21, 2000)) {
    const Vec2 paper = c.Compute(o), scene = c.ComputeScene(o, o.max_speed, o.max_speed);
    ASSERT_EQ(paper.x(), scene.x());
    ASSERT_EQ(paper.y(), scene.y());
  }
}

// At different speeds a robot compares times to goal, d / v: the one that would arrive first
// slows by (t_self / t_other)^s; the other moves at its own full speed.
TEST(Alg1Controller, RobotsOfDifferentSpeedsCompareTimesToGoal) {
  ControllerUnderTest c(LADDER_PLUGIN_FILE);
  // self 300 from its goal, other 200 from its.
  const ladder_observation self = Observe({0, 0}, {0, 100}, {300, 0}, {200, 100});
  const ladder_observation other = Observe({0, 100}, {0, 0}, {200, 100}, {300, 0});
  // Self at speed 2 (time 150) before other at 1 (time 200): self slows by 0.75^3.
  const Vec2 fast = c.ComputeScene(self, 2.0, 1.0);
  EXPECT_NEAR(fast.x(), 2.0 * 0.75 * 0.75 * 0.75, 1e-14);
  EXPECT_EQ(fast.y(), 0.0);
  EXPECT_NEAR(c.ComputeScene(other, 1.0, 2.0).norm(), 1.0, 1e-15);
  // Self at speed 1 (time 300) after other at 2 (time 100): self at full speed, other slows.
  EXPECT_NEAR(c.ComputeScene(self, 1.0, 2.0).norm(), 1.0, 1e-15);
  EXPECT_NEAR(c.ComputeScene(other, 2.0, 1.0).norm(), 2.0 * std::pow(100.0 / 300.0, 3), 1e-14);
}

}  // namespace
}  // namespace ladder

#include "alg1_law.h"

namespace ladder {
namespace {

// The integer fast path (s <= 16) is the same function as std::pow to within rounding (each
// squaring at most doubles the relative error), and other exponents go through std::pow itself.
TEST(Alg1SlowDown, AgreesWithStdPowToRounding) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(1e-6, 1.0);
  for (double s : {0.0, 1.0, 2.0, 3.0, 4.0, 7.0, 16.0, 17.0, 0.5, 2.75}) {
    const alg1::SlowDown slow_down(s);
    for (int k = 0; k < 1000; ++k) {
      const double x = u(rng);
      const double expected = std::pow(x, s);
      EXPECT_NEAR(slow_down(x), expected,
                  (2 * s + 2) * std::numeric_limits<double>::epsilon() * expected)
          << "s=" << s << " x=" << x;
    }
  }
  EXPECT_EQ(alg1::SlowDown(0.0)(0.0), 1.0);  // x^0 = 1, as std::pow
  EXPECT_EQ(alg1::SlowDown(3.0)(0.0), 0.0);
}

}  // namespace
}  // namespace ladder

namespace ladder {
namespace {

// Random robots for the n-robot law: positions in a box, goals within 800, speeds 0.5 to 2
// (all equal when `equal`).
struct Robots {
  std::vector<Vec2> position, goal;
  std::vector<double> speed;
};
Robots RandomRobots(std::mt19937& rng, size_t n, bool equal) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Robots r;
  const double v = 0.5 + 1.5 * u(rng);
  for (size_t i = 0; i < n; ++i) {
    r.position.emplace_back(400 * u(rng) - 200, 400 * u(rng) - 200);
    r.goal.emplace_back(r.position.back() + Vec2(1600 * u(rng) - 800, 1600 * u(rng) - 800));
    r.speed.push_back(equal ? v : 0.5 + 1.5 * u(rng));
  }
  return r;
}

// Two robots through the scene function are the two-robot law (Velocity against the partner,
// then the arrival rule) bit for bit, at any speeds: the n-robot law changes no pair's command.
TEST(Alg1Controller, TwoRobotsOfTheSceneFunctionAreThePairLawBitForBit) {
  ControllerUnderTest c(LADDER_PLUGIN_FILE);
  const alg1::SlowDown slow_down(3.0);
  std::mt19937 rng(31);
  for (int k = 0; k < 2000; ++k) {
    const Robots r = RandomRobots(rng, 2, k % 2 == 0);
    for (size_t self = 0; self < 2; ++self) {
      const size_t other = 1 - self;
      const Vec2 to_goal = r.goal[self] - r.position[self];
      double speed = 0.0;
      const Vec2 pair = alg1::ApplyArrivalRule(
          alg1::Velocity(to_goal, to_goal.norm(), (r.goal[other] - r.position[other]).norm(),
                         r.speed[self], r.speed[other], slow_down, &speed),
          to_goal.norm(), 1.0);
      const Vec2 scene = c.ComputeSceneOf(self, r.position, r.goal, r.speed, 100, 1.0);
      ASSERT_EQ(scene.x(), pair.x());
      ASSERT_EQ(scene.y(), pair.y());
    }
  }
}

// n robots (docs/model.md section 12): the robot with the longest time to goal, d / v, moves at
// its full speed; every other slows by its time over that longest time, to the power s; each
// heads straight for its own goal.
TEST(Alg1Controller, AmongNRobotsTheLaggingOneMovesAtFullSpeedAndTheOthersSlow) {
  for (double s : {0.0, 1.0, 3.0}) {
    ControllerUnderTest c(LADDER_PLUGIN_FILE, {{"s", s}});
    std::mt19937 rng(32);
    for (size_t n = 3; n <= 8; ++n) {
      for (int k = 0; k < 20; ++k) {
        const Robots r = RandomRobots(rng, n, k % 2 == 0);
        double longest = 0.0;
        for (size_t j = 0; j < n; ++j) {
          longest = std::max(longest, (r.goal[j] - r.position[j]).norm() / r.speed[j]);
        }
        for (size_t i = 0; i < n; ++i) {
          const Vec2 to_goal = r.goal[i] - r.position[i];
          const double t = to_goal.norm() / r.speed[i];
          double others = 0.0;
          for (size_t j = 0; j < n; ++j) {
            if (j != i) others = std::max(others, (r.goal[j] - r.position[j]).norm() / r.speed[j]);
          }
          const double expected = t >= others ? r.speed[i] : r.speed[i] * std::pow(t / others, s);
          const Vec2 out = c.ComputeSceneOf(i, r.position, r.goal, r.speed, 100, 1.0);
          EXPECT_NEAR(out.norm(), expected, 1e-12 * r.speed[i]) << "n " << n << " robot " << i;
          EXPECT_NEAR(out.normalized().dot(to_goal.normalized()), 1.0, 1e-12);
          if (t == longest) {
            EXPECT_NEAR(out.norm(), r.speed[i], 1e-15 * r.speed[i]);
          }
        }
      }
    }
  }
}

// Relabelling the robots relabels their commands, bit for bit: a robot's command depends on the
// others only through the longest of their times.
TEST(Alg1Controller, RelabellingNRobotsRelabelsTheirCommandsBitForBit) {
  ControllerUnderTest c(LADDER_PLUGIN_FILE);
  std::mt19937 rng(33);
  for (size_t n = 3; n <= 8; ++n) {
    const Robots r = RandomRobots(rng, n, false);
    for (size_t shift = 1; shift < n; ++shift) {
      Robots moved = r;
      for (size_t i = 0; i < n; ++i) {
        moved.position[(i + shift) % n] = r.position[i];
        moved.goal[(i + shift) % n] = r.goal[i];
        moved.speed[(i + shift) % n] = r.speed[i];
      }
      for (size_t i = 0; i < n; ++i) {
        const Vec2 a = c.ComputeSceneOf(i, r.position, r.goal, r.speed, 100, 1.0);
        const Vec2 b =
            c.ComputeSceneOf((i + shift) % n, moved.position, moved.goal, moved.speed, 100, 1.0);
        ASSERT_EQ(a.x(), b.x());
        ASSERT_EQ(a.y(), b.y());
      }
    }
  }
}

}  // namespace
}  // namespace ladder
