// The scene model (docs/scenes.md): what a scene needs of its plugins, the paper's instance as a
// scene, BuildScene's checks, the host's queries, and the collision test against a brute-force
// check of its own (sampled points of the payload and the robot discs, inside tests written here).
#include "scene_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "error.h"
#include "instance.h"
#include "plugin_harness.h"
#include "scene_geometry.h"
#include "simulation.h"

namespace ladder {
namespace {

constexpr double kPi = 3.141592653589793238462643383279502884;

SceneSpec Triangle() {
  SceneSpec spec;
  spec.given = true;
  spec.payload = {Vec2(0, 0), Vec2(100, 0), Vec2(50, 80)};
  spec.has_start_pose = spec.has_goal_pose = true;
  spec.start_pose = Pose{Vec2(0, 0), 0.0};
  spec.goal_pose = Pose{Vec2(400, 0), kPi / 6};
  return spec;
}

std::string ErrorOf(const SceneSpec& spec) {
  try {
    BuildScene(spec, nullptr, 1.0);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Scene, ThePapersInstanceNeedsNothingAndEveryGeneralisationItsBit) {
  const Instance paper = PaperFamilyInstance(400, 45, 100, 10, 1, 1);
  const Scene scene = SceneOfInstance(paper);
  EXPECT_EQ(scene.Needs(), 0u);
  ASSERT_EQ(scene.robot_count(), 2u);
  EXPECT_EQ(scene.start[0], paper.a_start);
  EXPECT_EQ(scene.goal[1], paper.b_goal);
  EXPECT_EQ(scene.reference_length, 100.0);
  EXPECT_EQ(scene.attachment[0], Vec2(-50, 0));
  // The payload's start pose places the ends on the robots (to rounding).
  EXPECT_LT((Place(scene.start_pose, scene.attachment[0]) - paper.a_start).norm(), 1e-12);

  Scene more = BuildScene(Triangle(), nullptr, 1.0);
  EXPECT_EQ(more.Needs(), static_cast<uint32_t>(LADDER_SCENE_MANY_ROBOTS));
  SceneSpec unequal;
  unequal.given = true;
  unequal.payload = {Vec2(-50, 0), Vec2(50, 0)};
  unequal.has_start_pose = unequal.has_goal_pose = true;
  unequal.goal_pose = Pose{Vec2(300, 0), 1.0};
  unequal.max_speeds = {1.0, 0.5};
  EXPECT_EQ(BuildScene(unequal, nullptr, 1.0).Needs(),
            static_cast<uint32_t>(LADDER_SCENE_UNEQUAL_ROBOTS));
  unequal.max_speeds.clear();
  unequal.robot_radii = {10, 10};
  EXPECT_EQ(BuildScene(unequal, nullptr, 1.0).Needs(), 0u);
  unequal.bounds_min = Vec2(-1000, -1000);
  unequal.bounds_max = Vec2(1000, 1000);
  unequal.has_bounds = true;
  EXPECT_EQ(BuildScene(unequal, nullptr, 1.0).Needs(),
            static_cast<uint32_t>(LADDER_SCENE_OBSTACLES));
  EXPECT_EQ(SceneNeedsText(LADDER_SCENE_MANY_ROBOTS | LADDER_SCENE_OBSTACLES),
            "more than two robots and obstacles or workspace bounds");
}

TEST(Scene, StartAndGoalAreThePosesOrCongruentPoints) {
  const Scene scene = BuildScene(Triangle(), nullptr, 1.0);
  EXPECT_EQ(scene.reference_length, 100.0);  // the diameter: the longest of the three sides
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_LT((scene.goal[i] - Place(Pose{Vec2(400, 0), kPi / 6}, scene.attachment[i])).norm(),
              1e-12);
  }
  SceneSpec points = Triangle();
  points.has_goal_pose = false;
  points.goal_points = scene.goal;
  const Scene same = BuildScene(points, nullptr, 1.0);
  EXPECT_EQ(same.goal, scene.goal);
  EXPECT_NEAR(same.goal_pose.theta, kPi / 6, 1e-12);

  points.goal_points[2] += Vec2(0, 1e-3);  // 1e-3 off: beyond 1e-6 of the diameter (100)
  EXPECT_NE(ErrorOf(points).find("goal_points are not congruent with the payload: point "),
            std::string::npos)
      << ErrorOf(points);
  points.goal_points.pop_back();
  EXPECT_NE(ErrorOf(points).find("goal_points has 2 points but the payload has 3"),
            std::string::npos);
  SceneSpec both = Triangle();
  both.start_points = scene.start;
  EXPECT_NE(ErrorOf(both).find("gives both start and start_points"), std::string::npos);
  SceneSpec none = Triangle();
  none.has_start_pose = false;
  EXPECT_NE(ErrorOf(none).find("gives no start"), std::string::npos);
  SceneSpec speeds = Triangle();
  speeds.max_speeds = {1, 2};
  EXPECT_NE(ErrorOf(speeds).find("max_speeds has 2 values but the payload has 3"),
            std::string::npos);
}

TEST(Scene, APayloadTooSmallOrTooLargeForDoublesIsRefused) {
  // The triangle's diameter is 100: scaled by these it is 1e-198, 1e-101, 1e101 and 1e202.
  for (const double size : {1e-200, 1e-103, 1e99, 1e200}) {
    SceneSpec spec = Triangle();
    for (Vec2& q : spec.payload) q *= size;
    EXPECT_NE(ErrorOf(spec).find("the payload's diameter (the largest distance between two of its "
                                 "points) is "),
              std::string::npos)
        << size << ": " << ErrorOf(spec);
  }
  SceneSpec fine = Triangle();  // scaled whole, speeds included, it is as good as ever
  for (Vec2& q : fine.payload) q *= 1e-90;
  fine.goal_pose.position *= 1e-90;
  fine.max_speed = 1e-90;
  EXPECT_EQ(ErrorOf(fine), "(no error)");
}

TEST(Scene, AStartOrGoalInCollisionIsRefusedNamingThePart) {
  SceneSpec spec = Triangle();
  spec.obstacles = {{Vec2(40, 20), Vec2(60, 20), Vec2(50, 40)}};  // inside the triangle
  EXPECT_NE(ErrorOf(spec).find("the scene's start is in collision: the payload meets obstacle 0"),
            std::string::npos)
      << ErrorOf(spec);
  spec.obstacles = {{Vec2(395, -5), Vec2(405, -5), Vec2(400, 5)}};  // under robot 0's goal
  EXPECT_NE(ErrorOf(spec).find("the scene's goal is in collision: robot 0 meets obstacle 0"),
            std::string::npos)
      << ErrorOf(spec);
  spec.obstacles.clear();
  spec.has_bounds = true;
  spec.bounds_min = Vec2(-20, -20);
  spec.bounds_max = Vec2(300, 300);
  EXPECT_NE(ErrorOf(spec).find("the scene's goal is in collision: robot 0 meets the workspace "
                               "bounds"),
            std::string::npos)
      << ErrorOf(spec);
}

// A brute-force collision check, independent of FindCollision: points sampled densely on the
// robot discs and over the payload (its edges, and for a polygon its inside), each tested against
// each obstacle by the even-odd rule and a distance to the edges written here.
double EdgeDistance(const Vec2& p, const std::vector<Vec2>& poly) {
  double best = 1e300;
  for (size_t i = 0; i < poly.size(); ++i) {
    const Vec2 &a = poly[i], &b = poly[(i + 1) % poly.size()];
    const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    best = std::min(best, (p - (a + t * (b - a))).norm());
  }
  return best;
}
bool EvenOdd(const Vec2& p, const std::vector<Vec2>& poly) {
  int crossings = 0;
  for (size_t i = 0; i < poly.size(); ++i) {
    const Vec2 &a = poly[i], &b = poly[(i + 1) % poly.size()];
    if ((a.y() > p.y()) == (b.y() > p.y())) continue;
    const double x = a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
    if (x > p.x()) ++crossings;
  }
  return crossings % 2 == 1;
}
// The deepest a sampled point of the state reaches into an obstacle (0 when none is inside).
double SampledDepth(const Scene& scene, const std::vector<Vec2>& robots,
                    const std::vector<Vec2>& payload) {
  std::vector<Vec2> samples;
  const size_t n = payload.size();
  for (size_t i = 0; i < n; ++i) {
    const double r = scene.robots[i].radius;
    for (int k = 0; k < 64; ++k) {
      for (double f : {0.25, 0.5, 0.75, 1.0}) {
        const double a = 2 * kPi * k / 64;
        samples.emplace_back(robots[i] + f * r * Vec2(std::cos(a), std::sin(a)));
      }
    }
    samples.push_back(robots[i]);
  }
  const size_t edges = n == 2 ? 1 : n;
  for (size_t i = 0; i < edges; ++i) {
    const Vec2 &a = payload[i], &b = payload[(i + 1) % n];
    for (int k = 0; k <= 400; ++k) samples.emplace_back(a + (b - a) * (k / 400.0));
  }
  if (n >= 3) {  // the inside: points between the centroid and the edges
    Vec2 c = Vec2::Zero();
    for (const Vec2& q : payload) c += q / static_cast<double>(n);
    for (const Vec2& e :
         std::vector<Vec2>(samples.end() - 401 * static_cast<long>(edges), samples.end())) {
      for (double f : {0.2, 0.4, 0.6, 0.8}) samples.emplace_back(c + f * (e - c));
    }
  }
  double depth = 0.0;
  for (const auto& o : scene.obstacles) {
    for (const Vec2& p : samples) {
      if (EvenOdd(p, o)) depth = std::max(depth, EdgeDistance(p, o));
    }
  }
  return depth;
}

TEST(Scene, CollisionIsReportedExactlyWhenABruteForceCheckFindsAnOverlap) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int hits = 0, misses = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const size_t n = 2 + trial % 5;
    Scene scene;
    for (size_t i = 0; i < n; ++i) {  // a convex payload: points on a circle, in order
      const double a = 2 * kPi * (static_cast<double>(i) + 0.3 * u(rng)) / static_cast<double>(n);
      scene.attachment.emplace_back(40 * std::cos(a), 40 * std::sin(a));
      scene.robots.push_back(RobotSpec{1.0, HUGE_VAL, 3.0 + 2.0 * u(rng)});
    }
    const Pose pose{Vec2(60 * u(rng), 60 * u(rng)), kPi * u(rng)};
    std::vector<Vec2> placed;
    for (const Vec2& q : scene.attachment) placed.push_back(Place(pose, q));
    const Vec2 centre(60 * u(rng), 60 * u(rng));
    const double size = 5 + 20 * (1 + u(rng));
    scene.obstacles = {{centre + Vec2(-size, -size), centre + Vec2(size, -0.5 * size),
                        centre + Vec2(0.3 * size, size)}};
    scene.contact_tolerance = 1e-9;
    const double depth = SampledDepth(scene, placed, placed);
    const bool found = FindCollision(scene, placed, placed).has_value();
    // The samples are 0.1 to 0.6 apart; away from that margin the two must agree.
    if (depth > 1.0) {
      EXPECT_TRUE(found) << "trial " << trial << ": sampled depth " << depth;
      ++hits;
    } else if (depth == 0.0 && Clearance(scene, placed, placed) > 1.0) {
      EXPECT_FALSE(found) << "trial " << trial;
      ++misses;
    }
  }
  EXPECT_GT(hits, 50);
  EXPECT_GT(misses, 50);
}

TEST(Scene, ContactWithoutOverlapIsNoCollision) {
  Scene scene;
  scene.attachment = {Vec2(0, 0), Vec2(10, 0)};
  scene.robots = {RobotSpec{1, HUGE_VAL, 1.0}, RobotSpec{1, HUGE_VAL, 1.0}};
  scene.obstacles = {{Vec2(-5, 1), Vec2(15, 1), Vec2(5, 9)}};  // its base touches the robots
  const std::vector<Vec2> at = {Vec2(0, 0), Vec2(10, 0)};
  EXPECT_FALSE(FindCollision(scene, at, at));
  EXPECT_EQ(Clearance(scene, at, at), 0.0);
  const std::vector<Vec2> up = {Vec2(0, 1e-3), Vec2(10, 1e-3)};
  ASSERT_TRUE(FindCollision(scene, up, up));
  EXPECT_EQ(FindCollision(scene, up, up)->part, 0u);
  EXPECT_EQ(FindCollision(scene, up, up)->with, "obstacle 0");
  // The segment crossing the obstacle with robots of radius 0 outside it: the payload.
  scene.robots = {RobotSpec{1, HUGE_VAL, 0.0}, RobotSpec{1, HUGE_VAL, 0.0}};
  const std::vector<Vec2> across = {Vec2(5, -1), Vec2(5, 20)};
  ASSERT_TRUE(FindCollision(scene, across, across));
  EXPECT_EQ(FindCollision(scene, across, across)->part, 2u);
  EXPECT_EQ(PartName(scene, 2), "the payload");
}

TEST(Scene, DistanceAndRayQueriesMeasureToObstaclesAndBounds) {
  Scene scene;
  scene.attachment = {Vec2(0, 0), Vec2(1, 0)};
  EXPECT_EQ(SceneDistance(scene, Vec2(3, 4)), HUGE_VAL);
  EXPECT_EQ(SceneRay(scene, Vec2(3, 4), Vec2(1, 0), 50.0), 50.0);
  scene.has_bounds = true;
  scene.bounds_min = Vec2(0, 0);
  scene.bounds_max = Vec2(100, 50);
  scene.obstacles = {{Vec2(60, 10), Vec2(80, 10), Vec2(80, 30), Vec2(60, 30)}};
  EXPECT_DOUBLE_EQ(SceneDistance(scene, Vec2(10, 20)), 10.0);   // the left bound
  EXPECT_DOUBLE_EQ(SceneDistance(scene, Vec2(55, 20)), 5.0);    // the square
  EXPECT_DOUBLE_EQ(SceneDistance(scene, Vec2(70, 20)), -10.0);  // inside it
  EXPECT_DOUBLE_EQ(SceneDistance(scene, Vec2(-2, 20)), -2.0);   // out of bounds
  EXPECT_DOUBLE_EQ(SceneRay(scene, Vec2(10, 20), Vec2(5, 0), 1e9), 50.0);
  EXPECT_DOUBLE_EQ(SceneRay(scene, Vec2(10, 20), Vec2(-1, 0), 1e9), 10.0);
  EXPECT_DOUBLE_EQ(SceneRay(scene, Vec2(10, 20), Vec2(0, 1), 7.0), 7.0);
  EXPECT_DOUBLE_EQ(SceneRay(scene, Vec2(70, 5), Vec2(0, 1), 1e9), 5.0);
}

// Runs of scenes through fixture plugins with scene functions only.
class SceneRunTest : public ::testing::Test {
 protected:
  static const PluginRegistry& registry() {
    return testing::RegistryOf(std::string(LADDER_FIXTURE_ROOT) + "/plugins");
  }
  static RunMetrics Run(const Scene& scene, const std::string& world = "scene_world",
                        const std::string& controller = "scene_controller",
                        ParamArguments world_values = {}, ParamArguments controller_values = {}) {
    const PluginInfo& w = registry().Require(LADDER_KIND_WORLD, world);
    const PluginInfo& c = registry().Require(LADDER_KIND_CONTROLLER, controller);
    if (world_values.numbers.empty()) world_values.numbers = w.DefaultValues();
    if (controller_values.numbers.empty()) controller_values.numbers = c.DefaultValues();
    world_values.texts.resize(world_values.numbers.size());
    controller_values.texts.resize(controller_values.numbers.size());
    return SimulateScene(w, world_values, c, controller_values, scene,
                         SimulationOptions{0.5, 10000});
  }
};

TEST_F(SceneRunTest, EachRobotReachesItsGoalAtItsOwnSpeed) {
  SceneSpec spec = Triangle();
  spec.max_speeds = {1.0, 0.5, 2.0};
  spec.goal_pose = Pose{Vec2(400, 0), 0.0};  // a translation by 400
  const Scene scene = BuildScene(spec, nullptr, 1.0);
  const RunMetrics m = Run(scene);
  EXPECT_EQ(m.status, RunStatus::kReached) << m.error;
  // The slowest robot is within the tolerance 0.5 of its goal after 399.5 / 0.5 steps.
  EXPECT_EQ(m.steps, 799);
  ASSERT_EQ(m.path_length.size(), 3u);
  const double travelled[] = {400.0, 399.5, 400.0};
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(m.path_length[i], travelled[i], 1e-9);
    EXPECT_LE(m.final_error[i], 0.5);
  }
  EXPECT_EQ(m.path_length_a, m.path_length[0]);
  EXPECT_EQ(m.clearance, HUGE_VAL);
}

TEST_F(SceneRunTest, AnObstacleOnTheWayEndsTheRunAsACollisionAtTheStateThatMeetsIt) {
  SceneSpec spec = Triangle();
  spec.goal_pose = Pose{Vec2(400, 0), 0.0};
  spec.obstacles = {{Vec2(200, -100), Vec2(210, -100), Vec2(210, -5), Vec2(200, -5)}};
  const Scene scene = BuildScene(spec, nullptr, 1.0);
  const RunMetrics m = Run(scene);
  EXPECT_EQ(m.status, RunStatus::kCollision);
  // Robot 1 (radius 10, centre (100 + t, 0)) first overlaps the obstacle's corner (200, -5) when
  // (200 - x)^2 + 25 < 100, x > 191.34: at t = 92.
  EXPECT_EQ(m.collision_step, 92);
  EXPECT_EQ(m.collision_part, "robot 1");
  EXPECT_EQ(m.steps, 92);
  EXPECT_EQ(m.error, "robot 1 met obstacle 0 at step 92");
  EXPECT_EQ(m.clearance, 0.0);
}

TEST_F(SceneRunTest, AContactTheWorldReportsEndsTheRunToo) {
  const Scene scene = BuildScene(Triangle(), nullptr, 1.0);
  ParamArguments world;
  world.numbers = {7.0, 3.0};  // contact at step 7 of part 3: the payload
  const RunMetrics m = Run(scene, "scene_world", "scene_controller", world);
  EXPECT_EQ(m.status, RunStatus::kCollision);
  EXPECT_EQ(m.collision_step, 7);
  EXPECT_EQ(m.collision_part, "the payload");
}

TEST_F(SceneRunTest, TheHostAnswersTheControllersQueries) {
  SceneSpec spec = Triangle();
  spec.has_bounds = true;
  spec.bounds_min = Vec2(-100, -50);
  spec.bounds_max = Vec2(600, 400);
  const Scene scene = BuildScene(spec, nullptr, 1.0);
  ParamArguments probe;
  probe.numbers = {1.0};
  const RunMetrics m = Run(scene, "scene_world", "scene_controller", {}, probe);
  EXPECT_EQ(m.status, RunStatus::kReached) << m.error;
  EXPECT_GT(m.clearance, 0.0);
  EXPECT_LT(m.clearance, 50.0);
}

TEST_F(SceneRunTest, APluginThatCannotHandleTheSceneIsRefusedSayingWhatItLacks) {
  SceneSpec spec = Triangle();
  spec.robot_radii = {10, 5, 10};
  const Scene scene = BuildScene(spec, nullptr, 1.0);
  const RunMetrics many = Run(scene, "scene_world", "many_only");
  EXPECT_EQ(many.status, RunStatus::kError);
  EXPECT_EQ(many.error,
            "controller 'many_only' does not declare that it handles robots of different "
            "capabilities, which this scene has; choose a controller that does ('ladder "
            "plugins' lists the scenes each handles beyond the paper's)");
  const RunMetrics paper = Run(scene, "kinematic", "scene_controller");
  EXPECT_EQ(paper.status, RunStatus::kError);
  EXPECT_NE(paper.error.find("world 'kinematic' handles only the paper's scene"), std::string::npos)
      << paper.error;
}

TEST_F(SceneRunTest, AWorldThatRequiresAccelerationsGetsEachRobotsOwn) {
  SceneSpec spec = Triangle();
  spec.goal_pose = Pose{Vec2(400, 0), 0.0};
  const Scene without = BuildScene(spec, nullptr, 1.0);
  const RunMetrics refused = Run(without, "accel_world");
  EXPECT_EQ(refused.status, RunStatus::kError);
  EXPECT_NE(refused.error.find("world 'accel_world' requires every robot's max acceleration, but "
                               "no robot has one"),
            std::string::npos)
      << refused.error;

  spec.max_accels = {0.05, 0.1, 0.2};
  const Scene scene = BuildScene(spec, nullptr, 1.0);
  const PluginInfo& w = registry().Require(LADDER_KIND_WORLD, "accel_world");
  const PluginInfo& c = registry().Require(LADDER_KIND_CONTROLLER, "scene_controller");
  ParamArguments wv{w.DefaultValues(), {}}, cv{c.DefaultValues(), {}};
  wv.texts.resize(wv.numbers.size());
  cv.texts.resize(cv.numbers.size());
  std::vector<SceneSample> samples;
  SimulateScene(w, wv, c, cv, scene, SimulationOptions{0.5, 2000}, nullptr, &samples);
  ASSERT_GT(samples.size(), 3u);
  // Each robot's velocity changes by at most its own a_i dt per step, and by exactly that on the
  // first step from rest (the limit is the robot's, not a shared one).
  for (size_t i = 0; i < 3; ++i) {
    Vec2 before = Vec2::Zero();
    for (size_t k = 0; k + 1 < samples.size(); ++k) {
      const Vec2 v = samples[k + 1].position[i] - samples[k].position[i];
      EXPECT_LE((v - before).norm(), spec.max_accels[i] * (1 + 1e-12)) << i << " " << k;
      if (k == 0) {
        EXPECT_NEAR(v.norm(), spec.max_accels[i], 1e-12) << i;
      }
      before = v;
    }
  }
}

TEST_F(SceneRunTest, PaperPluginsRunAPaperShapedSceneThroughTheirOwnFunctions) {
  // The kinematic world and go_to_goal controller have only the paper's functions; a scene of
  // two equal robots in the empty plane is the paper's instance, so they run it.
  const Scene scene = SceneOfInstance(PaperFamilyInstance(300, 30, 100, 10, 1, 1));
  const RunMetrics mixed = Run(scene, "kinematic", "scene_controller");
  EXPECT_EQ(mixed.status, RunStatus::kReached) << mixed.error;
  const RunMetrics paper = Run(scene, "scene_world", "go_to_goal");
  EXPECT_EQ(paper.status, RunStatus::kReached) << paper.error;
  EXPECT_EQ(mixed.steps, paper.steps);
}

}  // namespace
}  // namespace ladder
