// The collocation solver through its built library and the engine's solver calls (the C ABI):
// the paper's instance and scenes, its sampled motions, its refusals, and its cross-validation
// against chen_optimal (docs/collocation.md).
//
// The cross-validation runs a stable subset by default. The full set (the paper's family on a
// grid and 300 random instances) is
//   LADDER_CROSS_VALIDATION=full collocation_solver_test --gtest_filter='*CrossValidation*'
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <numbers>
#include <random>
#include <sstream>
#include <string>

#include "instance.h"
#include "plugin_harness.h"
#include "reference.h"
#include "scene_model.h"

namespace ladder {
namespace {

constexpr double kPi = std::numbers::pi;

const PluginInfo& Collocation() {
  static const PluginInfo info = LoadPluginLibrary(LADDER_PLUGIN_FILE);
  return info;
}
const PluginInfo& Chen() {
  static const PluginInfo info = LoadPluginLibrary(LADDER_CHEN_PLUGIN_FILE);
  return info;
}

ReferenceResult Solve(const Instance& i, double sample_dt = 0.0) {
  return SolveReference(Collocation(), testing::ParamVector(Collocation(), {}), i, sample_dt);
}
ReferenceResult SolveChen(const Instance& i) {
  return SolveReference(Chen(), testing::ParamVector(Chen(), {}), i);
}

Instance Family(double L, double alpha_deg) {
  return PaperFamilyInstance(L, alpha_deg, 100.0, 10, 1.0, 1);
}

double LowerBound(const Instance& i) {
  return std::max((i.a_goal - i.a_start).norm(), (i.b_goal - i.b_start).norm()) / i.max_speed;
}

// Random two-robot instances of equal speeds: ladder lengths, speeds, places, turns and distances
// (up to 8 ladder lengths) drawn uniformly.
std::vector<Instance> RandomInstances(int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Instance> out;
  for (int k = 0; k < count; ++k) {
    const double l = 20 + 200 * u(rng), v = 0.2 + 2 * u(rng);
    const double t0 = 2 * kPi * u(rng), t1 = 2 * kPi * u(rng), heading = 2 * kPi * u(rng);
    const Vec2 b(1000 * u(rng) - 500, 1000 * u(rng) - 500);
    const Vec2 bg = b + l * 8 * u(rng) * Vec2(std::cos(heading), std::sin(heading));
    out.push_back(Instance{b + l * Vec2(std::cos(t0), std::sin(t0)), b,
                           bg + l * Vec2(std::cos(t1), std::sin(t1)), bg, l, 10, v, 1});
  }
  return out;
}

std::string Describe(const Instance& i) {
  std::ostringstream s;
  s.precision(12);
  s << "A " << i.a_start.transpose() << " -> " << i.a_goal.transpose() << ", B "
    << i.b_start.transpose() << " -> " << i.b_goal.transpose() << ", l " << i.ladder_length
    << ", v " << i.max_speed;
  return s.str();
}

TEST(CollocationSolver, DeclaresItselfAsASolverOfScenesWithoutObstacles) {
  EXPECT_EQ(Collocation().kind(), LADDER_KIND_SOLVER);
  EXPECT_EQ(Collocation().name(), "collocation");
  ASSERT_NE(Collocation().FindParam("tolerance"), nullptr);
  EXPECT_EQ(Collocation().FindParam("tolerance")->default_value, 1e-4);
  Scene scene = SceneOfInstance(Family(300, 10));
  scene.obstacles.push_back({Vec2(100, 200), Vec2(120, 200), Vec2(120, 220)});
  const auto why = WhyPluginCannotRun(Collocation(), scene, "solver 'collocation'");
  ASSERT_TRUE(why.has_value());
  EXPECT_NE(why->find("obstacles"), std::string::npos) << *why;
}

TEST(CollocationSolver, APaperInstanceIsOptimalAboveItsLowerBoundWithItsEffortReported) {
  const Instance i = Family(200, 1);
  const ReferenceResult r = Solve(i);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_EQ(r.status, LADDER_SOLUTION_OPTIMAL) << r.message;
  EXPECT_STREQ(SolutionStatusName(r.status), "optimal");
  EXPECT_NEAR(r.lower_bound, LowerBound(i), 1e-9 * LowerBound(i));
  EXPECT_GE(r.optimal_time, r.lower_bound);
  EXPECT_GT(r.iterations, 0);
  EXPECT_GE(r.mesh_intervals, 16);
  EXPECT_NE(r.message.find("intervals"), std::string::npos) << r.message;
}

// The sampled motion: from the start to the goal in exactly its time, the ladder rigid, neither
// robot faster than v between two samples.
TEST(CollocationSolver, ItsSampledMotionIsFeasibleAndLastsItsTime) {
  for (const Instance& i : {Family(200, 1), Family(400, 30), RandomInstances(1, 3)[0]}) {
    const ReferenceResult r = Solve(i, 0.5);
    ASSERT_TRUE(r.ok) << r.message;
    ASSERT_GT(r.trajectory.size(), 10u);
    const ReferenceSample &first = r.trajectory.front(), &last = r.trajectory.back();
    EXPECT_EQ(first.t, 0.0);
    EXPECT_NEAR(last.t, r.optimal_time, 1e-9 * r.optimal_time);
    const double l = i.ladder_length;
    EXPECT_LT((first.a - i.a_start).norm(), 1e-9 * l);
    EXPECT_LT((first.b - i.b_start).norm(), 1e-9 * l);
    EXPECT_LT((last.a - i.a_goal).norm(), 1e-6 * l);
    EXPECT_LT((last.b - i.b_goal).norm(), 1e-6 * l);
    for (size_t k = 1; k < r.trajectory.size(); ++k) {
      const ReferenceSample &p = r.trajectory[k - 1], &q = r.trajectory[k];
      ASSERT_GT(q.t, p.t);
      EXPECT_NEAR((q.a - q.b).norm(), l, 1e-9 * l);
      const double dt = q.t - p.t;
      EXPECT_LE((q.a - p.a).norm(), i.max_speed * dt * (1 + 1e-9) + 1e-12 * l) << k;
      EXPECT_LE((q.b - p.b).norm(), i.max_speed * dt * (1 + 1e-9) + 1e-12 * l) << k;
    }
  }
}

// A regular pentagon of robots of unequal speeds: the scene's own call, its lower bound, and a
// rigid sampled motion through the scene sink.
Scene Pentagon(double turn, const Vec2& shift, double slow) {
  Scene s;
  for (int i = 0; i < 5; ++i) {
    const double a = 2 * kPi * i / 5;
    s.attachment.emplace_back(50 * std::cos(a), 50 * std::sin(a));
    RobotSpec robot;
    robot.max_speed = i == 2 ? slow : 1.0;
    s.robots.push_back(robot);
  }
  s.start_pose = Pose{Vec2(0, 0), 0.3};
  s.goal_pose = Pose{shift, 0.3 + turn};
  for (const Vec2& q : s.attachment) {
    s.start.push_back(Place(s.start_pose, q));
    s.goal.push_back(Place(s.goal_pose, q));
  }
  s.reference_length = 2 * 50 * std::sin(2 * kPi / 5);
  return s;
}

TEST(CollocationSolver, APureTranslationOfAnNGonTakesExactlyItsLowerBound) {
  for (const double slow : {1.0, 0.4}) {
    const Scene s = Pentagon(0.0, Vec2(300, -120), slow);
    const ReferenceResult r =
        SolveSceneReference(Collocation(), testing::ParamVector(Collocation(), {}), s);
    ASSERT_TRUE(r.ok) << r.message;
    EXPECT_EQ(r.status, LADDER_SOLUTION_OPTIMAL);
    const double bound = Vec2(300, -120).norm() / slow;
    EXPECT_NEAR(r.lower_bound, bound, 1e-12 * bound);
    EXPECT_NEAR(r.optimal_time, bound, 1e-9 * bound) << r.message;
  }
}

TEST(CollocationSolver, AnNGonOfUnequalRobotsTurnsAboveItsBoundAndStaysRigid) {
  const Scene s = Pentagon(2.0, Vec2(250, 80), 0.5);
  const ReferenceResult r =
      SolveSceneReference(Collocation(), testing::ParamVector(Collocation(), {}), s, 1.0);
  ASSERT_TRUE(r.ok) << r.message;
  ASSERT_EQ(r.status, LADDER_SOLUTION_OPTIMAL) << r.message;
  EXPECT_GT(r.optimal_time, r.lower_bound);
  ASSERT_GT(r.scene_trajectory.size(), 10u);
  std::vector<std::vector<Vec2>> samples;
  std::vector<double> times;
  for (const SceneReferenceSample& x : r.scene_trajectory) {
    samples.push_back(x.positions);
    times.push_back(x.t);
  }
  EXPECT_EQ(times.front(), 0.0);
  EXPECT_NEAR(times.back(), r.optimal_time, 1e-9 * r.optimal_time);
  for (size_t i = 0; i < 5; ++i) {
    EXPECT_LT((samples.front()[i] - s.start[i]).norm(), 1e-9);
    EXPECT_LT((samples.back()[i] - s.goal[i]).norm(), 1e-6);
  }
  for (size_t k = 1; k < samples.size(); ++k) {
    for (size_t i = 0; i < 5; ++i) {
      for (size_t j = i + 1; j < 5; ++j) {
        EXPECT_NEAR((samples[k][i] - samples[k][j]).norm(),
                    (s.attachment[i] - s.attachment[j]).norm(), 1e-9);
      }
      EXPECT_LE((samples[k][i] - samples[k - 1][i]).norm(),
                s.robots[i].max_speed * (times[k] - times[k - 1]) * (1 + 1e-9) + 1e-12);
    }
  }
}

// A max acceleration on one robot (the others unbounded) is solved from rest to rest: above the
// speeds-only time, never below the rigorous bound.
TEST(CollocationSolver, RobotsWithAMaxAccelerationAreSolvedFromRestToRest) {
  Scene s = Pentagon(1.0, Vec2(100, 0), 1.0);
  const ReferenceResult speeds =
      SolveSceneReference(Collocation(), testing::ParamVector(Collocation(), {}), s);
  ASSERT_TRUE(speeds.ok) << speeds.message;
  s.robots[3].max_accel = 0.5;
  const ReferenceResult r = SolveSceneReference(
      Collocation(), testing::ParamVector(Collocation(), {{"tolerance", 1e-3}}), s);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_NE(r.status, LADDER_SOLUTION_UNSOLVED);
  EXPECT_GE(r.optimal_time, r.lower_bound);
  EXPECT_GE(r.optimal_time, speeds.optimal_time * (1 - 1e-4)) << r.message;
  // Robot 3 alone, from rest to rest over its distance at speed 1 and acceleration 0.5.
  const double d = (s.goal[3] - s.start[3]).norm();
  const double alone = d >= 1 / 0.5 ? d + 1 / 0.5 : 2 * std::sqrt(d / 0.5);
  EXPECT_GE(r.lower_bound, alone * (1 - 1e-12));
}

TEST(CollocationSolver, NonPositiveOrNaNAccelerationsAreRefusedWithTheReason) {
  for (const double a : {0.0, -2.0, std::nan("")}) {
    Scene s = Pentagon(1.0, Vec2(100, 0), 1.0);
    s.robots[2].max_accel = a;
    const ReferenceResult r =
        SolveSceneReference(Collocation(), testing::ParamVector(Collocation(), {}), s);
    EXPECT_FALSE(r.ok) << a;
    EXPECT_EQ(r.status, LADDER_SOLUTION_UNSOLVED);
    EXPECT_NE(r.message.find("robot 2's max acceleration"), std::string::npos) << r.message;
  }
}

// The sampled motion with accelerations: from rest at the start to rest at the goal in its time,
// the payload rigid, every robot within its speed and (second differences) its acceleration.
TEST(CollocationSolver, ItsAcceleratedSampledMotionKeepsEveryBound) {
  Scene s = Pentagon(1.2, Vec2(150, 40), 0.6);
  for (size_t i = 0; i < s.robots.size(); ++i) s.robots[i].max_accel = i == 1 ? 0.02 : 0.05;
  const double dt = 0.05;
  const ReferenceResult r = SolveSceneReference(
      Collocation(), testing::ParamVector(Collocation(), {{"tolerance", 1e-3}}), s, dt);
  ASSERT_TRUE(r.ok) << r.message;
  const std::vector<SceneReferenceSample>& x = r.scene_trajectory;
  ASSERT_GT(x.size(), 100u);
  EXPECT_EQ(x.front().t, 0.0);
  EXPECT_NEAR(x.back().t, r.optimal_time, 1e-9 * r.optimal_time);
  const size_t n = s.robots.size();
  for (size_t i = 0; i < n; ++i) {
    EXPECT_LT((x.front().positions[i] - s.start[i]).norm(), 1e-9);
    EXPECT_LT((x.back().positions[i] - s.goal[i]).norm(), 1e-6);
  }
  // Slack: 1e-6 relative, and the rounding of a second difference (1e-12 of the positions over
  // dt^2).
  constexpr double kSlack = 1e-6;
  for (size_t k = 1; k + 1 < x.size(); ++k) {
    const double h0 = x[k].t - x[k - 1].t, h1 = x[k + 1].t - x[k].t;
    for (size_t i = 0; i < n; ++i) {
      for (size_t j = i + 1; j < n; ++j) {
        EXPECT_NEAR((x[k].positions[i] - x[k].positions[j]).norm(),
                    (s.attachment[i] - s.attachment[j]).norm(), 1e-9);
      }
      const Vec2 v0 = (x[k].positions[i] - x[k - 1].positions[i]) / h0;
      const Vec2 v1 = (x[k + 1].positions[i] - x[k].positions[i]) / h1;
      EXPECT_LE(v0.norm(), s.robots[i].max_speed * (1 + kSlack)) << k << " " << i;
      if (h0 > dt / 2 && h1 > dt / 2) {  // not the short last step
        EXPECT_LE((v1 - v0).norm() / ((h0 + h1) / 2),
                  s.robots[i].max_accel * (1 + kSlack) + 1e-12 * 300 / (dt * dt))
            << k << " " << i;
      }
    }
  }
  // At rest at both ends: the first and last steps move by at most a dt^2 / 2.
  for (size_t i = 0; i < n; ++i) {
    const double a = s.robots[i].max_accel;
    EXPECT_LE((x[1].positions[i] - x[0].positions[i]).norm(), a * dt * dt / 2 * (1 + kSlack));
    const double last = x.back().t - x[x.size() - 2].t;
    EXPECT_LE((x.back().positions[i] - x[x.size() - 2].positions[i]).norm(),
              a * last * last / 2 * (1 + kSlack) + 1e-9);
  }
}

TEST(CollocationSolver, AMotionOfTheWholeInstanceChangesNothing) {
  for (const Instance& i : RandomInstances(3, 5)) {
    const ReferenceResult base = Solve(i);
    ASSERT_TRUE(base.ok) << base.message;
    Instance moved = i, swapped = i;
    const double th = 0.8, c = std::cos(th), s = std::sin(th);
    for (Vec2* p : {&moved.a_start, &moved.b_start, &moved.a_goal, &moved.b_goal}) {
      *p = Vec2(c * p->x() - s * p->y() + 40, s * p->x() + c * p->y() - 70);
    }
    std::swap(swapped.a_start, swapped.b_start);
    std::swap(swapped.a_goal, swapped.b_goal);
    for (const Instance& j : {moved, swapped}) {
      const ReferenceResult r = Solve(j);
      ASSERT_TRUE(r.ok) << r.message;
      EXPECT_NEAR(r.optimal_time, base.optimal_time, 2e-4 * base.optimal_time) << Describe(i);
    }
  }
}

// Collocation and Chen, Suzuki and Yamashita's analytic optimum, on the paper's family and on
// random instances of two equal robots. Collocation's time is the time of a motion it found, so
// it is never below the optimum; where both solve, it is within 1e-3 of Chen's.
TEST(CollocationSolver, CrossValidationAgainstChenOptimal) {
  const bool full = std::getenv("LADDER_CROSS_VALIDATION") != nullptr &&
                    std::string(std::getenv("LADDER_CROSS_VALIDATION")) == "full";
  std::vector<Instance> all;
  const std::vector<double> lengths =
      full ? std::vector<double>{200, 400, 800, 1600} : std::vector<double>{200, 800};
  const std::vector<double> alphas = full ? std::vector<double>{1, 2, 5, 10, 20, 30, 45, 60, 75, 89}
                                          : std::vector<double>{1, 5, 30, 89};
  for (double L : lengths) {
    for (double a : alphas) all.push_back(Family(L, a));
  }
  for (const Instance& i : RandomInstances(full ? 300 : 16, 16)) all.push_back(i);
  int both = 0, chen_failed = 0, collocation_failed = 0, local = 0;
  double worst = 0.0, mean = 0.0;
  std::string disagreements;
  for (const Instance& i : all) {
    const ReferenceResult chen = SolveChen(i), ours = Solve(i);
    if (!chen.ok) ++chen_failed;
    if (!ours.ok) {
      ++collocation_failed;
      disagreements += "  collocation failed (" + ours.message + "): " + Describe(i) + "\n";
    }
    if (!chen.ok || !ours.ok) continue;
    ++both;
    local += ours.status == LADDER_SOLUTION_LOCAL;
    const double rel = (ours.optimal_time - chen.optimal_time) / chen.optimal_time;
    worst = std::max(worst, std::abs(rel));
    mean += rel;
    // A motion faster than Chen's optimum beyond Chen's own end tolerance would refute one of them.
    if (rel > 1e-3 || rel < -1e-6) {
      std::ostringstream s;
      s.precision(10);
      s << "  collocation " << ours.optimal_time << " (" << SolutionStatusName(ours.status)
        << "), chen " << chen.optimal_time << " (" << SolutionStatusName(chen.status)
        << "), relative " << rel << ": " << Describe(i) << "\n";
      disagreements += s.str();
    }
  }
  std::printf(
      "%zu instances: both solved %d (collocation local in %d), chen unsolved %d, "
      "collocation unsolved %d; collocation - chen: mean %.3g, worst |%.3g| relative\n",
      all.size(), both, local, chen_failed, collocation_failed, mean / std::max(both, 1), worst);
  EXPECT_TRUE(disagreements.empty()) << "disagreements:\n" << disagreements;
  EXPECT_GE(both, static_cast<int>(all.size()) * 9 / 10);
}

}  // namespace
}  // namespace ladder
