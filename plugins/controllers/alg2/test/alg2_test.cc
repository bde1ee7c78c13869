// ALG2 through its built library and the real C ABI (docs/model.md section 5).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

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

#include "alg2_law.h"

namespace ladder {
namespace {

// n robots on a random convex polygon (on a circle, in order) at a random pose, with a random
// goal pose (a rigid image), speeds 0.5 to 2 (all equal when `equal`).
struct Robots {
  std::vector<Vec2> position, goal;
  std::vector<double> speed;
};
Robots RandomPolygon(std::mt19937& rng, size_t n, bool equal) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double radius = 30 + 70 * u(rng), turn = 2 * std::numbers::pi * u(rng) - std::numbers::pi;
  const Vec2 at(400 * u(rng) - 200, 400 * u(rng) - 200);
  const Vec2 to = at + Vec2(1600 * u(rng) - 800, 1600 * u(rng) - 800);
  const double theta = 2 * std::numbers::pi * u(rng);
  const double v = 0.5 + 1.5 * u(rng);
  Robots r;
  for (size_t i = 0; i < n; ++i) {
    const double a =
        2 * std::numbers::pi * (static_cast<double>(i) + 0.4 * u(rng)) / static_cast<double>(n);
    r.position.emplace_back(at + radius * Vec2(std::cos(theta + a), std::sin(theta + a)));
    r.goal.emplace_back(to + radius * Vec2(std::cos(theta + turn + a), std::sin(theta + turn + a)));
    r.speed.push_back(equal ? v : 0.5 + 1.5 * u(rng));
  }
  return r;
}

Vec2 Rotated(double angle, const Vec2& p) {
  return Vec2(std::cos(angle) * p.x() - std::sin(angle) * p.y(),
              std::sin(angle) * p.x() + std::cos(angle) * p.y());
}

// At two robots the n-robot law is the paper's ALG2 (as the plugin runs it for a pair) to
// rounding: its remaining rotation is the angle between the ladder and its goal, and its rotation
// terms perp(p_j - c) / rho are the pair's unit normals.
TEST(Alg2Controller, TheNRobotLawAtTwoRobotsIsThePairLawToRounding) {
  ControllerUnderTest c(LADDER_PLUGIN_FILE);
  const alg1::SlowDown slow_down(3.0);
  alg2::Scratch scratch;
  std::mt19937 rng(41);
  for (int k = 0; k < 2000; ++k) {
    const Robots r = RandomPolygon(rng, 2, k % 2 == 0);
    for (size_t self = 0; self < 2; ++self) {
      const Vec2 pair = c.ComputeSceneOf(self, r.position, r.goal, r.speed, 100, 1.0);
      const Vec2 law = alg2::Command(self, r.position.data(), r.goal.data(), r.speed.data(), 2, 1.0,
                                     slow_down, 0.5, scratch);
      ASSERT_NEAR(law.x(), pair.x(), 1e-12) << k;
      ASSERT_NEAR(law.y(), pair.y(), 1e-12) << k;
    }
  }
}

// With c = 0, ALG2 of n robots is ALG1 of n robots bit for bit, as for two.
TEST(Alg2Controller, WithCZeroNRobotsAreAlg1BitForBit) {
  ControllerUnderTest alg2(LADDER_PLUGIN_FILE, {{"c", 0.0}});
  ControllerUnderTest alg1(LADDER_ALG1_FILE);
  std::mt19937 rng(42);
  for (size_t n = 3; n <= 8; ++n) {
    for (int k = 0; k < 20; ++k) {
      const Robots r = RandomPolygon(rng, n, k % 2 == 0);
      for (size_t i = 0; i < n; ++i) {
        const Vec2 a = alg2.ComputeSceneOf(i, r.position, r.goal, r.speed, 100, 1.0);
        const Vec2 b = alg1.ComputeSceneOf(i, r.position, r.goal, r.speed, 100, 1.0);
        ASSERT_EQ(a.x(), b.x());
        ASSERT_EQ(a.y(), b.y());
      }
    }
  }
}

// The commands of n robots, far from their goals: the robot nearest its own limit moves at its
// full speed and none faster than its own; the rotation terms turn the payload towards its goal
// orientation (the commands' moment about the centroid has the sign of the remaining turn); a
// rigid motion of the whole state moves the commands with it; relabelling relabels them.
TEST(Alg2Controller, NRobotsMoveWithinTheirSpeedsAndTurnThePayloadTowardsItsGoal) {
  ControllerUnderTest c(LADDER_PLUGIN_FILE);
  std::mt19937 rng(43);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (size_t n = 3; n <= 8; ++n) {
    for (int k = 0; k < 20; ++k) {
      const Robots r = RandomPolygon(rng, n, k % 2 == 0);
      bool far = true;
      for (size_t i = 0; i < n; ++i) far = far && (r.goal[i] - r.position[i]).norm() > 10;
      if (!far) continue;
      std::vector<Vec2> out;
      double fullest = 0.0, moment = 0.0;  // the moment of the turned-in-place state's commands
      Vec2 centre = Vec2::Zero();
      for (const Vec2& p : r.position) centre += p / static_cast<double>(n);
      for (size_t i = 0; i < n; ++i) {
        out.push_back(c.ComputeSceneOf(i, r.position, r.goal, r.speed, 100, 1.0));
        EXPECT_LE(out[i].norm(), r.speed[i] * (1 + 1e-12));
        fullest = std::max(fullest, out[i].norm() / r.speed[i]);
      }
      EXPECT_NEAR(fullest, 1.0, 1e-12) << "n " << n;
      // Turned in place (goals about the same centroid), the commands turn it the same way: the
      // ALG1 vectors' moment and the rotation terms' both have the sign of the turn.
      const double turn = (0.2 + 2.8 * u(rng)) * (k % 2 == 0 ? 1 : -1);
      Robots spin = r;
      for (size_t i = 0; i < n; ++i) spin.goal[i] = centre + Rotated(turn, r.position[i] - centre);
      std::vector<Vec2> arm(n);
      EXPECT_NEAR(alg2::RemainingRotation(spin.position.data(), spin.goal.data(), n, arm), turn,
                  1e-9);
      for (size_t i = 0; i < n; ++i) {
        const Vec2 w = c.ComputeSceneOf(i, spin.position, spin.goal, spin.speed, 100, 1.0);
        moment += arm[i].x() * w.y() - arm[i].y() * w.x();
      }
      EXPECT_GT(moment * turn, 0.0) << "n " << n << " turn " << turn;
      const double angle = 2 * std::numbers::pi * u(rng);
      const Vec2 shift(1000 * u(rng), -700 * u(rng));
      Robots moved = r, relabelled = r;
      for (size_t i = 0; i < n; ++i) {
        moved.position[i] = Rotated(angle, r.position[i]) + shift;
        moved.goal[i] = Rotated(angle, r.goal[i]) + shift;
        relabelled.position[(i + 1) % n] = r.position[i];
        relabelled.goal[(i + 1) % n] = r.goal[i];
        relabelled.speed[(i + 1) % n] = r.speed[i];
      }
      for (size_t i = 0; i < n; ++i) {
        const Vec2 m = c.ComputeSceneOf(i, moved.position, moved.goal, moved.speed, 100, 1.0);
        EXPECT_NEAR((m - Rotated(angle, out[i])).norm(), 0.0, 1e-9) << "n " << n;
        const Vec2 l = c.ComputeSceneOf((i + 1) % n, relabelled.position, relabelled.goal,
                                        relabelled.speed, 100, 1.0);
        EXPECT_NEAR((l - out[i]).norm(), 0.0, 1e-12) << "n " << n;
      }
    }
  }
}

// A pure translation of the polygon leaves nothing to turn: the commands are ALG1's.
TEST(Alg2Controller, APureTranslationOfNRobotsIsAlg1) {
  ControllerUnderTest alg2(LADDER_PLUGIN_FILE);
  ControllerUnderTest alg1(LADDER_ALG1_FILE);
  std::mt19937 rng(44);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (size_t n = 3; n <= 8; ++n) {
    Robots r = RandomPolygon(rng, n, true);
    const Vec2 shift(900 * u(rng) - 450, 900 * u(rng) - 450);
    for (size_t i = 0; i < n; ++i) r.goal[i] = r.position[i] + shift;
    for (size_t i = 0; i < n; ++i) {
      const Vec2 a = alg2.ComputeSceneOf(i, r.position, r.goal, r.speed, 100, 1.0);
      const Vec2 b = alg1.ComputeSceneOf(i, r.position, r.goal, r.speed, 100, 1.0);
      EXPECT_NEAR((a - b).norm(), 0.0, 1e-9) << "n " << n;
    }
  }
}

}  // namespace
}  // namespace ladder
