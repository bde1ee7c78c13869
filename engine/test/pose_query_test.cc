// The host's whole-pose queries (plugin ABI 1.7, ladder_pose_query): the engine's own collision
// check and clearance of the payload at a pose with every robot on its attachment point, through
// the C view a plugin receives.
#include "pose_query.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "scene_model.h"

namespace ladder {
namespace {

// A triangle carried by three robots of radius 6 in a box with two walls.
Scene Walls() {
  Scene scene;
  scene.attachment = {Vec2(0, 0), Vec2(60, 0), Vec2(30, 50)};
  scene.robots.assign(3, RobotSpec{1.0, HUGE_VAL, 6.0});
  scene.start = scene.goal = scene.attachment;
  scene.reference_length = 60.0;
  scene.obstacles = {{Vec2(100, -50), Vec2(120, -50), Vec2(120, 80), Vec2(100, 80)},
                     {Vec2(200, 40), Vec2(260, 40), Vec2(230, 120)}};
  scene.has_bounds = true;
  scene.bounds_min = Vec2(-100, -100);
  scene.bounds_max = Vec2(400, 200);
  return scene;
}

std::vector<Vec2> Placed(const Scene& scene, const Pose& pose) {
  std::vector<Vec2> out;
  for (const Vec2& q : scene.attachment) out.push_back(Place(pose, q));
  return out;
}

// On random poses over the whole box (many colliding, many free), the C query answers what
// FindCollision and Clearance answer for the same state.
TEST(PoseQuery, AnswersWhatTheRunLoopsCheckAnswersAtEveryPose) {
  const Scene scene = Walls();
  PoseQuery query(scene);
  const ladder_pose_query* c = query.c();
  ASSERT_EQ(c->struct_size, sizeof(ladder_pose_query));
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> x(-120, 420), y(-120, 220), theta(-4, 4);
  int colliding = 0, free = 0;
  for (int k = 0; k < 4000; ++k) {
    const Pose pose{Vec2(x(random), y(random)), theta(random)};
    const std::vector<Vec2> placed = Placed(scene, pose);
    const std::optional<Collision> expected = FindCollision(scene, placed, placed);
    const int32_t part = c->collision(c->context, ToC(pose));
    if (expected) {
      ++colliding;
      EXPECT_EQ(part, static_cast<int32_t>(expected->part));
      EXPECT_EQ(c->clearance(c->context, ToC(pose)), 0.0);
    } else {
      ++free;
      EXPECT_EQ(part, -1);
      EXPECT_EQ(c->clearance(c->context, ToC(pose)), Clearance(scene, placed, placed));
    }
  }
  EXPECT_GT(colliding, 400);
  EXPECT_GT(free, 400);
}

// The query remembers its last pose (a planner asks for a pose's collision, then its clearance):
// whatever was asked before, in whatever order, each answer is the fresh one.
TEST(PoseQuery, AnswersDoNotDependOnWhatWasAskedBefore) {
  const Scene scene = Walls();
  PoseQuery query(scene);
  std::mt19937_64 random(11);
  std::uniform_real_distribution<double> x(-120, 420), y(-120, 220), theta(-4, 4);
  std::vector<Pose> poses;
  poses.reserve(300);
  for (int k = 0; k < 300; ++k) poses.push_back(Pose{Vec2(x(random), y(random)), theta(random)});
  for (size_t k = 0; k + 1 < poses.size(); ++k) {
    const Pose& a = poses[k];
    const Pose& b = poses[k + 1];
    PoseQuery fresh_a(scene), fresh_b(scene);
    const std::optional<size_t> hit_a = fresh_a.Collision(a);
    const double clear_b = fresh_b.Clearance(b);
    // a, then b, then a's clearance, then b's collision, then a's again.
    EXPECT_EQ(query.Collision(a), hit_a);
    EXPECT_EQ(query.Clearance(b), clear_b);
    PoseQuery again_a(scene);
    EXPECT_EQ(query.Clearance(a), again_a.Clearance(a));
    PoseQuery again_b(scene);
    EXPECT_EQ(query.Collision(b), again_b.Collision(b));
    EXPECT_EQ(query.Collision(a), hit_a);
  }
}

TEST(PoseQuery, APoseThatIsNotANumberCollidesAsThePayload) {
  const Scene scene = Walls();
  PoseQuery query(scene);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const Pose& pose :
       {Pose{Vec2(nan, 0), 0.0}, Pose{Vec2(0, HUGE_VAL), 0.0}, Pose{Vec2(0, 0), nan}}) {
    EXPECT_EQ(query.Collision(pose), std::optional<size_t>(3));
    EXPECT_EQ(query.Clearance(pose), 0.0);
  }
}

TEST(PoseQuery, TheEmptyPlaneIsFreeEverywhereWithInfiniteClearance) {
  Scene scene = Walls();
  scene.obstacles.clear();
  scene.has_bounds = false;
  PoseQuery query(scene);
  EXPECT_EQ(query.Collision(Pose{Vec2(1e6, -1e6), 2.0}), std::nullopt);
  EXPECT_EQ(query.Clearance(Pose{Vec2(1e6, -1e6), 2.0}), HUGE_VAL);
}

// A rigid motion of the scene moves the answers with it: the pose moved by the same motion has the
// same collision and clearance (to rounding).
TEST(PoseQuery, ARigidMotionOfTheSceneAndThePoseChangesNoAnswer) {
  const Scene scene = Walls();
  Scene moved = scene;
  const Pose motion{Vec2(37, -12), 0.7};
  for (auto& o : moved.obstacles) {
    for (Vec2& v : o) v = Place(motion, v);
  }
  // Bounds are a box in the world's axes: a rotated box is an obstacle frame instead.
  moved.has_bounds = false;
  Scene unbounded = scene;
  unbounded.has_bounds = false;
  PoseQuery a(unbounded), b(moved);
  std::mt19937_64 random(3);
  std::uniform_real_distribution<double> x(0, 300), y(-60, 160), theta(-3, 3);
  for (int k = 0; k < 1000; ++k) {
    const Pose pose{Vec2(x(random), y(random)), theta(random)};
    const Pose image{Place(motion, pose.position), pose.theta + motion.theta};
    EXPECT_EQ(a.Collision(pose).has_value(), b.Collision(image).has_value());
    EXPECT_NEAR(a.Clearance(pose), b.Clearance(image), 1e-9);
  }
}

}  // namespace
}  // namespace ladder
