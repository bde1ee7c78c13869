// The spring-damper world: energy decays with damping and no commands, is conserved with no
// damping and robots that do not move, the ladder is rigid, and with stiff springs, a light ladder
// and unlimited acceleration its runs approach the ideal-spring world's. In scenes of n robots
// (through the built library's scene functions): at n = 2 it agrees with the paper's path, it is
// invariant under rigid motions and relabelling of the robots, nothing moves without commands, the
// payload is rigid and every robot keeps its own limits.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <string>
#include <string_view>
#include <vector>

#include "instance.h"
#include "plugin_harness.h"
#include "simulation.h"
#include "spring_damper_model.h"
#include "spring_damper_scene_model.h"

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

// ---- Scenes of n robots, through the library's scene functions ----------------------------

constexpr double kInf = std::numeric_limits<double>::infinity();

// The world these tests drive through its library's scene functions (testing::SceneWorldUnderTest).
constexpr std::string_view kWorld = "spring_damper";

using testing::CommandArray;
using testing::SceneWorldResult;
using testing::SceneWorldUnderTest;
using testing::WithDiameter;

RobotSpec Robot(double max_speed, double max_accel = kInf, double radius = 10.0) {
  return RobotSpec{max_speed, max_accel, radius};
}

// The paper's instance as a scene: robot 0 is A, robot 1 is B, the segment's ends at (-l/2, 0)
// and (l/2, 0), the start pose the rigid fit of the starts (as the engine's SceneOfInstance).
Scene SceneOf(const Instance& instance) {
  Scene s;
  const double h = 0.5 * instance.ladder_length;
  s.attachment = {Vec2(-h, 0), Vec2(h, 0)};
  s.robots = {Robot(instance.max_speed), Robot(instance.max_speed)};
  s.start = {instance.a_start, instance.b_start};
  s.goal = {instance.a_goal, instance.b_goal};
  s.start_pose = RigidFit(s.attachment, s.start);
  s.goal_pose = RigidFit(s.attachment, s.goal);
  s.dt = instance.dt;
  return WithDiameter(s);
}

// Four unequal robots carrying an irregular quadrilateral, the robots a little off their points
// so that the springs start stretched; robot 2's acceleration is the plugin's parameter.
Scene Quadrilateral() {
  Scene s;
  s.attachment = {Vec2(-40, -20), Vec2(45, -25), Vec2(30, 35), Vec2(-35, 20)};
  s.robots = {Robot(1.0, 0.3), Robot(0.8, 0.05), Robot(1.2), Robot(0.6, 0.5)};
  s.start_pose = Pose{Vec2(10, 20), 0.3};
  s.goal_pose = Pose{Vec2(300, 150), 1.2};
  const Vec2 off[4] = {Vec2(2, -1), Vec2(0, 0), Vec2(-1.5, 0.5), Vec2(1, 3)};
  for (size_t i = 0; i < 4; ++i) {
    s.start.emplace_back(ladder::Place(s.start_pose, s.attachment[i]) + off[i]);
    s.goal.push_back(ladder::Place(s.goal_pose, s.attachment[i]));
  }
  return WithDiameter(s);
}

// Full speed (times `gain`) from each robot towards its goal.
std::vector<Vec2> TowardsGoals(const Scene& scene, const SceneWorldResult& r, double gain = 1.0) {
  std::vector<Vec2> c;
  for (size_t i = 0; i < scene.robot_count(); ++i) {
    const Vec2 d = scene.goal[i] - r.position[i];
    c.push_back(d.norm() > 1e-12 ? Vec2(gain * d.normalized()) : Vec2::Zero());
  }
  return c;
}

// The rigid motion x -> R(phi) x + shift.
struct Motion {
  double phi;
  Vec2 shift;
  Vec2 Rotate(const Vec2& v) const { return ladder::Place(Pose{Vec2::Zero(), phi}, v); }
  Vec2 Point(const Vec2& p) const { return Rotate(p) + shift; }
  Pose Of(const Pose& p) const { return Pose{Point(p.position), p.theta + phi}; }
};

double AngleGap(double a, double b) {
  return std::abs(std::remainder(a - b, 2.0 * std::numbers::pi));
}

TEST(SpringDamperScene, DeclaresManyUnequalRobotsAndObstacles) {
  SceneWorldUnderTest w(Registry(), kWorld);
  EXPECT_TRUE(w.info().HasSceneFunctions());
  EXPECT_TRUE(w.info().HasPaperFunctions());
  EXPECT_EQ(w.info().SceneSupport(),
            LADDER_SCENE_MANY_ROBOTS | LADDER_SCENE_UNEQUAL_ROBOTS | LADDER_SCENE_OBSTACLES);
}

TEST(SpringDamperScene, TheTwoRobotPayloadHasTheRodsInertia) {
  Parameters p;
  p.mass = 2.5;
  SceneModel m(p);
  const SceneC c(SceneOf(Paper()));
  m.Reset(SceneView(c.c()));
  EXPECT_DOUBLE_EQ(m.inertia(), 2.5 * 100.0 * 100.0 / 12.0);
  // A square of side s: (m / 12) * 4 * s^2 / 2 = m s^2 / 6 (which is also the uniform plate's).
  Scene square;
  square.attachment = {Vec2(0, 0), Vec2(10, 0), Vec2(10, 10), Vec2(0, 10)};
  square.robots.assign(4, Robot(1.0));
  square.start = {Vec2(0, 0), Vec2(10, 0), Vec2(10, 10), Vec2(0, 10)};
  square.goal = square.start;
  const SceneC cs(WithDiameter(square));
  m.Reset(SceneView(cs.c()));
  EXPECT_DOUBLE_EQ(m.inertia(), 2.5 * 100.0 / 6.0);
  EXPECT_NEAR((m.payload().center - Vec2(5, 5)).norm(), 0.0, 1e-12);
}

// (a) At n = 2 with equal robots the scene's path is the paper's, over 300 steps of the same
// commands, with and without the shared speed limit, with ramps and with stiffer springs, from the
// paper Model's own placement of the ladder and from the engine's rigid fit (SceneOfInstance). The
// scene model repeats the two-robot Model's arithmetic for a segment, so the adaptive integrator
// takes the same steps (on x86-64 the numbers are the same to the bit); a difference of one
// rounding could change one of its step decisions and the results by about its tolerance.
TEST(SpringDamperScene, TwoEqualRobotsAgreeWithThePapersPath) {
  Instance stretched = Paper(400, 30);
  stretched.b_start += Vec2(3, -4);  // |AB| != l: the springs start stretched
  const std::map<std::string, double> variants[] = {
      {},
      {{"max_acceleration", 0.05}, {"shared_speed_limit", 1.0}},
      {{"stiffness", 10.0}, {"damping", 0.5}, {"mass", 0.3}, {"admittance", 0.01}}};
  const std::string library = Registry().Require(LADDER_KIND_WORLD, "spring_damper").path;
  for (const bool fit : {false, true}) {
    for (const Instance& instance : {Paper(), stretched}) {
      for (const auto& params : variants) {
        testing::WorldUnderTest paper(library, params);
        SceneWorldUnderTest scene(Registry(), kWorld, params);
        Scene s = SceneOf(instance);
        if (!fit) {  // as the two-robot Model places the ladder
          const Vec2 between = instance.b_start - instance.a_start;
          s.start_pose = Pose{0.5 * (instance.a_start + instance.b_start),
                              std::atan2(between.y(), between.x())};
        }
        ladder_world_state a = paper.Reset(instance);
        SceneWorldResult b = scene.Reset(s);
        EXPECT_EQ(b.contact, -1);
        for (int step = 0; step <= 300; ++step) {
          for (int r = 0; r < 2; ++r) {
            const Vec2 pairs[4][2] = {{ToVec2(a.position[r]), b.position[r]},
                                      {ToVec2(a.ladder_end[r]), b.attachment[r]},
                                      {ToVec2(a.spring[r]), b.spring[r]},
                                      {ToVec2(a.force[r]), b.force[r]}};
            for (const auto& [want, got] : pairs) {
              ASSERT_LE((got - want).norm(), 1e-9 * std::max(1.0, want.norm()))
                  << "step " << step << " robot " << r << (fit ? " rigid fit" : "");
            }
          }
          // The pose: the segment's centre between its ends, along them.
          const Vec2 e0 = ToVec2(a.ladder_end[0]), e1 = ToVec2(a.ladder_end[1]);
          ASSERT_LE((b.payload.position - 0.5 * (e0 + e1)).norm(), 1e-9 * instance.ladder_length);
          ASSERT_LE(AngleGap(b.payload.theta, std::atan2(e1.y() - e0.y(), e1.x() - e0.x())), 1e-9);
          if (step == 300) break;
          // The same commands for both: the paper's robots towards their goals, at 1.2 v.
          const Vec2 ca = 1.2 * (instance.a_goal - ToVec2(a.position[0])).normalized();
          const Vec2 cb = 1.2 * (instance.b_goal - ToVec2(a.position[1])).normalized();
          a = paper.Step(ca, cb);
          b = scene.Step({ca, cb});
        }
      }
    }
  }
}

// (b) Rotating and translating the whole scene (start, goal, commands) moves the results by the
// same rigid motion. The moved scene's numbers differ from the first's by roundings, which can
// change a step decision of the adaptive integrator and the results by about its tolerance (per
// step, absolute plus relative to coordinates of up to 1500 here): to 1e-9 when the integrator is
// asked for 1e-12, and to 1e-7 at the default 1e-9 (measured: 7e-11 and 1e-8).
TEST(SpringDamperScene, ARigidMotionOfTheSceneMovesTheResultsAlike) {
  const Scene s = Quadrilateral();
  for (const auto& [tolerance, bound] : {std::pair{1e-12, 1e-9}, {1e-9, 1e-7}}) {
    for (const Motion& motion :
         {Motion{2.1, Vec2(-1234.5, 678.9)}, Motion{-0.7, Vec2(0.25, -40)}}) {
      Scene moved = s;
      for (size_t i = 0; i < s.robot_count(); ++i) {
        moved.start[i] = motion.Point(s.start[i]);
        moved.goal[i] = motion.Point(s.goal[i]);
      }
      moved.start_pose = motion.Of(s.start_pose);
      moved.goal_pose = motion.Of(s.goal_pose);
      const std::map<std::string, double> params = {{"max_acceleration", 0.2},
                                                    {"tolerance", tolerance}};
      SceneWorldUnderTest w0(Registry(), kWorld, params), w1(Registry(), kWorld, params);
      SceneWorldResult r0 = w0.Reset(s), r1 = w1.Reset(moved);
      for (int step = 0; step <= 300; ++step) {
        double worst = 0.0;
        for (size_t i = 0; i < s.robot_count(); ++i) {
          worst = std::max({worst, (r1.position[i] - motion.Point(r0.position[i])).norm(),
                            (r1.attachment[i] - motion.Point(r0.attachment[i])).norm(),
                            (r1.spring[i] - motion.Rotate(r0.spring[i])).norm(),
                            (r1.force[i] - motion.Rotate(r0.force[i])).norm()});
        }
        worst = std::max({worst, (r1.payload.position - motion.Of(r0.payload).position).norm(),
                          AngleGap(r1.payload.theta, r0.payload.theta + motion.phi)});
        ASSERT_LE(worst, bound) << "step " << step << " phi " << motion.phi << " tolerance "
                                << tolerance;
        if (step == 300) break;
        const std::vector<Vec2> c0 = TowardsGoals(s, r0, 1.5);
        std::vector<Vec2> c1;
        c1.reserve(c0.size());
        for (const Vec2& v : c0) c1.push_back(motion.Rotate(v));
        r0 = w0.Step(c0);
        r1 = w1.Step(c1);
      }
    }
  }
}

// (c) Relabelling the robots (attachment points, robots, starts, goals and commands together)
// relabels the results; the payload's pose is the same. The model sums over the robots in an order
// of their attachment points, so this holds to the bit; the test asks for 1e-9.
TEST(SpringDamperScene, RelabellingTheRobotsRelabelsTheResults) {
  const Scene s = Quadrilateral();
  const size_t perm[4] = {2, 0, 3, 1};  // new robot j is old robot perm[j]
  Scene p = s;
  for (size_t j = 0; j < 4; ++j) {
    p.attachment[j] = s.attachment[perm[j]];
    p.robots[j] = s.robots[perm[j]];
    p.start[j] = s.start[perm[j]];
    p.goal[j] = s.goal[perm[j]];
  }
  for (const double shared : {0.0, 1.0}) {
    const std::map<std::string, double> params = {{"shared_speed_limit", shared}};
    SceneWorldUnderTest w0(Registry(), kWorld, params), w1(Registry(), kWorld, params);
    SceneWorldResult r0 = w0.Reset(s), r1 = w1.Reset(p);
    for (int step = 0; step <= 300; ++step) {
      for (size_t j = 0; j < 4; ++j) {
        const size_t i = perm[j];
        ASSERT_LE((r1.position[j] - r0.position[i]).norm(), 1e-9) << step;
        ASSERT_LE((r1.attachment[j] - r0.attachment[i]).norm(), 1e-9) << step;
        ASSERT_LE((r1.spring[j] - r0.spring[i]).norm(), 1e-9) << step;
        ASSERT_LE((r1.force[j] - r0.force[i]).norm(), 1e-9) << step;
      }
      ASSERT_LE((r1.payload.position - r0.payload.position).norm(), 1e-9) << step;
      ASSERT_LE(AngleGap(r1.payload.theta, r0.payload.theta), 1e-9) << step;
      if (step == 300) break;
      const std::vector<Vec2> c0 = TowardsGoals(s, r0, 1.5);
      std::vector<Vec2> c1(4);
      for (size_t j = 0; j < 4; ++j) c1[j] = c0[perm[j]];
      r0 = w0.Step(c0);
      r1 = w1.Step(c1);
    }
  }
}

// (d) From rest, with relaxed springs and zero commands, nothing moves.
TEST(SpringDamperScene, AtRestWithZeroCommandsNothingMoves) {
  Scene s;
  const int n = 5;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * std::numbers::pi * i / n;
    s.attachment.emplace_back(60.0 * Vec2(std::cos(a), std::sin(a)) + Vec2(7, -3));
    s.robots.push_back(Robot(0.5 + 0.2 * i, i % 2 == 0 ? kInf : 0.1 * (i + 1)));
  }
  s.start_pose = Pose{Vec2(-20, 35), -2.5};
  s.goal_pose = Pose{Vec2(200, 35), 0.5};
  for (int i = 0; i < n; ++i) {
    s.start.push_back(ladder::Place(s.start_pose, s.attachment[i]));
    s.goal.push_back(ladder::Place(s.goal_pose, s.attachment[i]));
  }
  SceneWorldUnderTest w(Registry(), kWorld);
  SceneWorldResult r = w.Reset(WithDiameter(s));
  EXPECT_EQ(r.contact, -1);
  EXPECT_LE((r.payload.position - s.start_pose.position).norm(), 1e-12);
  EXPECT_LE(AngleGap(r.payload.theta, s.start_pose.theta), 1e-12);
  for (int step = 0; step < 100; ++step) {
    r = w.Step(std::vector<Vec2>(n, Vec2::Zero()));
    for (int i = 0; i < n; ++i) {
      ASSERT_LE((r.position[i] - s.start[i]).norm(), 1e-9) << "step " << step << " robot " << i;
      ASSERT_LE((r.attachment[i] - s.start[i]).norm(), 1e-9) << "step " << step << " robot " << i;
      ASSERT_LE(r.force[i].norm(), 1e-9) << "step " << step << " robot " << i;
    }
    ASSERT_LE((r.payload.position - s.start_pose.position).norm(), 1e-9) << step;
    ASSERT_LE(AngleGap(r.payload.theta, s.start_pose.theta), 1e-9) << step;
  }
}

// (e) The payload is rigid: the distances between its attachment points are the body's, and each
// reported spring is attachment - position.
TEST(SpringDamperScene, ThePayloadStaysRigid) {
  const Scene s = Quadrilateral();
  SceneWorldUnderTest w(Registry(), kWorld,
                        {{"stiffness", 0.2}, {"damping", 0.1}, {"admittance", 0.5}});
  SceneWorldResult r = w.Reset(s);
  double worst = 0.0;
  for (int step = 0; step <= 400; ++step) {
    for (size_t i = 0; i < s.robot_count(); ++i) {
      for (size_t j = i + 1; j < s.robot_count(); ++j) {
        const double want = (s.attachment[j] - s.attachment[i]).norm();
        worst = std::max(worst, std::abs((r.attachment[j] - r.attachment[i]).norm() - want));
      }
      EXPECT_LE((r.attachment[i] - ladder::Place(r.payload, s.attachment[i])).norm(), 1e-9);
      EXPECT_EQ(r.spring[i], Vec2(r.attachment[i] - r.position[i]));
    }
    ASSERT_LE(worst, 1e-9) << "step " << step;
    if (step == 400) break;
    r = w.Step(TowardsGoals(s, r, 2.0));
  }
}

// (f) Every robot keeps its own speed limit, and its own acceleration limit (the scene's, or the
// plugin's max_acceleration when the scene gives none), alone or with the shared speed limit; and
// commands that ask too much drive each robot to its own limit.
TEST(SpringDamperScene, EveryRobotKeepsItsOwnLimits) {
  const Scene s = Quadrilateral();
  const double plugin_accel = 0.2;
  for (const double shared : {0.0, 1.0}) {
    SceneWorldUnderTest w(Registry(), kWorld,
                          {{"max_acceleration", plugin_accel}, {"shared_speed_limit", shared}});
    SceneWorldResult r = w.Reset(s);
    std::vector<Vec2> previous = r.position, displacement(s.robot_count(), Vec2::Zero());
    std::vector<double> fastest(s.robot_count(), 0.0);
    for (int step = 0; step < 300; ++step) {
      r = w.Step(TowardsGoals(s, r, 3.0));
      for (size_t i = 0; i < s.robot_count(); ++i) {
        const double v = s.robots[i].max_speed;
        const double a =
            std::isfinite(s.robots[i].max_accel) ? s.robots[i].max_accel : plugin_accel;
        const Vec2 moved = r.position[i] - previous[i];
        // The velocity is within v_i throughout the step, so is the mean velocity; and it changes
        // by at most a_i dt over any dt, so does the mean velocity between two steps.
        EXPECT_LE(moved.norm(), v * s.dt * (1 + 1e-12)) << "step " << step << " robot " << i;
        EXPECT_LE((moved - displacement[i]).norm(), a * s.dt * s.dt * (1 + 1e-9) + 1e-12)
            << "step " << step << " robot " << i;
        fastest[i] = std::max(fastest[i], moved.norm() / s.dt);
        displacement[i] = moved;
        previous[i] = r.position[i];
      }
    }
    if (shared == 0.0) {
      for (size_t i = 0; i < s.robot_count(); ++i) {
        EXPECT_GT(fastest[i], 0.999 * s.robots[i].max_speed) << "robot " << i;
      }
    }
  }
}

TEST(SpringDamperScene, WithoutDampingAndWithRobotsAtRestEnergyIsConserved) {
  gsl_set_error_handler_off();
  Parameters p;
  p.damping = 0.0;
  p.admittance = 0.0;
  p.tolerance = 1e-11;
  SceneModel m(p);
  const SceneC c(Quadrilateral());
  m.Reset(SceneView(c.c()));
  m.mutable_payload().velocity = Vec2(0.3, -0.2);
  m.mutable_payload().angular_velocity = 0.01;
  const double e0 = m.Energy();
  ASSERT_GT(e0, 0.01);
  double worst = 0.0;
  for (int step = 0; step < 500; ++step) {
    m.Step(CommandArray(std::vector<Vec2>(4, Vec2::Zero())).view());
    worst = std::max(worst, std::abs(m.Energy() - e0) / e0);
  }
  EXPECT_LT(worst, 1e-6) << "relative energy drift over 500 steps";
}

TEST(SpringDamperScene, WrongNumbersOfCommandsAndDegenerateScenesAreRefused) {
  SceneModel m{Parameters{}};
  Scene s = Quadrilateral();
  const SceneC c(s);
  m.Reset(SceneView(c.c()));
  const CommandArray three(std::vector<Vec2>(3, Vec2::Zero()));
  EXPECT_THROW(m.Step(three.view()), std::invalid_argument);
  s.attachment.assign(4, Vec2(1, 2));
  s = WithDiameter(s);  // 0: the points coincide
  const SceneC coincident(s);
  EXPECT_THROW(m.Reset(SceneView(coincident.c())), std::invalid_argument);
  const CommandArray four(std::vector<Vec2>(4, Vec2::Zero()));
  EXPECT_THROW(m.Step(four.view()), std::logic_error);  // no half-reset model
  // Through the library an error is a message, not a crash.
  SceneWorldUnderTest w(Registry(), kWorld);
  EXPECT_THROW(w.Reset(s), std::runtime_error);
}

}  // namespace
}  // namespace ladder::spring_damper
