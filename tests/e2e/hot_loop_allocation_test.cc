// The step loop allocates nothing: the number of heap allocations of a run must not depend on
// how many steps it takes. Counts every operator new of the process, plugins included.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include "instance.h"
#include "plugin_harness.h"
#include "pose_query.h"
#include "scene_model.h"
#include "simulation.h"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}

namespace ladder {
namespace {

long AllocationsOfRun(const PluginRegistry& registry, const char* controller, double L) {
  const PluginInfo& w = registry.Require(LADDER_KIND_WORLD, "ideal_spring");
  const PluginInfo& c = registry.Require(LADDER_KIND_CONTROLLER, controller);
  const std::vector<double> wv = testing::ParamVector(w), cv = testing::ParamVector(c);
  const Instance instance = PaperFamilyInstance(L, 20, 100, 10, 1, 1);
  const long before = g_allocations.load();
  const RunMetrics m = Simulate(w, wv, c, cv, instance, SimulationOptions{});
  const long after = g_allocations.load();
  EXPECT_EQ(m.status, RunStatus::kReached);
  EXPECT_GT(m.steps, L - 1);
  return after - before;
}

TEST(HotLoop, AllocationsDoNotGrowWithTheNumberOfSteps) {
  PluginRegistry registry;
  registry.Scan({LADDER_PLUGIN_DIR});
  for (const char* controller : {"alg1", "alg2"}) {
    const long short_run = AllocationsOfRun(registry, controller, 200);
    const long long_run = AllocationsOfRun(registry, controller, 3000);
    EXPECT_EQ(short_run, long_run) << controller;
    // Only setup: the three plugin objects (counted through the plugins too) and a few names.
    EXPECT_GE(short_run, 3) << controller;
    EXPECT_LT(short_run, 20) << controller;
  }
}

// A run of a scene with obstacles and bounds checks every state for collisions and measures its
// clearance: that too allocates nothing per step. Three robots carry a triangle along x, past a
// wall of two obstacles beside the way, inside bounds; with goal_seeker, and with ALG1 and ALG2
// of n robots, whose scratch is sized at the first step.
long AllocationsOfSceneRun(const PluginRegistry& registry, double distance,
                           const char* controller) {
  const PluginInfo& w = registry.Require(LADDER_KIND_WORLD, "ideal_spring");
  const PluginInfo& c = registry.Require(LADDER_KIND_CONTROLLER, controller);
  const std::vector<double> wv = testing::ParamVector(w), cv = testing::ParamVector(c);
  SceneSpec spec;
  spec.given = true;
  spec.payload = {Vec2(0, 0), Vec2(100, 0), Vec2(50, 80)};
  spec.has_start_pose = spec.has_goal_pose = true;
  spec.start_pose = Pose{Vec2(0, 0), 0.0};
  spec.goal_pose = Pose{Vec2(distance, 0), 0.3};
  spec.obstacles = {{Vec2(-200, 300), Vec2(4000, 300), Vec2(4000, 340), Vec2(-200, 340)},
                    {Vec2(-200, -300), Vec2(4000, -300), Vec2(4000, -260), Vec2(-200, -260)}};
  spec.has_bounds = true;
  spec.bounds_min = Vec2(-500, -500);
  spec.bounds_max = Vec2(4500, 500);
  const Scene scene = BuildScene(spec, nullptr, 1.0);
  const long before = g_allocations.load();
  const RunMetrics m = SimulateScene(w, wv, c, cv, scene, SimulationOptions{});
  const long after = g_allocations.load();
  EXPECT_EQ(m.status, RunStatus::kReached) << m.error;
  EXPECT_GT(m.steps, distance - 1);
  EXPECT_TRUE(std::isfinite(m.clearance));
  return after - before;
}

TEST(HotLoop, ASceneRunsCollisionChecksAllocateNothingPerStep) {
  PluginRegistry registry;
  registry.Scan({LADDER_PLUGIN_DIR});
  for (const char* controller : {"goal_seeker", "alg1", "alg2"}) {
    const long short_run = AllocationsOfSceneRun(registry, 200, controller);
    const long long_run = AllocationsOfSceneRun(registry, 3000, controller);
    EXPECT_EQ(short_run, long_run) << controller;
    EXPECT_GE(short_run, 1) << controller;
  }
}

// The host's whole-pose queries (ABI 1.7), which a planner calls hundreds of thousands of times a
// plan, allocate nothing: colliding poses (whose part the run loop's check names in text) and free
// ones, checked and measured, 10 times or 10000 times, make the same number of allocations.
long AllocationsOfPoseQueries(int count) {
  SceneSpec spec;
  spec.given = true;
  spec.payload = {Vec2(0, 0), Vec2(100, 0), Vec2(50, 80)};
  spec.has_start_pose = spec.has_goal_pose = true;
  spec.start_pose = Pose{Vec2(0, 0), 0.0};
  spec.goal_pose = Pose{Vec2(400, 0), 0.3};
  spec.obstacles = {{Vec2(150, 150), Vec2(250, 150), Vec2(200, 220)}};
  spec.has_bounds = true;
  spec.bounds_min = Vec2(-300, -300);
  spec.bounds_max = Vec2(800, 400);
  const Scene scene = BuildScene(spec, nullptr, 1.0);
  const long before = g_allocations.load();
  PoseQuery query(scene);
  const ladder_pose_query* c = query.c();
  double sum = 0.0;
  int colliding = 0;
  for (int k = 0; k < count; ++k) {
    // Along a line through the obstacle and out of the bounds.
    const ladder_pose pose{-400.0 + 1200.0 * k / count, 120.0, 0.001 * k};
    colliding += c->collision(c->context, pose) >= 0 ? 1 : 0;
    sum += c->clearance(c->context, pose);
  }
  const long after = g_allocations.load();
  EXPECT_GT(colliding, count / 10);
  EXPECT_LT(colliding, count);
  EXPECT_TRUE(std::isfinite(sum));
  return after - before;
}

TEST(HotLoop, PoseQueriesAllocateNothingPerQuery) {
  EXPECT_EQ(AllocationsOfPoseQueries(10), AllocationsOfPoseQueries(10000));
}

}  // namespace
}  // namespace ladder
