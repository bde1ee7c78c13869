// The spring-damper world: energy decays with damping and no commands, is conserved with no
// damping and robots that do not move, the ladder is rigid, and with stiff springs, a light ladder
// and unlimited acceleration its runs approach the ideal-spring world's.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "instance.h"
#include "plugin_harness.h"
#include "simulation.h"
#include "spring_damper_model.h"

namespace ladder::spring_damper {
namespace {

// The paper's instance L = 400, alpha = 45 deg, with the ladder displaced from the robots so that
// the springs start stretched.
Instance Paper(double L = 400, double alpha = 45) {
  return PaperFamilyInstance(L, alpha, 100.0, 10.0, 1.0, 1.0);
}

class SpringDamperModel : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { gsl_set_error_handler_off(); }
};

TEST_F(SpringDamperModel, WithoutDampingAndWithRobotsAtRestEnergyIsConserved) {
  Parameters p;
  p.damping = 0.0;
  p.admittance = 0.0;  // the robots do not yield: with zero commands they stay where they are
  p.tolerance = 1e-11;
  Model m(p);
  m.Reset(Paper());
  m.mutable_ladder().velocity = Vec2(0.3, -0.2);
  m.mutable_ladder().angular_velocity = 0.01;
  const double e0 = m.Energy();
  ASSERT_GT(e0, 0.01);
  double worst = 0.0;
  for (int step = 0; step < 500; ++step) {
    m.Step(Vec2::Zero(), Vec2::Zero());
    worst = std::max(worst, std::abs(m.Energy() - e0) / e0);
    EXPECT_EQ(m.robot(0), Paper().a_start);
  }
  EXPECT_LT(worst, 1e-6) << "relative energy drift over 500 steps";
}

TEST_F(SpringDamperModel, WithDampingAndNoCommandsEnergyDecays) {
  Parameters p;
  p.damping = 0.5;
  Model m(p);
  m.Reset(Paper());
  m.mutable_ladder().velocity = Vec2(0.5, 0.5);
  m.mutable_ladder().angular_velocity = -0.02;
  double previous = m.Energy();
  const double e0 = previous;
  for (int step = 0; step < 300; ++step) {
    m.Step(Vec2::Zero(), Vec2::Zero());
    const double e = m.Energy();
    // The robots yield to the springs, so energy also leaves through them; it never grows.
    EXPECT_LE(e, previous * (1 + 1e-9) + 1e-12) << "step " << step;
    previous = e;
  }
  EXPECT_LT(previous, 1e-3 * e0);
}

TEST_F(SpringDamperModel, TheLadderIsRigidAndRobotsRespectTheirLimits) {
  Parameters p;
  p.max_acceleration = 0.05;
  Model m(p);
  const Instance instance = Paper();
  m.Reset(instance);
  Vec2 previous_velocity[2] = {Vec2::Zero(), Vec2::Zero()};
  for (int step = 0; step < 200; ++step) {
    // Full speed towards the goals: the drives must ramp up and the springs stretch.
    m.Step((instance.a_goal - m.robot(0)).normalized(),
           (instance.b_goal - m.robot(1)).normalized());
    EXPECT_NEAR((m.End(1) - m.End(0)).norm(), 100.0, 1e-9);
    for (int r = 0; r < 2; ++r) {
      EXPECT_LE(m.robot_velocity(r).norm(), 1.0 + 1e-12);
      EXPECT_LE((m.robot_velocity(r) - previous_velocity[r]).norm(), 0.05 + 1e-12);
      previous_velocity[r] = m.robot_velocity(r);
    }
  }
}

TEST_F(SpringDamperModel, AtRestWithRelaxedSpringsNothingMoves) {
  Model m(Parameters{});
  m.Reset(Paper());
  for (int step = 0; step < 10; ++step) m.Step(Vec2::Zero(), Vec2::Zero());
  EXPECT_NEAR((m.robot(0) - Paper().a_start).norm(), 0.0, 1e-12);
  EXPECT_NEAR((m.End(0) - Paper().a_start).norm(), 0.0, 1e-9);
  EXPECT_NEAR(m.Sensed(0).norm(), 0.0, 1e-9);
}

TEST_F(SpringDamperModel, BadParametersAreRefused) {
  Parameters p;
  p.mass = 0.0;
  EXPECT_THROW(Model{p}, std::invalid_argument);
}

// Through the built plugins: ALG2 on the paper's instances in both worlds.
const PluginRegistry& Registry() {
  return testing::RegistryOf(LADDER_PLUGIN_DIR);
}

RunMetrics RunAlg2(const std::string& world, const std::map<std::string, double>& params,
                   const Instance& instance) {
  const PluginInfo& w = Registry().Require(LADDER_KIND_WORLD, world);
  const PluginInfo& c = Registry().Require(LADDER_KIND_CONTROLLER, "alg2");
  return Simulate(w, testing::ParamVector(w, params), c, testing::ParamVector(c), instance,
                  SimulationOptions{0.5, 20000});
}

TEST(SpringDamperWorld, StiffSpringsALightLadderAndUnlimitedAccelerationApproachTheIdealSpring) {
  for (const auto& [L, alpha] : {std::pair{400.0, 45.0}, {200.0, 1.0}, {200.0, 20.0}}) {
    const RunMetrics ideal = RunAlg2("ideal_spring", {}, Paper(L, alpha));
    ASSERT_TRUE(ideal.reached);
    // Stiffer springs and a lighter ladder, the same k_a * stiffness = k / l = 0.1, critical
    // damping: the ladder sits ever closer to where the ideal world places it, so the motion
    // (path length, mean sigma) converges to the ideal world's, about tenfold per tenfold
    // stiffness.
    double previous = std::numeric_limits<double>::infinity();
    for (double stiffness : {1.0, 10.0, 100.0}) {
      const double mass = 1.0 / stiffness;
      const RunMetrics sd = RunAlg2("spring_damper",
                                    {{"stiffness", stiffness},
                                     {"mass", mass},
                                     {"damping", 2.0 * std::sqrt(stiffness * mass)},
                                     {"admittance", 0.1 / stiffness},
                                     {"max_acceleration", 1e9},
                                     {"shared_speed_limit", 1.0},
                                     {"substep", 0.02}},
                                    Paper(L, alpha));
      ASSERT_TRUE(sd.reached) << sd.error;
      EXPECT_LE(std::abs(sd.steps - ideal.steps), 1) << L << " " << alpha << " " << stiffness;
      const double gap =
          std::max(std::abs(sd.path_length_a - ideal.path_length_a) / ideal.path_length_a,
                   std::abs(sd.mean_sigma - ideal.mean_sigma) / ideal.mean_sigma);
      EXPECT_LT(gap, previous / 3) << "L " << L << " alpha " << alpha << " stiffness " << stiffness;
      previous = gap;
    }
    EXPECT_LT(previous, 1e-3) << "L " << L << " alpha " << alpha;
  }
}

TEST(SpringDamperWorld, DefaultsCarryTheLadderToTheGoal) {
  const RunMetrics m = RunAlg2("spring_damper", {}, Paper());
  EXPECT_TRUE(m.reached) << m.error;
  EXPECT_GE(m.steps, 400 - 1);
  EXPECT_LT(m.max_sigma, 50.0);
}

}  // namespace
}  // namespace ladder::spring_damper
