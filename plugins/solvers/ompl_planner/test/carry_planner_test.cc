// The planning alone, on geometries of its own: a segment in an L-shaped corridor (robot radius 0)
// whose exact feasibility is the ladder-round-a-corner theorem, and the empty plane.
#include "carry_planner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace ladder::ompl_planner {
namespace {

constexpr double kPi = std::numbers::pi;

// The corner of docs/scenes.md's corridor-corner template, for a segment of radius-0 robots: free
// space is the box [-la, wb] x [0, wa + lb] minus the block x < 0, y > wa.
struct Corner {
  double wa, wb, la, lb;
  bool PointFree(const Vec2& p) const {
    if (p.x() < -la || p.x() > wb || p.y() < 0.0 || p.y() > wa + lb) return false;
    return !(p.x() < 0.0 && p.y() > wa);
  }
  // The segment a-b is free when both ends are and it does not cut into the block: it meets the
  // block's interior exactly when it passes above-left of the corner point (0, wa).
  bool SegmentFree(const Vec2& a, const Vec2& b) const {
    if (!PointFree(a) || !PointFree(b)) return false;
    const Vec2 d = b - a;
    if (d.x() == 0.0) return true;
    const double u = -a.x() / d.x();  // where it crosses x = 0
    if (u <= 0.0 || u >= 1.0) return true;
    return a.y() + u * d.y() <= wa;
  }
  double Clearance(const Vec2& a, const Vec2& b) const {
    // The distance from the segment to the walls and the corner point, sampled finely: only used
    // for the step length, and the test's tolerance is far coarser.
    double best = HUGE_VAL;
    for (int k = 0; k <= 64; ++k) {
      const Vec2 p = a + (b - a) * (k / 64.0);
      best = std::min({best, p.x() + la, wb - p.x(), p.y(), wa + lb - p.y()});
      if (p.x() < 0.0) best = std::min(best, wa - p.y());
      if (p.y() > wa) best = std::min(best, p.x());
      if (p.x() < 0.0 && p.y() > wa) return 0.0;
    }
    // The corner point's distance to the segment.
    const Vec2 c(0.0, wa), d = b - a;
    const double u = std::clamp((c - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (a + u * d - c).norm());
    // The sampled distance overstates by up to a sample's spacing.
    return std::max(0.0, best - (b - a).norm() / 64.0);
  }
};

double Bound(double a, double b) {
  return std::pow(std::cbrt(a * a) + std::cbrt(b * b), 1.5);
}

Problem CornerProblem(const Corner& corner, double length) {
  Problem p;
  p.body = {Vec2(-length / 2, 0.0), Vec2(length / 2, 0.0)};
  p.speed = {1.0, 1.0};
  p.start = Pose{Vec2(-corner.la + length / 2 + 1.0, corner.wa / 2), 0.0};
  p.goal = Pose{Vec2(corner.wb / 2, corner.wa + corner.lb - length / 2 - 1.0), kPi / 2};
  p.box_min = Vec2(-corner.la, 0.0);
  p.box_max = Vec2(corner.wb, corner.wa + corner.lb);
  p.is_free = [corner, body = p.body](const Pose& pose) {
    return corner.SegmentFree(Place(pose, body[0]), Place(pose, body[1]));
  };
  p.clearance = [corner, body = p.body](const Pose& pose) {
    return corner.Clearance(Place(pose, body[0]), Place(pose, body[1]));
  };
  return p;
}

Corner CornerFor(double a, double b, double length) {
  return Corner{a, b, length + b + 10.0, length + a + 10.0};
}

// A budget of `iterations` that the clock never cuts short.
Options Budget(int64_t iterations) {
  Options options;
  options.max_iterations = iterations;
  options.max_seconds = 600.0;
  return options;
}

TEST(CarryPlanner, ASegmentTurnsTheCornerBelowTheBoundAndNeverAboveIt) {
  for (const auto& [a, b] : {std::pair{100.0, 100.0}, std::pair{60.0, 140.0}}) {
    for (double share : {0.8, 0.95, 1.05}) {
      const double length = share * Bound(a, b);
      const Corner corner = CornerFor(a, b, length);
      const Result r = Plan(CornerProblem(corner, length), Budget(60000));
      SCOPED_TRACE("a " + std::to_string(a) + " b " + std::to_string(b) + " share " +
                   std::to_string(share) + ": " + r.message);
      if (share < 1.0) {
        ASSERT_EQ(r.status, Status::kSolved);
        EXPECT_FALSE(r.stopped_by_clock);
      } else {
        EXPECT_NE(r.status, Status::kSolved);
      }
    }
  }
}

TEST(CarryPlanner, TheSamePlanForTheSameSeedAndAnotherForAnother) {
  const double length = 0.8 * Bound(100, 100);
  const Problem p = CornerProblem(CornerFor(100, 100, length), length);
  Options options = Budget(5000);
  const Result first = Plan(p, options);
  const Result again = Plan(p, options);
  ASSERT_EQ(first.status, Status::kSolved) << first.message;
  EXPECT_EQ(first.time, again.time);
  ASSERT_EQ(first.path.size(), again.path.size());
  for (size_t k = 0; k < first.path.size(); ++k) {
    EXPECT_EQ(first.path[k].position, again.path[k].position);
    EXPECT_EQ(first.path[k].theta, again.path[k].theta);
  }
  options.seed = 2;
  const Result other = Plan(p, options);
  ASSERT_EQ(other.status, Status::kSolved) << other.message;
  EXPECT_NE(other.time, first.time);
}

TEST(CarryPlanner, ThePathIsFreeAtEveryFineStepAndItsTimeIsNoLessThanTheChordBound) {
  const double length = 0.9 * Bound(100, 100);
  const Problem p = CornerProblem(CornerFor(100, 100, length), length);
  Options options = Budget(10000);
  const Result r = Plan(p, options);
  ASSERT_EQ(r.status, Status::kSolved) << r.message;
  EXPECT_EQ(r.path.front().position, p.start.position);
  EXPECT_NEAR(r.path.back().position.x(), p.goal.position.x(), 1e-9);
  EXPECT_NEAR(r.path.back().position.y(), p.goal.position.y(), 1e-9);
  const Motion motion(p.body, p.speed, r.path);
  EXPECT_EQ(motion.duration(), r.time);
  // The timed motion keeps each robot within its speed and every state free.
  const double dt = 0.05;
  Pose before = motion.At(0.0);
  for (double t = dt; t <= r.time; t += dt) {
    const Pose now = motion.At(t);
    ASSERT_TRUE(p.is_free(now)) << "t " << t;
    for (size_t i = 0; i < 2; ++i) {
      const double moved = (Place(now, p.body[i]) - Place(before, p.body[i])).norm();
      EXPECT_LE(moved, p.speed[i] * dt * (1.0 + 1e-9)) << "robot " << i << " at t " << t;
    }
    before = now;
  }
  EXPECT_GE(r.time, ChordTime(p.body, p.speed, p.start, p.goal));
}

// Tightening starts from the same RRT* path (its draws are its own) and keeps a partial shortcut
// only when it is quicker, so it never makes the path slower; round the corner, where RRT*'s
// path keeps away from the inner corner, it makes it quicker. (The path above, tightened by
// default, is checked free at every fine step.)
TEST(CarryPlanner, TighteningNeverSlowsThePathAndShortensItRoundTheCorner) {
  const double length = 0.8 * Bound(100, 100);
  const Problem p = CornerProblem(CornerFor(100, 100, length), length);
  Options options = Budget(5000);
  options.tighten = 0;
  const Result plain = Plan(p, options);
  options.tighten = 5000;
  const Result tight = Plan(p, options);
  ASSERT_EQ(plain.status, Status::kSolved) << plain.message;
  ASSERT_EQ(tight.status, Status::kSolved) << tight.message;
  EXPECT_EQ(tight.planner_time, plain.planner_time);
  EXPECT_EQ(tight.shortcut_time, plain.shortcut_time);
  EXPECT_LT(tight.time, 0.999 * plain.time) << plain.message << "\n" << tight.message;
  EXPECT_GE(tight.time, ChordTime(p.body, p.speed, p.start, p.goal));
}

TEST(CarryPlanner, InTheEmptyPlaneAPureTranslationTakesItsChordTime) {
  Problem p;
  p.body = {Vec2(0, 0), Vec2(100, 0), Vec2(50, 80)};
  p.speed = {1.0, 0.5, 2.0};
  p.start = Pose{Vec2(0, 0), 0.3};
  p.goal = Pose{Vec2(300, 40), 0.3};
  p.box_min = Vec2(-200, -200);
  p.box_max = Vec2(600, 400);
  p.is_free = [](const Pose&) { return true; };
  p.clearance = [](const Pose&) { return HUGE_VAL; };
  Options options;
  options.max_iterations = 300;
  const Result r = Plan(p, options);
  ASSERT_EQ(r.status, Status::kSolved) << r.message;
  // The shortcut joins start and goal, a translation: every point moves |(300, 40)|, robot 1
  // at half speed is the slowest.
  ASSERT_EQ(r.path.size(), 2U);
  EXPECT_NEAR(r.time, std::hypot(300.0, 40.0) / 0.5, 1e-9);
}

TEST(CarryPlanner, AWalledOffGoalIsNeverSolved) {
  Problem p = CornerProblem(CornerFor(100, 100, 100), 100);
  const auto free = p.is_free;
  // A wall across leg B below the goal.
  p.is_free = [free, body = p.body](const Pose& pose) {
    for (const Vec2& q : body) {
      if (Place(pose, q).y() > 150.0 && Place(pose, q).y() < 160.0) return false;
    }
    const Vec2 a = Place(pose, body[0]), b = Place(pose, body[1]);
    if ((a.y() - 155.0) * (b.y() - 155.0) < 0.0) return false;
    return free(pose);
  };
  Options options;
  options.max_iterations = 500;
  const Result r = Plan(p, options);
  EXPECT_NE(r.status, Status::kSolved) << r.message;
  EXPECT_TRUE(std::isnan(r.time) || r.time == 0.0);
}

TEST(CarryPlanner, AStartInCollisionIsRefused) {
  Problem p = CornerProblem(CornerFor(100, 100, 100), 100);
  p.start.position = Vec2(-50, 200);  // inside the block
  EXPECT_THROW(Plan(p, Options{}), std::invalid_argument);
}

}  // namespace
}  // namespace ladder::ompl_planner
