// The transcription's properties: a pure translation takes exactly the lower bound; every time is
// at least the lower bound; the relaxed and the feasible time bracket Chen, Suzuki and
// Yamashita's optimum on the paper's family (values of the chen_optimal plugin); a rigid motion
// of the whole problem changes nothing; n robots and unequal speeds solve. With accelerations: a
// pure translation takes the 1-D rest-to-rest optimum; the time is never below the speeds-only
// one nor the lower bound, falls as the accelerations grow, and does not depend on where the
// problem lies; the exact derivatives agree with finite differences; bad accelerations are refused.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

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

// Accelerations. Options of a coarser tolerance keep the tests short; `kTolerance` is the
// relative tolerance of the refinement they ask for.
constexpr double kTolerance = 1e-3;
Options Coarse() {
  Options o;
  o.tolerance = kTolerance;
  o.max_intervals = 160;
  return o;
}

Problem WithAccel(Problem p, double a) {
  p.accel.assign(p.body.size(), a);
  return p;
}

// One robot alone from rest to rest over d: v, a.
double RestToRest(double d, double v, double a) {
  return d >= v * v / a ? d / v + v / a : 2 * std::sqrt(d / a);
}

// Three robots on a triangle, translated by `shift`.
Problem Triangle(const Vec2& shift) {
  Problem p;
  p.body = {Vec2(0, 0), Vec2(60, 0), Vec2(20, 50)};
  p.speed = {1.0, 1.0, 1.0};
  p.start = Pose{Vec2(10, 20), 0.4};
  p.goal = Pose{Vec2(10, 20) + shift, 0.4};
  return p;
}

TEST(CollocationAccel, APureTranslationTakesTheRestToRestOptimum) {
  // Long (cruise at full speed between the ramps) and short (a triangle: never at full speed).
  struct Case {
    Problem p;
    double distance, a;
  };
  const Case cases[] = {{WithAccel(Paper(300, 90), 0.01), 300, 0.01},
                        {WithAccel(Paper(30, 90), 0.01), 30, 0.01},
                        {WithAccel(Triangle(Vec2(200, -150)), 0.05), 250, 0.05},
                        {WithAccel(Triangle(Vec2(3, 4)), 0.05), 5, 0.05}};
  for (const Case& c : cases) {
    const double optimum = RestToRest(c.distance, 1.0, c.a);
    const Result r = Solve(c.p, Options{});
    EXPECT_EQ(r.status, Status::kOptimal) << c.distance << ": " << r.message;
    EXPECT_NEAR(r.lower_bound, optimum, 1e-9 * optimum);
    EXPECT_GE(r.time, r.lower_bound);
    EXPECT_NEAR(r.time, optimum, 1e-4 * optimum) << c.distance << ": " << r.message;
  }
}

TEST(CollocationAccel, TheTimeFallsWithTheAccelerationsTowardsTheSpeedsOnlyTime) {
  const Problem p = Paper(200, 30);
  const Result speeds = Solve(p, Options{});
  ASSERT_EQ(speeds.status, Status::kOptimal) << speeds.message;
  double last = std::numeric_limits<double>::infinity();
  for (const double a : {0.01, 0.1, 1.0, 1e4}) {
    const Result r = Solve(WithAccel(p, a), Coarse());
    ASSERT_NE(r.status, Status::kFailed) << a << ": " << r.message;
    EXPECT_GE(r.time, r.lower_bound) << a;
    EXPECT_GE(r.time, speeds.time * (1 - 1e-4)) << a << ": " << r.message;
    // Non-increasing in a, within what the meshes leave open.
    EXPECT_LE(r.time, last * (1 + kTolerance)) << a << ": " << r.message;
    last = r.time;
    ASSERT_EQ(r.rate.size(), r.path.size());
    EXPECT_DOUBLE_EQ(r.node_time.back(), r.time);
  }
  // With accelerations of 10^4 (normalised: 10^4 * 100 / 1^2 = 10^6), within half a percent of
  // the speeds-only time (velocity corners of the speeds-only optimum converge only as 1 / N on
  // uniform meshes: docs/collocation.md, "Limits").
  EXPECT_LT((last - speeds.time) / speeds.time, 5e-3);
}

TEST(CollocationAccel, ARigidMotionOfTheWholeProblemChangesNothing) {
  const Problem p = WithAccel(Paper(200, 20), 0.05);
  Problem moved = p;
  const double turn = -1.1;
  const Vec2 shift(321.0, -45.0);
  const auto move = [&](const Pose& q) {
    const double c = std::cos(turn), s = std::sin(turn);
    return Pose{
        Vec2(c * q.position.x() - s * q.position.y(), s * q.position.x() + c * q.position.y()) +
            shift,
        q.theta + turn};
  };
  moved.start = move(p.start);
  moved.goal = move(p.goal);
  const Result a = Solve(p, Coarse()), b = Solve(moved, Coarse());
  ASSERT_NE(a.status, Status::kFailed) << a.message;
  EXPECT_NEAR(a.time, b.time, kTolerance * a.time);
  EXPECT_NEAR(a.lower_bound, b.lower_bound, 1e-9 * a.lower_bound);
}

TEST(CollocationAccel, ItsExactDerivativesAgreeWithFiniteDifferences) {
  Problem p = Triangle(Vec2(100, 30));
  p.goal.theta += 1.0;
  p.accel = {0.05, 0.2, std::numeric_limits<double>::infinity()};  // one robot unbounded
  p.speed = {1.0, 0.7, 1.3};
  for (const unsigned seed : {1u, 2u}) {
    const DerivativeErrors e = CheckAcceleratedDerivatives(p, 5, seed);
    EXPECT_LT(e.jacobian, 1e-6) << seed;
    EXPECT_LT(e.hessian, 1e-6) << seed;
  }
}

TEST(CollocationAccel, RobotsWithoutABoundAreUnbounded) {
  // Robot 1 of the translation has a bound, robot 0 none: the time is robot 1's rest to rest.
  Problem p = Paper(300, 90);
  p.accel = {std::numeric_limits<double>::infinity(), 0.01};
  const Result r = Solve(p, Options{});
  EXPECT_EQ(r.status, Status::kOptimal) << r.message;
  EXPECT_NEAR(r.time, RestToRest(300, 1.0, 0.01), 1e-4 * r.time);
  // None with a bound: the speeds-only problem, exactly.
  p.accel = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  const Result q = Solve(p, Options{}), plain = Solve(Paper(300, 90), Options{});
  EXPECT_EQ(q.time, plain.time);
  EXPECT_TRUE(q.rate.empty());
}

TEST(CollocationAccel, BadAccelerationsAreRefused) {
  for (const double a : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN()}) {
    Problem p = WithAccel(Paper(200, 5), 0.1);
    p.accel[1] = a;
    EXPECT_THROW(Solve(p, Options{}), std::invalid_argument) << a;
  }
  Problem p = WithAccel(Paper(200, 5), 0.1);
  p.accel.pop_back();
  EXPECT_THROW(Solve(p, Options{}), std::invalid_argument);
}

}  // namespace
}  // namespace ladder::collocation
