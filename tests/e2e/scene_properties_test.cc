// Properties of runs of scenes with the real plugins (ideal_spring's scene functions; goal_seeker,
// and ALG1 and ALG2 of n robots) on random scenes of n = 2 ... 8 robots (docs/scenes.md): the
// payload stays rigid, a rigid motion of the whole scene changes N by at most one step, relabelling
// the robots changes nothing, and a run ends in collision exactly when an exact geometric check of
// this test's own (clipping against convex obstacles) finds an overlap on its recorded states. And
// the paper's instance as a scene of two robots agrees with the paper's path.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "instance.h"
#include "plugin_harness.h"
#include "scene_geometry.h"
#include "scene_model.h"
#include "simulation.h"

namespace ladder {
namespace {

constexpr double kPi = std::numbers::pi;

const PluginRegistry& Registry() {
  return testing::RegistryOf(LADDER_PLUGIN_DIR);
}

RunMetrics RunScene(const Scene& scene, std::vector<SceneSample>* states = nullptr,
                    const std::string& controller = "goal_seeker", int64_t max_steps = 20000) {
  const PluginInfo& w = Registry().Require(LADDER_KIND_WORLD, "ideal_spring");
  const PluginInfo& c = Registry().Require(LADDER_KIND_CONTROLLER, controller);
  return SimulateScene(w, testing::ParamVector(w, {}), c, testing::ParamVector(c, {}), scene,
                       SimulationOptions{0.5, max_steps}, nullptr, states);
}

// A random convex payload of n points (on a circle, in order), a start and a goal pose, random
// speeds and radii.
Scene RandomScene(std::mt19937& rng, size_t n) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  SceneSpec spec;
  spec.given = true;
  const double radius = 30 + 70 * u(rng);
  for (size_t i = 0; i < n; ++i) {
    const double a = 2 * kPi * (static_cast<double>(i) + 0.4 * u(rng)) / static_cast<double>(n);
    spec.payload.emplace_back(radius * std::cos(a), radius * std::sin(a));
  }
  spec.has_start_pose = spec.has_goal_pose = true;
  spec.start_pose = Pose{Vec2(400 * u(rng) - 200, 400 * u(rng) - 200), 2 * kPi * u(rng)};
  const double distance = 600 * u(rng);
  const double heading = 2 * kPi * u(rng);
  spec.goal_pose =
      Pose{spec.start_pose.position + distance * Vec2(std::cos(heading), std::sin(heading)),
           spec.start_pose.theta + kPi * (2 * u(rng) - 1)};
  for (size_t i = 0; i < n; ++i) {
    spec.max_speeds.push_back(0.5 + u(rng));
    spec.robot_radii.push_back(2 + 8 * u(rng));
  }
  return BuildScene(spec, nullptr, 1.0);
}

Vec2 Move(const Eigen::Matrix2d& r, const Vec2& shift, const Vec2& p) {
  return r * p + shift;
}

// The same scene moved by the rotation `angle` about the origin and the shift.
Scene Moved(const Scene& s, double angle, const Vec2& shift) {
  const Eigen::Matrix2d r{{std::cos(angle), -std::sin(angle)}, {std::sin(angle), std::cos(angle)}};
  Scene out = s;
  for (Vec2& p : out.start) p = Move(r, shift, p);
  for (Vec2& p : out.goal) p = Move(r, shift, p);
  for (auto& o : out.obstacles) {
    for (Vec2& v : o) v = Move(r, shift, v);
  }
  out.start_pose = RigidFit(out.attachment, out.start);
  out.goal_pose = RigidFit(out.attachment, out.goal);
  return out;
}

// The same scene with robot i called robot (i + k) % n: every per-robot list turned by k, which
// keeps the payload's points in order around it.
Scene Relabelled(const Scene& s, size_t k) {
  Scene out = s;
  const size_t n = s.robot_count();
  for (size_t i = 0; i < n; ++i) {
    const size_t j = (i + k) % n;
    out.attachment[j] = s.attachment[i];
    out.robots[j] = s.robots[i];
    out.start[j] = s.start[i];
    out.goal[j] = s.goal[i];
  }
  return out;
}

// The controllers of any number of robots these properties are checked for.
const char* const kControllers[] = {"goal_seeker", "alg1", "alg2"};

TEST(SceneProperties, ThePayloadStaysRigid) {
  for (const char* controller : kControllers) {
    SCOPED_TRACE(controller);
    std::mt19937 rng(5);
    for (size_t n = 2; n <= 8; ++n) {
      for (int k = 0; k < 4; ++k) {
        const Scene scene = RandomScene(rng, n);
        std::vector<SceneSample> states;
        const RunMetrics m = RunScene(scene, &states, controller);
        ASSERT_EQ(m.status, RunStatus::kReached) << m.error;
        ASSERT_EQ(states.size(), static_cast<size_t>(m.steps + 1));
        double worst = 0.0;
        for (const SceneSample& s : states) {
          for (size_t i = 0; i < n; ++i) {
            for (size_t j = i + 1; j < n; ++j) {
              const double now = (s.attachment[i] - s.attachment[j]).norm();
              const double body = (scene.attachment[i] - scene.attachment[j]).norm();
              worst = std::max(worst, std::abs(now - body) / scene.reference_length);
            }
          }
        }
        EXPECT_LE(worst, 1e-9) << "n = " << n;
      }
    }
  }
}

TEST(SceneProperties, ARigidMotionOfTheWholeSceneChangesNByAtMostOneStep) {
  for (const char* controller : kControllers) {
    SCOPED_TRACE(controller);
    std::mt19937 rng(6);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    int runs = 0;
    for (size_t n = 2; n <= 8; ++n) {
      for (int k = 0; k < 6; ++k) {
        const Scene scene = RandomScene(rng, n);
        const RunMetrics m = RunScene(scene, nullptr, controller);
        ASSERT_EQ(m.status, RunStatus::kReached) << m.error;
        const Scene moved = Moved(scene, 2 * kPi * u(rng), Vec2(1000 * u(rng), -500 * u(rng)));
        const RunMetrics mm = RunScene(moved, nullptr, controller);
        EXPECT_EQ(mm.status, RunStatus::kReached) << mm.error;
        EXPECT_LE(std::abs(mm.steps - m.steps), 1) << "n = " << n;
        EXPECT_NEAR(mm.max_sigma, m.max_sigma, 1e-6 * (1 + m.max_sigma)) << "n = " << n;
        ++runs;
      }
    }
    EXPECT_EQ(runs, 42);
  }
}

TEST(SceneProperties, RelabellingTheRobotsChangesNothing) {
  for (const char* controller : kControllers) {
    SCOPED_TRACE(controller);
    std::mt19937 rng(7);
    for (size_t n = 2; n <= 8; ++n) {
      for (int k = 0; k < 4; ++k) {
        const Scene scene = RandomScene(rng, n);
        const RunMetrics m = RunScene(scene, nullptr, controller);
        ASSERT_EQ(m.status, RunStatus::kReached) << m.error;
        for (size_t shift = 1; shift < n; ++shift) {
          const RunMetrics r = RunScene(Relabelled(scene, shift), nullptr, controller);
          EXPECT_EQ(r.status, m.status);
          EXPECT_EQ(r.steps, m.steps) << "n = " << n << ", shift " << shift;
          EXPECT_NEAR(r.max_sigma, m.max_sigma, 1e-9 * (1 + m.max_sigma));
          for (size_t i = 0; i < n; ++i) {
            const size_t j = (i + shift) % n;
            EXPECT_NEAR(r.path_length[j], m.path_length[i], 1e-9 * (1 + m.path_length[i]));
            EXPECT_NEAR(r.final_error[j], m.final_error[i], 1e-9);
          }
        }
      }
    }
  }
}

// An exact check of this test's own, for convex obstacles: a disc overlaps a convex polygon when
// its centre is inside or nearer than its radius to an edge; a polygon (or a segment) overlaps it
// when clipping it by the obstacle's half-planes leaves an area (a length).
double Cross2(const Vec2& a, const Vec2& b) {
  return a.x() * b.y() - a.y() * b.x();
}
std::vector<Vec2> CounterClockwise(std::vector<Vec2> poly) {
  double area = 0;
  for (size_t i = 0; i < poly.size(); ++i) area += Cross2(poly[i], poly[(i + 1) % poly.size()]);
  if (area < 0) std::reverse(poly.begin(), poly.end());
  return poly;
}
// Sutherland-Hodgman: `subject` clipped by the convex, counterclockwise `clip`.
std::vector<Vec2> Clip(std::vector<Vec2> subject, const std::vector<Vec2>& clip) {
  for (size_t e = 0; e < clip.size() && !subject.empty(); ++e) {
    const Vec2 &a = clip[e], &b = clip[(e + 1) % clip.size()];
    auto inside = [&](const Vec2& p) { return Cross2(b - a, p - a) >= 0; };
    std::vector<Vec2> out;
    for (size_t i = 0; i < subject.size(); ++i) {
      const Vec2 p = subject[i], q = subject[(i + 1) % subject.size()];
      const double dp = Cross2(b - a, p - a), dq = Cross2(b - a, q - a);
      if (inside(p)) out.push_back(p);
      if ((dp >= 0) != (dq >= 0)) out.emplace_back(p + (q - p) * (dp / (dp - dq)));
    }
    subject = std::move(out);
  }
  return subject;
}
double Area(const std::vector<Vec2>& poly) {
  double a = 0;
  for (size_t i = 0; i < poly.size(); ++i) a += Cross2(poly[i], poly[(i + 1) % poly.size()]);
  return std::abs(a) / 2;
}
// The length of [p, q] inside the convex, counterclockwise polygon (Cyrus-Beck).
double LengthInside(const Vec2& p, const Vec2& q, const std::vector<Vec2>& clip) {
  double lo = 0, hi = 1;
  for (size_t e = 0; e < clip.size(); ++e) {
    const Vec2 &a = clip[e], &b = clip[(e + 1) % clip.size()];
    const double dp = Cross2(b - a, p - a), dq = Cross2(b - a, q - a);
    if (dp < 0 && dq < 0) return 0;
    if (dp < 0) lo = std::max(lo, dp / (dp - dq));
    if (dq < 0) hi = std::min(hi, dp / (dp - dq));
  }
  return hi > lo ? (hi - lo) * (q - p).norm() : 0;
}
bool DiscMeets(const Vec2& c, double r, const std::vector<Vec2>& clip) {
  bool inside = true;
  double nearest = 1e300;
  for (size_t e = 0; e < clip.size(); ++e) {
    const Vec2 &a = clip[e], &b = clip[(e + 1) % clip.size()];
    inside = inside && Cross2(b - a, c - a) > 0;
    const double t = std::clamp((c - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    nearest = std::min(nearest, (c - (a + t * (b - a))).norm());
  }
  return inside || nearest < r;
}
bool Overlaps(const Scene& scene, const SceneSample& s) {
  for (const auto& raw : scene.obstacles) {
    const std::vector<Vec2> o = CounterClockwise(raw);
    for (size_t i = 0; i < scene.robot_count(); ++i) {
      if (DiscMeets(s.position[i], scene.robots[i].radius, o)) return true;
    }
    if (scene.robot_count() == 2) {
      if (LengthInside(s.attachment[0], s.attachment[1], o) > 1e-9) return true;
    } else if (Area(Clip(CounterClockwise(s.attachment), o)) > 1e-9) {
      return true;
    }
  }
  return false;
}

TEST(SceneProperties, CollisionIsReportedExactlyWhenAnExactCheckFindsAnOverlap) {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int collisions = 0, clear = 0;
  for (int trial = 0; trial < 140; ++trial) {
    const size_t n = 2 + trial % 7;
    Scene scene = RandomScene(rng, n);
    // A convex obstacle near the straight way from start to goal, not on the start or goal.
    const Vec2 from = scene.start_pose.position, to = scene.goal_pose.position;
    const Vec2 centre =
        from + (0.3 + 0.4 * u(rng)) * (to - from) + Vec2(200 * u(rng) - 100, 200 * u(rng) - 100);
    const double size = 10 + 40 * u(rng);
    std::vector<Vec2> obstacle;
    for (int k = 0; k < 5; ++k) {
      const double a = 2 * kPi * (k + 0.3 * u(rng)) / 5;
      obstacle.emplace_back(centre + size * Vec2(std::cos(a), std::sin(a)));
    }
    scene.obstacles = {obstacle};
    if (FindCollision(scene, scene.start, scene.start) ||
        FindCollision(scene, scene.goal, scene.goal)) {
      continue;  // BuildScene refuses such scenes
    }
    std::vector<SceneSample> states;
    const RunMetrics m = RunScene(scene, &states);
    ASSERT_TRUE(m.status == RunStatus::kReached || m.status == RunStatus::kCollision) << m.error;
    for (size_t t = 0; t < states.size(); ++t) {
      const bool last = t + 1 == states.size();
      const bool collided = last && m.status == RunStatus::kCollision;
      EXPECT_EQ(Overlaps(scene, states[t]), collided)
          << "trial " << trial << ", n = " << n << ", state " << t << " of " << states.size()
          << ": " << m.error;
    }
    (m.status == RunStatus::kCollision ? collisions : clear) += 1;
  }
  EXPECT_GT(collisions, 20);
  EXPECT_GT(clear, 20);
}

// The paper's instance run through the scene functions (ideal_spring's rigid fit, ALG1 through the
// host's adapter of the paper's observation) agrees with the paper's own path to rounding: the
// fit equals the centred ladder to rounding, so the steps agree within one and the rest closely.
TEST(SceneProperties, ThePapersInstanceThroughTheSceneFunctionsAgreesWithThePapersPath) {
  const PluginInfo& w = Registry().Require(LADDER_KIND_WORLD, "ideal_spring");
  for (const char* controller : {"alg1", "alg2"}) {
    const PluginInfo& c = Registry().Require(LADDER_KIND_CONTROLLER, controller);
    for (double L : {200.0, 800.0}) {
      for (double alpha : {1.0, 30.0, 60.0, 90.0}) {
        const Instance paper = PaperFamilyInstance(L, alpha, 100, 10, 1, 1);
        const SimulationOptions options{0.5, 20000};
        const RunMetrics p = Simulate(w, testing::ParamVector(w, {}), c,
                                      testing::ParamVector(c, {}), paper, options);
        const RunMetrics s =
            SimulateScene(w, testing::ParamVector(w, {}), c, testing::ParamVector(c, {}),
                          SceneOfInstance(paper), options);
        ASSERT_EQ(p.status, RunStatus::kReached) << p.error;
        ASSERT_EQ(s.status, RunStatus::kReached) << s.error;
        EXPECT_LE(std::abs(s.steps - p.steps), 1) << controller << " L " << L << " alpha " << alpha;
        EXPECT_NEAR(s.max_sigma, p.max_sigma, 1e-6 * (1 + p.max_sigma));
        EXPECT_NEAR(s.path_length_a, p.path_length_a, 1e-6 * p.path_length_a);
        EXPECT_NEAR(s.path_length_b, p.path_length_b, 1e-6 * p.path_length_b);
      }
    }
  }
}

}  // namespace
}  // namespace ladder
