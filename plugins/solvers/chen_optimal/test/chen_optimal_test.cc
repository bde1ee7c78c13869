// The chen_optimal solver through its built library and the engine's solver call (the C ABI).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "instance.h"
#include "plugin_harness.h"
#include "reference.h"

namespace ladder {
namespace {

constexpr double kPi = std::numbers::pi;

class ChenOptimalSolverTest : public ::testing::Test {
 protected:
  static const PluginInfo& Solver() {
    static const PluginInfo info = LoadPluginLibrary(LADDER_PLUGIN_FILE);
    return info;
  }
  static ReferenceResult Solve(const Instance& i, double sample_dt = 0.0,
                               const std::map<std::string, double>& params = {}) {
    return SolveReference(Solver(), testing::ParamVector(Solver(), params), i, sample_dt);
  }
  static Instance Family(double L, double alpha_deg, double l = 100.0, double v = 1.0) {
    return PaperFamilyInstance(L, alpha_deg, l, 10, v, 1);
  }
  // Random asymmetric instances with various ladder lengths and speeds.
  static std::vector<Instance> RandomInstances(int count, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<Instance> out;
    for (int k = 0; k < count; ++k) {
      const double l = 20 + 200 * u(rng), v = 0.2 + 2 * u(rng);
      const double t0 = 2 * kPi * u(rng), t1 = 2 * kPi * u(rng);
      const Vec2 b(1000 * u(rng) - 500, 1000 * u(rng) - 500);
      const Vec2 bg = b + l * 5 * u(rng) * Vec2(std::cos(3 * t0), std::sin(3 * t0));
      out.push_back(Instance{b + l * Vec2(std::cos(t0), std::sin(t0)), b,
                             bg + l * Vec2(std::cos(t1), std::sin(t1)), bg, l, 10, v, 1});
    }
    return out;
  }
  static double LowerBound(const Instance& i) {
    return std::max((i.a_goal - i.a_start).norm(), (i.b_goal - i.b_start).norm()) / i.max_speed;
  }
};

TEST_F(ChenOptimalSolverTest, DeclaresItselfAsASolverWithAToleranceParameter) {
  EXPECT_EQ(Solver().kind(), LADDER_KIND_SOLVER);
  EXPECT_EQ(Solver().name(), "chen_optimal");
  ASSERT_NE(Solver().FindParam("end_tolerance"), nullptr);
  EXPECT_EQ(Solver().FindParam("end_tolerance")->default_value, 1e-6);
}

TEST_F(ChenOptimalSolverTest, PaperFamilyGivesTranslationTheorem1AndTheorem2WhereTheyApply) {
  const ReferenceResult straight = Solve(Family(200, 90));
  EXPECT_EQ(straight.status, LADDER_SOLUTION_TRANSLATION);
  EXPECT_NEAR(straight.optimal_time, 200.0, 1e-9);

  const ReferenceResult t1 = Solve(Family(200, 45));
  EXPECT_EQ(t1.status, LADDER_SOLUTION_THEOREM1) << t1.message;
  EXPECT_NEAR(t1.optimal_time, 200.0, 1e-9);

  const ReferenceResult t2 = Solve(Family(200, 1));
  ASSERT_EQ(t2.status, LADDER_SOLUTION_THEOREM2) << t2.message;
  EXPECT_TRUE(t2.ok);
  EXPECT_GT(t2.optimal_time, 200.0);
  EXPECT_LT(t2.optimal_time, 210.0);
  EXPECT_GT(t2.c, 0.0);
  EXPECT_LT(t2.c, 1.0);
  EXPECT_NEAR(std::abs(t2.delta), kPi / 2, 1e-6);
  EXPECT_TRUE(t2.counterclockwise);
  EXPECT_NE(t2.message.find("end error"), std::string::npos);
}

TEST_F(ChenOptimalSolverTest, TimesScaleWithLadderLengthAndSpeed) {
  const ReferenceResult base = Solve(Family(200, 3));
  const ReferenceResult scaled = Solve(Family(600, 3, 300.0, 2.0));  // L/l equal, 3x l, 2x v
  ASSERT_TRUE(base.ok && scaled.ok);
  EXPECT_NEAR(scaled.optimal_time, base.optimal_time * 3.0 / 2.0, 1e-7 * base.optimal_time);
}

TEST_F(ChenOptimalSolverTest, TimeIsNeverBelowTheLowerBound) {
  std::vector<Instance> all = RandomInstances(60, 7);
  for (double L : {50.0, 200.0, 800.0}) {
    for (double a : {0.5, 5.0, 15.0, 30.0, 60.0, 89.0}) all.push_back(Family(L, a));
  }
  int solved = 0;
  for (const Instance& i : all) {
    const ReferenceResult r = Solve(i);
    if (!r.ok) {
      ADD_FAILURE() << "unsolved: " << r.message;
      continue;
    }
    ++solved;
    EXPECT_GE(r.optimal_time, LowerBound(i) * (1 - 1e-12));
  }
  EXPECT_EQ(solved, static_cast<int>(all.size()));
}

Instance Transform(const Instance& i, const Eigen::Matrix2d& m, const Vec2& shift) {
  Instance out = i;
  for (Vec2* p : {&out.a_start, &out.b_start, &out.a_goal, &out.b_goal}) *p = m * *p + shift;
  return out;
}

TEST_F(ChenOptimalSolverTest, InvariantUnderMovingRotatingMirroringAndSwappingLabels) {
  std::vector<Instance> all = RandomInstances(25, 11);
  all.push_back(Family(200, 1));
  all.push_back(Family(300, 10));
  const double th = 1.1;
  const Eigen::Matrix2d rotation{{std::cos(th), -std::sin(th)}, {std::sin(th), std::cos(th)}};
  const Eigen::Matrix2d mirror{{1, 0}, {0, -1}};
  for (const Instance& i : all) {
    const ReferenceResult base = Solve(i);
    ASSERT_TRUE(base.ok) << base.message;
    Instance swapped = i;
    std::swap(swapped.a_start, swapped.b_start);
    std::swap(swapped.a_goal, swapped.b_goal);
    const ReferenceResult moved = Solve(Transform(i, rotation, Vec2(123.5, -77)));
    const ReferenceResult mirrored = Solve(Transform(i, mirror, Vec2::Zero()));
    const ReferenceResult relabelled = Solve(swapped);
    for (const ReferenceResult* r : {&moved, &mirrored, &relabelled}) {
      ASSERT_TRUE(r->ok) << r->message;
      EXPECT_EQ(r->status, base.status);
      EXPECT_NEAR(r->optimal_time, base.optimal_time, 1e-7 * base.optimal_time);
    }
    if (base.status == LADDER_SOLUTION_THEOREM2) {
      EXPECT_NEAR(moved.c, base.c, 1e-6);
      EXPECT_NEAR(mirrored.c, base.c, 1e-6);
    }
    EXPECT_EQ(mirrored.counterclockwise, !base.counterclockwise);
    EXPECT_EQ(relabelled.b_is_robot_b, !base.b_is_robot_b);
  }
}

// The sampled optimal motion, in world units: starts at the start, ends at the goal, keeps the
// ladder length, never exceeds the speed v, and lasts exactly the optimal time.
TEST_F(ChenOptimalSolverTest, SampledMotionIsAFeasibleMotionFromStartToGoal) {
  std::vector<Instance> all = RandomInstances(30, 3);
  for (double a : {1.0, 10.0, 40.0, 90.0}) all.push_back(Family(200, a));
  for (const Instance& i : all) {
    const double dt = 0.5 * i.ladder_length / i.max_speed / 20.0;
    const ReferenceResult r = Solve(i, dt);
    ASSERT_TRUE(r.ok) << r.message;
    ASSERT_GE(r.trajectory.size(), 2u);
    const double l = i.ladder_length, tol = 1e-6 * l;
    EXPECT_LT((r.trajectory.front().a - i.a_start).norm(), tol);
    EXPECT_LT((r.trajectory.front().b - i.b_start).norm(), tol);
    EXPECT_LT((r.trajectory.back().a - i.a_goal).norm(), tol) << r.message;
    EXPECT_LT((r.trajectory.back().b - i.b_goal).norm(), tol) << r.message;
    EXPECT_NEAR(r.trajectory.back().t, r.optimal_time, 1e-9 * r.optimal_time);
    for (size_t k = 0; k < r.trajectory.size(); ++k) {
      const ReferenceSample& s = r.trajectory[k];
      EXPECT_NEAR((s.a - s.b).norm(), l, tol);
      if (k == 0) continue;
      const ReferenceSample& p = r.trajectory[k - 1];
      const double span = s.t - p.t;
      EXPECT_GT(span, 0.0);
      EXPECT_LE((s.a - p.a).norm(), i.max_speed * span * (1 + 1e-9) + 1e-9 * l);
      EXPECT_LE((s.b - p.b).norm(), i.max_speed * span * (1 + 1e-9) + 1e-9 * l);
    }
  }
}

TEST_F(ChenOptimalSolverTest, RefusesAnInstanceOfTheWrongLengthWithBothLengths) {
  Instance bad = Family(200, 30);
  bad.a_goal += Vec2(3, 0);
  const ReferenceResult r = Solve(bad);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.status, LADDER_SOLUTION_UNSOLVED);
  EXPECT_NE(r.message.find("must both equal the ladder length 100"), std::string::npos)
      << r.message;
}

// With a tolerance below rounding (1e-16), no motion passes its check: the answer is "unsolved"
// with the residuals, never a guess or a slower motion.
TEST_F(ChenOptimalSolverTest, SaysUnsolvedWithTheResidualsWhenNoSolutionChecksOut) {
  const ReferenceResult r = Solve(Family(200, 1), 0.0, {{"end_tolerance", 1e-16}});
  ASSERT_EQ(r.status, LADDER_SOLUTION_UNSOLVED) << r.message;
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(std::isnan(r.optimal_time));
  EXPECT_NE(r.message.find("end error"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("rejected"), std::string::npos) << r.message;
}

// At L = l cos(alpha) the symmetric instance is solved by turning about the ladder's midpoint
// (c = 0): time (pi - 2 alpha) l / (2 v).
TEST_F(ChenOptimalSolverTest, PureRotationAboutTheMidpointIsFound) {
  const ReferenceResult r = Solve(Family(50, 60));
  ASSERT_EQ(r.status, LADDER_SOLUTION_THEOREM2) << r.message;
  EXPECT_EQ(r.c, 0.0);
  EXPECT_NEAR(r.optimal_time, (kPi / 3) / 2 * 100, 1e-9);
}

// A long, small turn through the direction of travel: the motion glides along the ladder's axis
// with 1 - c of about 1e-10, where rounding c alone leaves residuals near 1e-7.
TEST_F(ChenOptimalSolverTest, LongGlideThroughTheDirectionOfTravelIsSolved) {
  const double a = -5 * kPi / 180, b = 10 * kPi / 180;
  const Instance i{100 * Vec2(std::cos(a), std::sin(a)),
                   {0, 0},
                   Vec2(1000, 0) + 100 * Vec2(std::cos(b), std::sin(b)),
                   {1000, 0},
                   100,
                   10,
                   1,
                   1};
  const ReferenceResult r = Solve(i, 5.0);
  ASSERT_EQ(r.status, LADDER_SOLUTION_THEOREM2) << r.message;
  EXPECT_GE(r.optimal_time, 1000.0);
  EXPECT_LT(r.optimal_time, 1001.0);
  EXPECT_LT((r.trajectory.back().a - i.a_goal).norm(), 1e-4);
}

// Near the Theorem 1 boundary, equation (14) can round below L/v; the answer never is.
TEST_F(ChenOptimalSolverTest, TimeNeverRoundsBelowTheLowerBoundNearTheBoundary) {
  for (double L : {400.0, 700.0, 1000.0}) {
    const double edge = 2 * std::atan(std::exp(-L / 100)) * 180 / kPi;
    for (double f : {0.5, 0.9, 0.99, 0.999}) {
      const ReferenceResult r = Solve(Family(L, edge * f));
      ASSERT_TRUE(r.ok) << r.message;
      EXPECT_GE(r.optimal_time, L) << "L=" << L << " f=" << f;
    }
  }
}

TEST_F(ChenOptimalSolverTest, StandingStillTakesNoTime) {
  const Instance i{{0, 100}, {0, 0}, {0, 100}, {0, 0}, 100, 10, 1, 1};
  const ReferenceResult r = Solve(i);
  EXPECT_EQ(r.status, LADDER_SOLUTION_TRANSLATION);
  EXPECT_EQ(r.optimal_time, 0.0);
}

}  // namespace
}  // namespace ladder
