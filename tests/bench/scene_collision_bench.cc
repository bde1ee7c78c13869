// The collision check of one state of a scene's run, as the run loop makes it after every step:
// FindCollision over every robot disc and the payload against every obstacle and the bounds,
// then the clearance of the free state (docs/scenes.md, "Collisions"). The scene is a corridor
// with a right-angle corner (the walls as 6 convex obstacles, bounds) carrying the paper's ladder,
// or a pentagon carried by 5 robots; the states are evenly spread along a path round the corner.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "scene_model.h"

namespace ladder {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Corridors of width 120 along x (y in [0, 120]) and then up along y (x in [880, 1000]), walled by
// 6 rectangles, inside the bounds [-100, -100] to [1100, 1100].
std::vector<std::vector<Vec2>> CornerWalls() {
  const auto box = [](double x0, double y0, double x1, double y1) {
    return std::vector<Vec2>{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  };
  return {box(-100, -100, 1100, 0), box(-100, 120, 440, 1100),  box(440, 120, 880, 1100),
          box(1000, 0, 1100, 540),  box(1000, 540, 1100, 1100), box(-100, 0, -60, 120)};
}

Scene CornerScene(size_t robots) {
  SceneSpec spec;
  spec.given = true;
  if (robots == 2) {
    spec.payload = {Vec2(-50, 0), Vec2(50, 0)};
  } else {
    for (size_t i = 0; i < robots; ++i) {
      const double a = 2 * kPi * static_cast<double>(i) / static_cast<double>(robots);
      spec.payload.emplace_back(40 * std::cos(a), 40 * std::sin(a));
    }
  }
  spec.has_start_pose = spec.has_goal_pose = true;
  spec.start_pose = Pose{Vec2(100, 60), 0.0};
  spec.goal_pose = Pose{Vec2(940, 1000), kPi / 2};
  spec.robot_radius = 5;
  spec.obstacles = CornerWalls();
  spec.has_bounds = true;
  spec.bounds_min = Vec2(-100, -100);
  spec.bounds_max = Vec2(1100, 1100);
  return BuildScene(spec, nullptr, 1.0);
}

// `count` free states along the corridors: the payload's centre along x, then up, turning by a
// quarter turn as it goes.
struct States {
  std::vector<std::vector<Vec2>> positions;
};
States Along(const Scene& scene, size_t count) {
  States s;
  for (size_t k = 0; k < count; ++k) {
    const double f = static_cast<double>(k) / static_cast<double>(count - 1);
    const Vec2 centre = f < 0.5 ? Vec2(100 + 1680 * f, 60) : Vec2(940, 60 + 1880 * (f - 0.5));
    const double theta = f * kPi / 2;
    std::vector<Vec2>& p = s.positions.emplace_back();
    for (const Vec2& q : scene.attachment) {
      p.emplace_back(centre.x() + std::cos(theta) * q.x() - std::sin(theta) * q.y(),
                     centre.y() + std::sin(theta) * q.x() + std::cos(theta) * q.y());
    }
  }
  return s;
}

void BM_CollisionCheck(benchmark::State& state) {
  const Scene scene = CornerScene(static_cast<size_t>(state.range(0)));
  const States states = Along(scene, 256);
  int64_t checked = 0, collided = 0;
  for (auto _ : state) {
    for (const std::vector<Vec2>& p : states.positions) {
      if (FindCollision(scene, p, p)) {
        ++collided;
      } else {
        benchmark::DoNotOptimize(ClearanceOfFreeState(scene, p, p));
      }
      ++checked;
    }
  }
  state.SetItemsProcessed(checked);
  state.counters["colliding_share"] = static_cast<double>(collided) / static_cast<double>(checked);
}

BENCHMARK(BM_CollisionCheck)->Arg(2)->Arg(5)->Unit(benchmark::kNanosecond);

}  // namespace
}  // namespace ladder

BENCHMARK_MAIN();
