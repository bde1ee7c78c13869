// The transcription's properties: a pure translation takes exactly the lower bound; every time is
// at least the lower bound; the relaxed and the feasible time bracket Chen, Suzuki and
// Yamashita's optimum on the paper's family (values of the chen_optimal plugin); a rigid motion
// of the whole problem changes nothing; n robots and unequal speeds solve.
#include <gtest/gtest.h>

#include <cmath>

#include "collocation_math.h"

namespace ladder::collocation {
namespace {

// The paper's family: B from (0, 0) to (L, 0), A at distance l = 100 at angle alpha, then at
// pi - alpha. Robot 0 is A, robot 1 is B; the payload frame's origin is B.
Problem Paper(double L, double alpha_deg, double speed_b = 1.0) {
  const double a = alpha_deg * M_PI / 180.0;
  Problem p;
  p.body = {Vec2(100, 0), Vec2(0, 0)};
  p.speed = {1.0, speed_b};
  p.start = Pose{Vec2(0, 0), a};
  p.goal = Pose{Vec2(L, 0), M_PI - a};
  return p;
}

TEST(Collocation, APureTranslationTakesTheLowerBound) {
  Problem p = Paper(300, 90);  // theta stays pi / 2
  const Result r = Solve(p, Options{});
  EXPECT_EQ(r.status, Status::kOptimal) << r.message;
  EXPECT_NEAR(r.time, 300.0, 1e-6);
  EXPECT_NEAR(r.lower_bound, 300.0, 1e-12);
}

TEST(Collocation, ChenSuzukiYamashitasOptimumIsBracketed) {
  // optimal_time of `ladder solve --L L --alpha-deg A` (chen_optimal), Theorem 2 instances.
  struct Case {
    double L, alpha, chen;
  };
  const Case cases[] = {{200, 1, 206.90560759964205},
                        {200, 5, 203.72171103603955},
                        {200, 10, 201.0451178299631},
                        {400, 1, 400.0369471734825}};
  for (const Case& c : cases) {
    const Result r = Solve(Paper(c.L, c.alpha), Options{});
    EXPECT_EQ(r.status, Status::kOptimal) << c.L << " " << c.alpha << ": " << r.message;
    EXPECT_LE(r.relaxed_time, c.chen * (1 + 1e-9)) << c.L << " " << c.alpha;
    EXPECT_GE(r.time, c.chen * (1 - 1e-9)) << c.L << " " << c.alpha;
    EXPECT_LT((r.time - c.chen) / c.chen, 1e-3) << c.L << " " << c.alpha;
    EXPECT_GE(r.relaxed_time, r.lower_bound * (1 - 1e-9));
  }
}

TEST(Collocation, ARigidMotionOfTheWholeProblemChangesNothing) {
  const Problem p = Paper(200, 5);
  Problem moved = p;
  const double turn = 0.7;
  const Vec2 shift(-123.0, 456.0);
  const auto move = [&](const Pose& q) {
    const double c = std::cos(turn), s = std::sin(turn);
    return Pose{
        Vec2(c * q.position.x() - s * q.position.y(), s * q.position.x() + c * q.position.y()) +
            shift,
        q.theta + turn};
  };
  moved.start = move(p.start);
  moved.goal = move(p.goal);
  const Result a = Solve(p, Options{}), b = Solve(moved, Options{});
  EXPECT_NEAR(a.time, b.time, 1e-6 * a.time);
}

TEST(Collocation, ManyRobotsOfUnequalSpeedsSolveAboveTheirBound) {
  Problem p;
  for (int i = 0; i < 5; ++i) {
    const double a = 2 * M_PI * i / 5;
    p.body.emplace_back(40 * std::cos(a), 40 * std::sin(a));
    p.speed.push_back(i == 2 ? 0.5 : 1.0);
  }
  p.start = Pose{Vec2(0, 0), 0.0};
  p.goal = Pose{Vec2(300, 50), 2.0};
  const Result r = Solve(p, Options{});
  EXPECT_NE(r.status, Status::kFailed) << r.message;
  EXPECT_GE(r.time, r.lower_bound);
  EXPECT_GE(r.time, r.relaxed_time);
  // The feasible motion's node times rise to its time.
  ASSERT_EQ(r.node_time.size(), r.path.size());
  EXPECT_DOUBLE_EQ(r.node_time.back(), r.time);
}

TEST(Collocation, BadProblemsAreRefused) {
  Problem p = Paper(200, 5);
  p.speed[1] = 0.0;
  EXPECT_THROW(Solve(p, Options{}), std::invalid_argument);
  p = Paper(200, 5);
  p.body.pop_back();
  p.speed.pop_back();
  EXPECT_THROW(Solve(p, Options{}), std::invalid_argument);
}

}  // namespace
}  // namespace ladder::collocation
