// ALG2 through its built library and the real C ABI (docs/model.md section 5).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "plugin_harness.h"

namespace ladder {
namespace {

using testing::ControllerUnderTest;
using testing::Observe;

// docs/model.md section 5 written out independently, for robot A = self and B = other.
Vec2 ModelAlg2(const Vec2& pa, const Vec2& pb, const Vec2& ga, const Vec2& gb, double s, double c,
               double v, double dt) {
  auto alg1 = [&](const Vec2& p, const Vec2& g, const Vec2& q, const Vec2& h) -> Vec2 {
    const double d = (g - p).norm(), dq = (h - q).norm();
    if (d == 0) return Vec2::Zero();
    const double speed = d >= dq ? v : v * std::pow(d / dq, s);
    return speed * (g - p) / d;
  };
  const Vec2 va = alg1(pa, ga, pb, gb), vb = alg1(pb, gb, pa, ga);
  const Vec2 goal = ga - gb, now = pa - pb;
  double delta = std::atan2(goal.y(), goal.x()) - std::atan2(now.y(), now.x());
  while (delta > std::numbers::pi) delta -= 2 * std::numbers::pi;
  while (delta <= -std::numbers::pi) delta += 2 * std::numbers::pi;
  const Vec2 n = Vec2(-now.y(), now.x()) / now.norm();
  const Vec2 ra = c * delta * n, rb = -c * delta * n;
  const double a = std::max((va + ra).norm(), (vb + rb).norm());
  Vec2 out = a == 0 ? Vec2::Zero() : Vec2(v * (va + ra) / a);
  const double d = (ga - pa).norm();
  if (out.norm() * dt > d) out *= d / (dt * out.norm());
  return out;
}

TEST(Alg2Controller, DeclaresSAndCWithThePaperDefaults) {
  ControllerUnderTest c(LADDER_PLUGIN_FILE);
  EXPECT_EQ(c.info().name(), "alg2");
  ASSERT_EQ(c.info().table->param_count, 2u);
  EXPECT_EQ(c.info().table->params[0].default_value, 3.0);
  EXPECT_EQ(std::string(c.info().table->params[1].name), "c");
  EXPECT_EQ(c.info().table->params[1].default_value, 0.5);
}

TEST(Alg2Controller, MatchesTheModelFormulaForBothRobots) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-400.0, 400.0), unit(0.0, 1.0);
  for (double c_gain : {0.1, 0.5, 1.0, 4.0}) {
    ControllerUnderTest c(LADDER_PLUGIN_FILE, {{"c", c_gain}, {"s", 2.0}});
    for (int k = 0; k < 200; ++k) {
      const double th = 2 * std::numbers::pi * unit(rng), tg = 2 * std::numbers::pi * unit(rng);
      const Vec2 pb(u(rng), u(rng)), gb(u(rng), u(rng));
      const Vec2 pa = pb + 100 * Vec2(std::cos(th), std::sin(th));
      const Vec2 ga = gb + 100 * Vec2(std::cos(tg), std::sin(tg));
      const double v = 0.5 + unit(rng);
      const Vec2 out_a = c.Compute(Observe(pa, pb, ga, gb, 100, v, 1.0));
      const Vec2 out_b = c.Compute(Observe(pb, pa, gb, ga, 100, v, 1.0));
      EXPECT_NEAR((out_a - ModelAlg2(pa, pb, ga, gb, 2.0, c_gain, v, 1.0)).norm(), 0, 1e-9);
      EXPECT_NEAR((out_b - ModelAlg2(pb, pa, gb, ga, 2.0, c_gain, v, 1.0)).norm(), 0, 1e-9);
      // The faster robot moves at exactly v unless the arrival rule shortened its step.
      const double da = (ga - pa).norm(), db = (gb - pb).norm();
      if (da > v && db > v) {
        EXPECT_NEAR(std::max(out_a.norm(), out_b.norm()), v, 1e-12);
      }
    }
  }
}

TEST(Alg2Controller, RotationTermTurnsTheLadderTowardsItsGoalOrientation) {
  ControllerUnderTest c(LADDER_PLUGIN_FILE, {{"c", 1.0}});
  // Ladder along +x (A at +x of B); goal ladder turned +90 deg; both goals far along +x.
  const Vec2 pa(100, 0), pb(0, 0), ga(1000, 100), gb(1000, 0);
  const Vec2 out_a = c.Compute(Observe(pa, pb, ga, gb));
  const Vec2 out_b = c.Compute(Observe(pb, pa, gb, ga));
  // Counterclockwise turn: A moves up relative to B.
  EXPECT_GT(out_a.y() - out_b.y(), 0.5);
}

TEST(Alg2Controller, HalfTurnIsWrappedToPlusPi) {
  ControllerUnderTest c(LADDER_PLUGIN_FILE, {{"c", 1.0}});
  const Vec2 pa(100, 0), pb(0, 0), ga(-1000, 0), gb(-900, 0);  // goal ladder reversed
  const Vec2 out = c.Compute(Observe(pa, pb, ga, gb));
  EXPECT_NEAR((out - ModelAlg2(pa, pb, ga, gb, 3.0, 1.0, 1.0, 1.0)).norm(), 0, 1e-12);
  EXPECT_GT(out.y(), 0.0);  // +pi: counterclockwise
}

TEST(Alg2Controller, WithCZeroIsBitForBitAlg1) {
  ControllerUnderTest alg2(LADDER_PLUGIN_FILE, {{"c", 0.0}, {"s", 2.5}});
  ControllerUnderTest alg1(LADDER_ALG1_FILE, {{"s", 2.5}});
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-500.0, 500.0);
  for (int k = 0; k < 2000; ++k) {
    const Vec2 p(u(rng), u(rng)), q(u(rng), u(rng)), g(u(rng), u(rng)), h(u(rng), u(rng));
    const double v = 0.1 + std::abs(u(rng)) / 100;
    const auto o = Observe(p, q, k % 10 == 0 ? p + Vec2(0.2, 0) : g, h, 100, v, 1.0);
    const Vec2 a = alg2.Compute(o), b = alg1.Compute(o);
    EXPECT_EQ(a.x(), b.x());
    EXPECT_EQ(a.y(), b.y());
  }
}

// Through the scene function (two robots of any speeds, docs/capabilities.md) at equal speeds,
// ALG2 is the paper's law bit for bit, for every c.
TEST(Alg2Controller, TheSceneFunctionAtEqualSpeedsIsThePapersLawBitForBit) {
  for (double c_gain : {0.0, 0.5, 3.0}) {
    ControllerUnderTest c(LADDER_PLUGIN_FILE, {{"c", c_gain}});
    for (const ladder_observation& o : testing::RandomPairStates(22, 1000)) {
      const Vec2 paper = c.Compute(o), scene = c.ComputeScene(o, o.max_speed, o.max_speed);
      ASSERT_EQ(paper.x(), scene.x());
      ASSERT_EQ(paper.y(), scene.y());
    }
  }
}

// At different speeds neither robot exceeds its own speed, and the one nearest its limit moves
// at its full speed (both computed from their own views of the same state).
TEST(Alg2Controller, RobotsOfDifferentSpeedsEachStayWithinTheirOwnSpeed) {
  ControllerUnderTest c(LADDER_PLUGIN_FILE, {{"c", 0.5}});
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.25, 4.0);
  int checked = 0;
  for (const ladder_observation& o : testing::RandomPairStates(23, 1000)) {
    const double v_self = u(rng), v_other = u(rng);
    const auto [a, b, away] = c.ComputeBothScene(o, v_self, v_other);
    EXPECT_LE(a.norm(), v_self * (1 + 1e-12));
    EXPECT_LE(b.norm(), v_other * (1 + 1e-12));
    // Away from the goals (no arrival rule), the more constrained robot is at its limit.
    if (away) {
      EXPECT_NEAR(std::max(a.norm() / v_self, b.norm() / v_other), 1.0, 1e-12);
      ++checked;
    }
  }
  EXPECT_GT(checked, 500);
}

}  // namespace
}  // namespace ladder
