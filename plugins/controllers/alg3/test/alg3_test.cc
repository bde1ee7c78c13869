// ALG3 through its built library and the real C ABI (docs/alg3.md), alone and driven through the
// ideal_spring world.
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
using testing::WorldUnderTest;

constexpr double kPi = std::numbers::pi;

Vec2 Polar(double length, double angle) {
  return length * Vec2(std::cos(angle), std::sin(angle));
}
Vec2 MirrorY(const Vec2& p) {
  return Vec2(p.x(), -p.y());
}
double Cross(const Vec2& a, const Vec2& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// The paper's family (section 5.2), l = 100: A = a, B = b.
struct Points {
  Vec2 a, b, ga, gb;
};
Points Paper(double L, double alpha_deg, double ell = 100.0) {
  const double al = alpha_deg * kPi / 180;
  return {Polar(ell, al), Vec2(0, 0), Vec2(L - ell * std::cos(al), ell * std::sin(al)), Vec2(L, 0)};
}

// A random instance with |AB| = |A'B'| = 100.
Points RandomPoints(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-600.0, 600.0), angle(-kPi, kPi);
  const Vec2 b(u(rng), u(rng)), gb(u(rng), u(rng));
  return {b + Polar(100, angle(rng)), b, gb + Polar(100, angle(rng)), gb};
}

TEST(Alg3Controller, DeclaresItsParametersWithTheirDefaults) {
  ControllerUnderTest c(LADDER_PLUGIN_FILE);
  EXPECT_EQ(c.info().name(), "alg3");
  ASSERT_EQ(c.info().table->param_count, 6u);
  const char* names[] = {"lead", "capacity", "along", "midpoint", "s", "c"};
  const double defaults[] = {1.0, 1.0, 0.9, 1.0, 3.0, 0.5};
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(std::string(c.info().table->params[i].name), names[i]);
    EXPECT_EQ(c.info().table->params[i].default_value, defaults[i]) << names[i];
  }
}

TEST(Alg3Controller, NeverExceedsMaxSpeed) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (bool midpoint : {true, false}) {
    ControllerUnderTest c(LADDER_PLUGIN_FILE, {{"midpoint", midpoint ? 1.0 : 0.0}});
    for (int k = 0; k < 3000; ++k) {
      const Points p = RandomPoints(rng);
      const double v = 0.2 + 2 * unit(rng), dt = 0.5 + unit(rng);
      for (const auto& o :
           {Observe(p.a, p.b, p.ga, p.gb, 100, v, dt), Observe(p.b, p.a, p.gb, p.ga, 100, v, dt)}) {
        const Vec2 out = c.Compute(o);
        ASSERT_TRUE(std::isfinite(out.x()) && std::isfinite(out.y()));
        EXPECT_LE(out.norm(), v * (1 + 1e-12));
      }
    }
  }
}

TEST(Alg3Controller, MirroringTheInstanceMirrorsTheCommand) {
  std::mt19937 rng(4);
  ControllerUnderTest c(LADDER_PLUGIN_FILE);
  for (int k = 0; k < 3000; ++k) {
    const Points p = RandomPoints(rng);
    const Vec2 out = c.Compute(Observe(p.a, p.b, p.ga, p.gb));
    const Vec2 mirrored =
        c.Compute(Observe(MirrorY(p.a), MirrorY(p.b), MirrorY(p.ga), MirrorY(p.gb)));
    EXPECT_NEAR((MirrorY(out) - mirrored).norm(), 0.0, 1e-9) << k;
  }
}

TEST(Alg3Controller, RotatingAndShiftingTheInstanceRotatesTheCommand) {
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> angle(-kPi, kPi), u(-300.0, 300.0);
  ControllerUnderTest c(LADDER_PLUGIN_FILE);
  for (int k = 0; k < 2000; ++k) {
    const Points p = RandomPoints(rng);
    const double phi = angle(rng);
    Eigen::Matrix2d rot;
    rot << std::cos(phi), -std::sin(phi), std::sin(phi), std::cos(phi);
    const Vec2 shift(u(rng), u(rng));
    auto t = [&](const Vec2& x) { return Vec2(rot * x + shift); };
    const Vec2 out = c.Compute(Observe(p.a, p.b, p.ga, p.gb));
    const Vec2 moved = c.Compute(Observe(t(p.a), t(p.b), t(p.ga), t(p.gb)));
    EXPECT_NEAR((rot * out - moved).norm(), 0.0, 1e-9) << k;
  }
}

// Where Theorem 1's test passes (L = 400, alpha = 45: |AA'| < |BB'|, B leads), B heads straight
// for its goal at v and A moves relative to B perpendicular to the ladder at the documented
// rate: omega = v sin(theta) * need / D with need = ln tan(beta/2) - ln tan(theta/2).
TEST(Alg3Controller, TheoremOneStateLeaderStraightFollowerTurnsAtTheDocumentedRate) {
  ControllerUnderTest c(LADDER_PLUGIN_FILE);
  const Points p = Paper(400, 45);
  const Vec2 out_a = c.Compute(Observe(p.a, p.b, p.ga, p.gb));
  const Vec2 out_b = c.Compute(Observe(p.b, p.a, p.gb, p.ga));
  EXPECT_NEAR((out_b - Vec2(1, 0)).norm(), 0.0, 1e-15);
  const Vec2 rel = out_a - out_b, ladder = p.a - p.b;
  EXPECT_NEAR(rel.dot(ladder), 0.0, 1e-12);  // rigid: no stretch
  const double th = kPi / 4, be = 3 * kPi / 4;
  const double need = std::log(std::tan(be / 2)) - std::log(std::tan(th / 2));
  const double omega = std::sin(th) * need / 400;
  EXPECT_NEAR(Cross(ladder, rel) / ladder.squaredNorm(), omega, 1e-15);  // counterclockwise
  EXPECT_LE(out_a.norm(), 1.0);
}

// A pure translation (alpha = 90): both robots head for their goals at v, the ladder does not
// turn, whatever the parameters.
TEST(Alg3Controller, PureTranslationMovesBothRobotsStraightAtFullSpeed) {
  for (double lead : {1.0, 7.0}) {
    ControllerUnderTest c(LADDER_PLUGIN_FILE, {{"lead", lead}, {"midpoint", 0.0}});
    const Points p = Paper(600, 90);
    EXPECT_NEAR((c.Compute(Observe(p.a, p.b, p.ga, p.gb)) - Vec2(1, 0)).norm(), 0.0, 1e-15);
    EXPECT_NEAR((c.Compute(Observe(p.b, p.a, p.gb, p.ga)) - Vec2(1, 0)).norm(), 0.0, 1e-15);
  }
}

// Where Theorem 1's test fails (the ladder at 1 degree to B's way, to turn to 120 degrees within
// 150 units: ln tan 60 - ln tan 0.5 = 5.29 > 2 * 1.5), the midpoint law: both robots at v, the
// same component along the ladder, opposite components across it (turning about the midpoint,
// towards the goal orientation). Both robots are far from their goals, so the arrival rule does
// not shorten the step (in the paper's family at alpha = 1, A starts 0.03 from its goal).
TEST(Alg3Controller, InfeasibleStateTurnsAboutTheMidpointAtFullSpeed) {
  ControllerUnderTest c(LADDER_PLUGIN_FILE);
  const Points p{Polar(100, kPi / 180), Vec2(0, 0), Vec2(150, 0) + Polar(100, 2 * kPi / 3),
                 Vec2(150, 0)};
  const Vec2 out_a = c.Compute(Observe(p.a, p.b, p.ga, p.gb));
  const Vec2 out_b = c.Compute(Observe(p.b, p.a, p.gb, p.ga));
  const Vec2 axis = (p.a - p.b).normalized(), normal(-axis.y(), axis.x());
  EXPECT_NEAR(out_a.norm(), 1.0, 1e-12);
  EXPECT_NEAR(out_b.norm(), 1.0, 1e-12);
  EXPECT_NEAR(out_a.dot(axis), out_b.dot(axis), 1e-12);
  EXPECT_NEAR(out_a.dot(normal), -out_b.dot(normal), 1e-12);
  EXPECT_GT(out_a.dot(normal), 0.1);  // counterclockwise, from 1 to 179 degrees
  // The documented along-ladder speed: along * v * (axis . m) / hypot(|m|, |delta| l / 4).
  const Vec2 mid = 0.5 * ((p.ga - p.a) + (p.gb - p.b));
  const double delta = std::atan2(Cross(p.a - p.b, p.ga - p.gb), (p.a - p.b).dot(p.ga - p.gb));
  EXPECT_NEAR(out_a.dot(axis), 0.9 * axis.dot(mid) / std::hypot(mid.norm(), delta * 100 / 4),
              1e-12);
}

// A ladder that turns nearly in place turns at the optimal motion's rate: both robots at v across
// the ladder, hardly any sliding, whether the midpoint has 0.5 to go along the ladder or only the
// rounding of coordinates near 1000 (before, both slid at 0.9 v and turned at 0.44 v).
TEST(Alg3Controller, NearInPlaceTurnTurnsAtFullRate) {
  ControllerUnderTest c(LADDER_PLUGIN_FILE);
  for (const Vec2& way : {Vec2(0.5, 0), Vec2(1e-12, 0), Vec2(0, 0.5), Vec2(-3e-13, 2e-13)}) {
    for (const Vec2& at : {Vec2(0, 0), Vec2(1000, 0), Vec2(-700, 1e4)}) {
      const Points p{at + Vec2(50, 0), at - Vec2(50, 0), at + way + Vec2(0, 50),
                     at + way - Vec2(0, 50)};
      const Vec2 out_a = c.Compute(Observe(p.a, p.b, p.ga, p.gb));
      const Vec2 out_b = c.Compute(Observe(p.b, p.a, p.gb, p.ga));
      EXPECT_LT(std::abs(out_a.x()), 0.02) << way.transpose() << " at " << at.transpose();
      EXPECT_GT(out_a.y(), 0.999) << way.transpose() << " at " << at.transpose();
      EXPECT_LT(out_b.y(), -0.999) << way.transpose() << " at " << at.transpose();
    }
  }
}

// An exact half turn can go either way. The sense comes from the instance, not from the rounding
// of an angle of pi: rotating and shifting the instance rotates the command, and both robots turn
// the same way.
TEST(Alg3Controller, HalfTurnSenseDoesNotDependOnTheFrame) {
  std::mt19937 rng(14);
  std::uniform_real_distribution<double> angle(-kPi, kPi), u(-1000.0, 1000.0), way(0.0, 5.0);
  ControllerUnderTest c(LADDER_PLUGIN_FILE);
  for (int k = 0; k < 3000; ++k) {
    const Vec2 m(u(rng), u(rng)), half = Polar(50, angle(rng)), w = Polar(way(rng), angle(rng));
    const Points p{m + half, m - half, m + w - half, m + w + half};
    const double phi = angle(rng);
    Eigen::Matrix2d rot;
    rot << std::cos(phi), -std::sin(phi), std::sin(phi), std::cos(phi);
    const Vec2 shift(u(rng), u(rng));
    auto t = [&](const Vec2& x) { return Vec2(rot * x + shift); };
    const Vec2 out = c.Compute(Observe(p.a, p.b, p.ga, p.gb));
    const Vec2 other = c.Compute(Observe(p.b, p.a, p.gb, p.ga));
    const Vec2 moved = c.Compute(Observe(t(p.a), t(p.b), t(p.ga), t(p.gb)));
    ASSERT_NEAR((rot * out - moved).norm(), 0.0, 1e-6) << k;
    const Vec2 axis = (p.a - p.b).normalized(), normal(-axis.y(), axis.x());
    EXPECT_NEAR(out.dot(normal), -other.dot(normal), 1e-9) << k;
  }
}

// With midpoint = false, a state that fails Theorem 1's test gets exactly ALG2's command.
TEST(Alg3Controller, WithoutTheMidpointLawAnInfeasibleStateGetsAlg2) {
  ControllerUnderTest alg3(LADDER_PLUGIN_FILE, {{"midpoint", 0.0}, {"s", 2.0}, {"c", 0.7}});
  ControllerUnderTest alg2(LADDER_ALG2_FILE, {{"s", 2.0}, {"c", 0.7}});
  for (double alpha : {1.0, 3.0, 8.0}) {
    const Points p = Paper(200, alpha);
    for (const auto& o : {Observe(p.a, p.b, p.ga, p.gb), Observe(p.b, p.a, p.gb, p.ga)}) {
      EXPECT_NEAR((alg3.Compute(o) - alg2.Compute(o)).norm(), 0.0, 1e-12) << alpha;
    }
  }
}

TEST(Alg3Controller, StopsAtItsGoal) {
  ControllerUnderTest c(LADDER_PLUGIN_FILE);
  std::mt19937 rng(8);
  for (int k = 0; k < 500; ++k) {
    const Points p = RandomPoints(rng);
    const Vec2 out = c.Compute(Observe(p.ga, p.b, p.ga, p.gb));  // self is at its goal
    EXPECT_EQ(out.x(), 0.0);
    EXPECT_EQ(out.y(), 0.0);
  }
}

TEST(Alg3Controller, NeverStepsPastItsGoal) {
  ControllerUnderTest c(LADDER_PLUGIN_FILE);
  std::mt19937 rng(10);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int k = 0; k < 2000; ++k) {
    Points p = RandomPoints(rng);
    const double dt = 0.5 + unit(rng);
    // Put self within one step of its goal.
    const Vec2 self = p.ga + Polar(0.9 * dt * unit(rng), 2 * kPi * unit(rng));
    const Vec2 out = c.Compute(Observe(self, p.b, p.ga, p.gb, 100, 1.0, dt));
    EXPECT_LE(out.norm() * dt, (p.ga - self).norm() * (1 + 1e-12));
  }
}

// Both robots' controllers through the ideal-spring world (engine loop of docs/model.md §2).
int64_t RunToGoal(const Points& p, int64_t max_steps, double v = 1.0) {
  WorldUnderTest world(LADDER_WORLD_FILE);
  ControllerUnderTest ca(LADDER_PLUGIN_FILE), cb(LADDER_PLUGIN_FILE);
  const Instance instance{p.a, p.b, p.ga, p.gb, 100.0, 10.0, v, 1.0};
  ladder_world_state s = world.Reset(instance);
  for (int64_t t = 0; t <= max_steps; ++t) {
    const Vec2 a = ToVec2(s.position[0]), b = ToVec2(s.position[1]);
    if ((p.ga - a).norm() <= 0.5 && (p.gb - b).norm() <= 0.5) return t;
    s = world.Step(ca.Compute(Observe(a, b, p.ga, p.gb, 100, v, 1.0)),
                   cb.Compute(Observe(b, a, p.gb, p.ga, 100, v, 1.0)));
  }
  return -1;
}

TEST(Alg3Run, ReachesTheGoalOnPaperInstancesNearTheLowerBound) {
  // (L, alpha, largest accepted N). Theorem 1 holds from the start except at (200, 1) and
  // (200, 10), where the optimal times are 206.9 and 201.0 steps (chen_optimal).
  const struct {
    double L, alpha;
    int64_t at_most;
  } cases[] = {{200, 1, 216}, {200, 10, 206},   {200, 30, 201},  {400, 45, 401},
               {800, 3, 801}, {1600, 60, 1601}, {1600, 90, 1600}};
  for (const auto& k : cases) {
    const int64_t n = RunToGoal(Paper(k.L, k.alpha), 20000);
    EXPECT_GE(n, static_cast<int64_t>(std::ceil(k.L - 0.5))) << k.L << " " << k.alpha;
    EXPECT_LE(n, k.at_most) << k.L << " " << k.alpha;
  }
}

// The in-place turns of the issue that ALG3 used to take twice the optimal time over (l = 100,
// v = 1): a quarter turn, T* = 78.54 (pi/4 l), and an end swap, T* = 157.08, each exact, with the
// midpoint moving 0.5, and shifted by x + 1000. N is within a step of ceil(T*) everywhere.
TEST(Alg3Run, InPlaceTurnsTakeTheOptimalTime) {
  const struct {
    Points p;
    int64_t at_most;
  } cases[] = {
      {{Vec2(50, 0), Vec2(-50, 0), Vec2(0, 50), Vec2(0, -50)}, 80},
      {{Vec2(1050, 0), Vec2(950, 0), Vec2(1000, 50), Vec2(1000, -50)}, 80},
      {{Vec2(50, 0), Vec2(-50, 0), Vec2(0.5, 50), Vec2(0.5, -50)}, 80},
      {{Vec2(50, 0), Vec2(-50, 0), Vec2(0, 50.5), Vec2(0, -49.5)}, 80},
      {{Vec2(50, 0), Vec2(-50, 0), Vec2(-50, 0), Vec2(50, 0)}, 159},
      {{Vec2(1050, 0), Vec2(950, 0), Vec2(950, 0), Vec2(1050, 0)}, 159},
      {{Vec2(50, 1000), Vec2(-50, 1000), Vec2(-50, 1000), Vec2(50, 1000)}, 159},
      {{Vec2(50, 0), Vec2(-50, 0), Vec2(-49.5, 0), Vec2(50.5, 0)}, 159},
      {{Vec2(50, 1000), Vec2(-50, 1000), Vec2(-50, 1000.5), Vec2(50, 1000.5)}, 159},
  };
  for (const auto& k : cases) {
    const int64_t n = RunToGoal(k.p, 20000);
    EXPECT_GE(n, 0);
    EXPECT_LE(n, k.at_most) << k.p.a.transpose() << " -> " << k.p.ga.transpose();
  }
}

TEST(Alg3Run, ReachesTheGoalOnRandomInstances) {
  std::mt19937 rng(12);
  for (int k = 0; k < 40; ++k) {
    const Points p = RandomPoints(rng);
    const double far = std::max((p.ga - p.a).norm(), (p.gb - p.b).norm());
    const int64_t n = RunToGoal(p, 20000);
    EXPECT_GE(n, 0) << "instance " << k << " did not arrive";
    EXPECT_LE(n, static_cast<int64_t>(3 * far + 500)) << "instance " << k;
  }
}

// Through the scene function (two robots of any speeds, docs/capabilities.md), ALG3 moves the pair
// as two robots of the slower one's speed: at equal speeds the paper's law bit for bit.
TEST(Alg3Controller, TheSceneFunctionIsThePapersLawAtTheSlowerSpeedBitForBit) {
  ControllerUnderTest c(LADDER_PLUGIN_FILE);
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> u(0.25, 4.0);
  for (const ladder_observation& o : testing::RandomPairStates(24, 1000)) {
    const Vec2 paper = c.Compute(o), equal = c.ComputeScene(o, o.max_speed, o.max_speed);
    ASSERT_EQ(paper.x(), equal.x());
    ASSERT_EQ(paper.y(), equal.y());
    const double v_self = u(rng), v_other = u(rng);
    ladder_observation slower = o;
    slower.max_speed = std::min(v_self, v_other);
    const Vec2 expected = c.Compute(slower), got = c.ComputeScene(o, v_self, v_other);
    ASSERT_EQ(expected.x(), got.x());
    ASSERT_EQ(expected.y(), got.y());
  }
}

}  // namespace
}  // namespace ladder
