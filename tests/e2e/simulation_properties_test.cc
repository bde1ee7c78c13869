// Properties of whole runs with the real plugins (ALG1, ALG2, ALG3, ideal spring): the invariances
// the model must have, on the paper's family and on random instances (in-place turns and end swaps
// among them), the speed-limit bound, ALG2(c = 0) == ALG1 run for run, and docs/alg3.md's bound on
// ALG3 against the better of ALG1 and ALG2.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "instance.h"
#include "plugin_harness.h"
#include "simulation.h"

namespace ladder {
namespace {

class RunProperties : public ::testing::Test {
 protected:
  static RunMetrics Run(const std::string& controller, const std::map<std::string, double>& params,
                        const Instance& instance,
                        std::vector<TrajectorySample>* trajectory = nullptr, bool normalize = true,
                        int64_t max_steps = 20000) {
    const PluginInfo& w = registry().Require(LADDER_KIND_WORLD, "ideal_spring");
    const PluginInfo& c = registry().Require(LADDER_KIND_CONTROLLER, controller);
    RunMetrics m = Simulate(
        w, testing::ParamVector(w, {{"normalize_by_length", normalize ? 1.0 : 0.0}}), c,
        testing::ParamVector(c, params), instance, SimulationOptions{0.5, max_steps}, trajectory);
    EXPECT_TRUE(m.error.empty()) << m.error;
    return m;
  }

  struct Case {
    std::string controller;
    std::map<std::string, double> params;
    Instance instance;
    std::string label;
  };
  static std::vector<Case> Grid() {
    std::vector<Case> cases;
    for (double L : {200.0, 500.0}) {
      for (double alpha : {1.0, 10.0, 33.0, 70.0, 90.0}) {
        const Instance i = PaperFamilyInstance(L, alpha, 100, 10, 1, 1);
        const std::string at = " L=" + std::to_string(L) + " alpha=" + std::to_string(alpha);
        cases.push_back({"alg1", {{"s", 3.0}}, i, "alg1" + at});
        cases.push_back({"alg2", {{"c", 0.5}}, i, "alg2" + at});
        cases.push_back({"alg3", {}, i, "alg3" + at});
      }
    }
    return cases;
  }
  static const PluginRegistry& registry() { return testing::RegistryOf(LADDER_PLUGIN_DIR); }
};

Instance Transform(const Instance& i, const Eigen::Matrix2d& m, const Vec2& shift) {
  Instance out = i;
  for (Vec2* p : {&out.a_start, &out.b_start, &out.a_goal, &out.b_goal}) *p = m * *p + shift;
  return out;
}

Instance SwapLabels(const Instance& i) {
  Instance out = i;
  std::swap(out.a_start, out.b_start);
  std::swap(out.a_goal, out.b_goal);
  return out;
}

Eigen::Matrix2d Rotation(double theta) {
  return Eigen::Matrix2d{{std::cos(theta), -std::sin(theta)}, {std::sin(theta), std::cos(theta)}};
}

// The kinds of random instance: the midpoint moves from m to m' while the ladder turns by `turn`.
enum class Kind {
  kGeneral,            // m' anywhere within 600 of m, any turn
  kShortMove,          // |m' - m| up to two ladder lengths, any turn
  kNearInPlaceTurn,    // |m' - m| up to 5 % of the ladder, any turn
  kInPlaceTurn,        // m' = m, any turn
  kNearEndSwap,        // |m' - m| up to 5 % of the ladder, turn within 0.001 .. 0.1 rad of pi
  kEndSwap,            // m' = m, turn pi: A' = B, B' = A
  kDisplacedHalfTurn,  // |m' - m| up to 5 % of the ladder, turn exactly pi
};
constexpr Kind kKinds[] = {Kind::kGeneral,          Kind::kShortMove,   Kind::kNearInPlaceTurn,
                           Kind::kInPlaceTurn,      Kind::kNearEndSwap, Kind::kEndSwap,
                           Kind::kDisplacedHalfTurn};

// A random instance of the kind, anywhere within 1000 of the origin, with random l, v and dt.
Instance RandomInstance(std::mt19937& rng, Kind kind) {
  constexpr double kPi = std::numbers::pi;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double l = 50 + 100 * u(rng), v = 0.5 + u(rng), dt = u(rng) < 0.5 ? 1.0 : 0.5;
  const Vec2 m(2000 * u(rng) - 1000, 2000 * u(rng) - 1000);
  const double th0 = 2 * kPi * u(rng), dir = 2 * kPi * u(rng);
  double turn = 2 * kPi * u(rng) - kPi, move = 0;
  switch (kind) {
    case Kind::kGeneral:
      move = 600 * u(rng);
      break;
    case Kind::kShortMove:
      move = 2 * l * u(rng);
      break;
    case Kind::kNearInPlaceTurn:
      move = 0.05 * l * u(rng);
      break;
    case Kind::kInPlaceTurn:
      break;
    case Kind::kNearEndSwap:
      move = 0.05 * l * u(rng);
      turn = (turn < 0 ? -1 : 1) * (kPi - 0.001 - 0.099 * u(rng));
      break;
    case Kind::kEndSwap:
      turn = kPi;
      break;
    case Kind::kDisplacedHalfTurn:
      move = 0.05 * l * u(rng);
      turn = kPi;
      break;
  }
  const Vec2 mg = m + move * Vec2(std::cos(dir), std::sin(dir));
  const Vec2 h0 = 0.5 * l * Vec2(std::cos(th0), std::sin(th0));
  const Vec2 h1 = kind == Kind::kEndSwap
                      ? Vec2(-h0)
                      : Vec2(0.5 * l * Vec2(std::cos(th0 + turn), std::sin(th0 + turn)));
  return Instance{m + h0, m - h0, mg + h1, mg - h1, l, 10, v, dt};
}

// A step budget that any controller that arrives at all needs far less than (ALG1 never finishes
// an end swap: its robots push against each other), so that timeouts stay cheap.
int64_t StepBudget(const Instance& i) {
  const double far = std::max((i.a_goal - i.a_start).norm(), (i.b_goal - i.b_start).norm());
  return static_cast<int64_t>(4 * (far + 3 * i.ladder_length) / (i.max_speed * i.dt)) + 100;
}

// Mirroring (y -> -y) and swapping labels are exact symmetries of every formula in floating
// point (negation and commutative sums), so the step counts must be identical.
TEST_F(RunProperties, StepsAreExactlyInvariantUnderMirrorAndLabelSwap) {
  const Eigen::Matrix2d mirror{{1, 0}, {0, -1}};
  for (const Case& c : Grid()) {
    const int64_t base = Run(c.controller, c.params, c.instance).steps;
    EXPECT_EQ(Run(c.controller, c.params, Transform(c.instance, mirror, Vec2::Zero())).steps, base)
        << c.label;
    EXPECT_EQ(Run(c.controller, c.params, SwapLabels(c.instance)).steps, base) << c.label;
    EXPECT_EQ(Run(c.controller, c.params, SwapLabels(Transform(c.instance, mirror, {0, 0}))).steps,
              base)
        << c.label;
  }
}

// Translations and rotations change the rounding of every coordinate, so the run can cross the
// arrival threshold one step earlier or later; anything more would be a real dependence on the
// frame.
TEST_F(RunProperties, StepsAreInvariantUnderTranslationAndRotationUpToRounding) {
  int64_t exact = 0, total = 0;
  for (const Case& c : Grid()) {
    const int64_t base = Run(c.controller, c.params, c.instance).steps;
    for (double theta : {0.3, 2.0, -1.2}) {
      const Eigen::Matrix2d rot{{std::cos(theta), -std::sin(theta)},
                                {std::sin(theta), std::cos(theta)}};
      for (const Vec2& shift : {Vec2(0, 0), Vec2(1234.5, -987.25)}) {
        const int64_t steps = Run(c.controller, c.params, Transform(c.instance, rot, shift)).steps;
        EXPECT_LE(std::abs(steps - base), 1) << c.label << " theta=" << theta;
        exact += steps == base;
        ++total;
      }
    }
    const int64_t moved =
        Run(c.controller, c.params, Transform(c.instance, Eigen::Matrix2d::Identity(), {-300, 77}))
            .steps;
    EXPECT_LE(std::abs(moved - base), 1) << c.label;
  }
  // Off-by-one must be the rare exception, not the rule.
  EXPECT_GE(exact * 10, total * 9) << exact << " of " << total << " exact";
}

// On random instances, in-place turns and end swaps among them, placed up to 1000 from the origin:
// shifting the whole instance by (1000, -1000) or rotating it changes N by at most one step, and
// swapping the labels gives the same run with A and B exchanged, for every controller. Exact
// half turns with a displaced midpoint are left to the next test: which way to turn is then a tie,
// which ALG1 and ALG2 leave to rounding.
TEST_F(RunProperties, RandomInstancesAreInvariantUnderShiftRotationAndLabelSwap) {
  std::mt19937 rng(2027);
  std::uniform_real_distribution<double> angle(-std::numbers::pi, std::numbers::pi);
  for (int k = 0; k < 180; ++k) {
    const Kind kind = kKinds[k % 6];
    const Instance i = RandomInstance(rng, kind);
    const Eigen::Matrix2d rot = Rotation(angle(rng));
    const int64_t budget = StepBudget(i);
    for (const std::string controller : {"alg1", "alg2", "alg3"}) {
      const std::string at = controller + " instance " + std::to_string(k);
      std::vector<TrajectorySample> t, ts;
      const RunMetrics base = Run(controller, {}, i, &t, true, budget);
      const RunMetrics shifted =
          Run(controller, {}, Transform(i, Eigen::Matrix2d::Identity(), Vec2(1000, -1000)), nullptr,
              true, budget);
      const RunMetrics rotated =
          Run(controller, {}, Transform(i, rot, Vec2::Zero()), nullptr, true, budget);
      const RunMetrics swapped = Run(controller, {}, SwapLabels(i), &ts, true, budget);
      EXPECT_LE(std::abs(shifted.steps - base.steps), 1) << at;
      EXPECT_LE(std::abs(rotated.steps - base.steps), 1) << at;
      EXPECT_EQ(shifted.status, base.status) << at;
      EXPECT_EQ(rotated.status, base.status) << at;
      ASSERT_EQ(swapped.steps, base.steps) << at;
      EXPECT_EQ(swapped.status, base.status) << at;
      EXPECT_EQ(swapped.path_length_a, base.path_length_b) << at;
      EXPECT_EQ(swapped.path_length_b, base.path_length_a) << at;
      EXPECT_EQ(swapped.final_error_a, base.final_error_b) << at;
      EXPECT_EQ(swapped.max_sigma, base.max_sigma) << at;
      ASSERT_EQ(ts.size(), t.size()) << at;
      for (size_t s = 0; s < t.size(); ++s) {
        ASSERT_EQ(ts[s].a, t[s].b) << at << " step " << s;
        ASSERT_EQ(ts[s].b, t[s].a) << at << " step " << s;
      }
    }
  }
}

// An exact half turn with a displaced midpoint can be done clockwise or counterclockwise, and
// the two take different times. ALG3 picks the sense from the instance (docs/alg3.md), so it
// keeps the invariances there too. ALG2 picks it from the rounding of an angle of exactly pi:
// of 500 such instances one changed by 2 steps when rotated, so it is not checked here.
TEST_F(RunProperties, Alg3IsInvariantOnExactHalfTurnsWithADisplacedMidpoint) {
  std::mt19937 rng(2028);
  std::uniform_real_distribution<double> angle(-std::numbers::pi, std::numbers::pi);
  for (int k = 0; k < 100; ++k) {
    const Instance i = RandomInstance(rng, Kind::kDisplacedHalfTurn);
    const int64_t base = Run("alg3", {}, i).steps;
    const Instance moved[] = {Transform(i, Eigen::Matrix2d::Identity(), Vec2(1000, -1000)),
                              Transform(i, Rotation(angle(rng)), Vec2::Zero())};
    for (const Instance& m : moved) {
      EXPECT_LE(std::abs(Run("alg3", {}, m).steps - base), 1) << "instance " << k;
    }
    EXPECT_EQ(Run("alg3", {}, SwapLabels(i)).steps, base) << "instance " << k;
  }
}

// docs/alg3.md's bound: over random instances of every kind, ALG3 needs at most 2 % + 2 steps more
// than the better of ALG1 (s = 3) and ALG2 (s = 3, c = 0.5). Whole steps make 2 % alone
// unreachable for short runs, and in in-place turns ALG2 shortens its robots' paths by
// compressing the spring (docs/alg3.md has the measured figures).
TEST_F(RunProperties, Alg3IsWithinTwoPercentAndTwoStepsOfTheBetterOfAlg1AndAlg2) {
  std::mt19937 rng(2029);
  int over_two_percent = 0;
  double worst_gap = 0;
  for (int k = 0; k < 1050; ++k) {
    const Instance i = RandomInstance(rng, kKinds[k % 7]);
    const int64_t budget = StepBudget(i);
    const auto steps = [&](const std::string& controller) {
      const RunMetrics m = Run(controller, {}, i, nullptr, true, budget);
      return m.status == RunStatus::kReached ? m.steps : 10 * budget;
    };
    const int64_t n1 = steps("alg1"), n2 = steps("alg2"), n3 = steps("alg3");
    const int64_t best = std::min(n1, n2);
    EXPECT_LE(static_cast<double>(n3), 1.02 * static_cast<double>(best) + 2)
        << "instance " << k << ": ALG1 " << n1 << ", ALG2 " << n2 << ", ALG3 " << n3;
    if (best > 0) worst_gap = std::max(worst_gap, static_cast<double>(n3) / best - 1);
    over_two_percent += n3 > 1.02 * static_cast<double>(best);
  }
  std::printf(
      "ALG3 against min(ALG1, ALG2) on 1050 random instances: worst gap %.2f %%, %d over 2 %%\n",
      100 * worst_gap, over_two_percent);
}

// No robot moves more than v dt per step, and each must come within the tolerance of its goal.
TEST_F(RunProperties, StepsAreAtLeastTheLongerTravelMinusTheTolerance) {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Instance> instances;
  for (const Case& c : Grid()) instances.push_back(c.instance);
  for (int k = 0; k < 40; ++k) {  // random asymmetric instances, speeds and time steps
    const double l = 50 + 100 * u(rng), th0 = 6.283 * u(rng), th1 = 6.283 * u(rng);
    const Vec2 b(600 * u(rng) - 300, 600 * u(rng) - 300), bg(600 * u(rng) - 300, 600 * u(rng));
    Instance i{b + l * Vec2(std::cos(th0), std::sin(th0)),
               b,
               bg + l * Vec2(std::cos(th1), std::sin(th1)),
               bg,
               l,
               10,
               0.5 + u(rng),
               u(rng) < 0.5 ? 1.0 : 0.5};
    instances.push_back(i);
  }
  for (const Instance& i : instances) {
    const double travel = std::max((i.a_goal - i.a_start).norm(), (i.b_goal - i.b_start).norm());
    for (const std::string controller : {"alg1", "alg2"}) {
      const RunMetrics m = Run(controller, {}, i);
      ASSERT_EQ(m.status, RunStatus::kReached) << controller;
      EXPECT_GE(static_cast<double>(m.steps) * i.max_speed * i.dt, travel - 0.5 - 1e-9)
          << controller;
      EXPECT_GE(m.path_length_b, (i.b_goal - i.b_start).norm() - 0.5 - 1e-9);
    }
  }
}

TEST_F(RunProperties, Alg2WithCZeroReproducesAlg1RunsExactly) {
  for (const Case& c : Grid()) {
    if (c.controller != "alg1") continue;
    for (double s : {0.0, 1.5, 3.0}) {
      std::vector<TrajectorySample> t1, t2;
      const RunMetrics m1 = Run("alg1", {{"s", s}}, c.instance, &t1);
      const RunMetrics m2 = Run("alg2", {{"s", s}, {"c", 0.0}}, c.instance, &t2);
      ASSERT_EQ(m1.steps, m2.steps) << c.label;
      ASSERT_EQ(t1.size(), t2.size());
      for (size_t k = 0; k < t1.size(); ++k) {
        ASSERT_EQ(t1[k].a, t2[k].a) << c.label << " step " << k;
        ASSERT_EQ(t1[k].b, t2[k].b) << c.label << " step " << k;
      }
      EXPECT_EQ(m1.max_sigma, m2.max_sigma);
    }
  }
}

// Pure translation (alpha = 90 deg): nothing to rotate, so both algorithms take N = ceil(L - eps)
// steps and the springs never stretch.
TEST_F(RunProperties, PureTranslationAttainsTheLowerBound) {
  for (double L : {200.0, 400.0, 1000.0}) {
    for (const std::string controller : {"alg1", "alg2"}) {
      const RunMetrics m = Run(controller, {}, PaperFamilyInstance(L, 90, 100, 10, 1, 1));
      EXPECT_EQ(m.steps, static_cast<int64_t>(std::ceil(L - 0.5))) << controller << " L=" << L;
      EXPECT_LT(m.max_sigma, 1e-9);
    }
  }
}

}  // namespace
}  // namespace ladder
