// Properties of whole runs with the real plugins (ALG1, ALG2, ideal spring): the invariances the
// model must have, the speed-limit bound, and ALG2(c = 0) == ALG1 run for run.
#include <gtest/gtest.h>

#include <cmath>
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
                        std::vector<TrajectorySample>* trajectory = nullptr,
                        bool normalize = true) {
    const PluginInfo& w = registry().Require(LADDER_KIND_WORLD, "ideal_spring");
    const PluginInfo& c = registry().Require(LADDER_KIND_CONTROLLER, controller);
    RunMetrics m = Simulate(
        w, testing::ParamVector(w, {{"normalize_by_length", normalize ? 1.0 : 0.0}}), c,
        testing::ParamVector(c, params), instance, SimulationOptions{0.5, 20000}, trajectory);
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
