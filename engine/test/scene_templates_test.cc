// The scene library (docs/scenes.md, "The scene library"): every template at its defaults poses a
// scene whose start and goal are free, with a payload of [scene] or the paper's ladder of
// [instance]; a template's scene scales with its lengths; the corridor's corner agrees with the
// theorem on the longest segment that turns it; seeds give the same scene on every run; and every
// refusal says what and where.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "config.h"
#include "error.h"
#include "experiment.h"
#include "plugin_harness.h"
#include "scene_geometry.h"
#include "scene_model.h"
#include "scene_templates.h"
#include "sweep.h"
#include "sweep_runner.h"
#include "text.h"

namespace ladder {
namespace {

constexpr double kPi = 3.141592653589793238462643383279502884;

constexpr const char* kPlugins = R"([world]
plugin = "scene_world"
[controller]
plugin = "scene_controller"
)";

// The payloads a template is tried with: the paper's ladder of [instance] (robots of radius 10,
// and of radius 0), a pentagon and a triangle of [scene].
const std::vector<std::string>& Payloads() {
  static const std::vector<std::string> payloads = {
      "[instance]\nladder_length = 100\nrobot_radius = 10\n[scene]\n",
      "[instance]\nladder_length = 100\nrobot_radius = 0\n[scene]\n",
      "[scene]\npolygon_sides = 5\npolygon_radius = 40\nrobot_radius = 8\n",
      "[scene]\npayload = [[0, 0], [80, 0], [40, 60]]\nrobot_radius = 6\n",
  };
  return payloads;
}

class SceneTemplatesTest : public ::testing::Test {
 protected:
  static const PluginRegistry& registry() {
    return testing::RegistryOf(std::string(LADDER_FIXTURE_ROOT) + "/plugins");
  }
  static ExperimentConfig Parse(const std::string& text,
                                const std::vector<std::string>& sets = {}) {
    return ParseConfig(text, "cfg.toml", sets, registry());
  }
  static Scene Build(const std::string& text, const std::vector<std::string>& sets = {}) {
    return BuildProblem(Parse(text, sets)).scene;
  }
  static std::string ErrorOf(const std::string& text, const std::vector<std::string>& sets = {}) {
    try {
      BuildProblem(Parse(text, sets));
    } catch (const InputError& e) {
      return e.what();
    }
    return "(no error)";
  }
  // A config of the fixtures' plugins, `payload` (one of Payloads()) and template `name` with
  // the [scene] lines `keys`.
  static std::string Config(const std::string& payload, const std::string& name,
                            const std::string& keys = "") {
    return std::string(kPlugins) + payload + "template = \"" + name + "\"\n" + keys;
  }
};

TEST_F(SceneTemplatesTest, EveryTemplateAtItsDefaultsPosesAFreeStartAndGoal) {
  ASSERT_EQ(SceneTemplateNames(), "corridor-corner, doorway, two-rooms, random-polygons, maze");
  for (const SceneTemplate& t : SceneTemplates()) {
    for (const std::string& payload : Payloads()) {
      SCOPED_TRACE(std::string(t.name) + " with " + payload);
      const ExperimentConfig c = Parse(Config(payload, t.name));
      const PointProblem p = BuildProblem(c);
      const Scene& s = p.scene;
      EXPECT_FALSE(p.paper);
      EXPECT_FALSE(p.instance);  // the template places the ladder: a scene of its own
      EXPECT_TRUE(s.has_bounds);
      EXPECT_FALSE(s.obstacles.empty());
      EXPECT_FALSE(FindCollision(s, s.start, s.start));
      EXPECT_FALSE(FindCollision(s, s.goal, s.goal));
      EXPECT_GT((s.goal_pose.position - s.start_pose.position).norm(), s.reference_length);
      // The template's name and every key of it, defaults too, are in the row's params.
      EXPECT_EQ(c.scene_params["template"], t.name);
      for (const ParamSpec& key : t.keys) {
        EXPECT_TRUE(c.scene_params.contains(key.spec.name)) << key.spec.name;
      }
      EXPECT_NE(c.ParamsJson().find(std::string("\"template\":\"") + t.name + "\""),
                std::string::npos);
      for (const auto& obstacle : s.obstacles) EXPECT_EQ(WhyNotSimple(obstacle), std::nullopt);
    }
  }
}

// The ladder of [instance] is the paper's segment with the instance's robots.
TEST_F(SceneTemplatesTest, TheInstancesLadderIsCarriedAsTheParallelSceneWouldBe) {
  const Scene s = Build(Config(Payloads()[0], "doorway"), {"instance.max_speed_b=0.5"});
  ASSERT_EQ(s.robot_count(), 2u);
  EXPECT_EQ(s.attachment[0], Vec2(-50, 0));
  EXPECT_EQ(s.attachment[1], Vec2(50, 0));
  EXPECT_EQ(s.robots[0].radius, 10.0);
  EXPECT_EQ(s.robots[0].max_speed, 1.0);
  EXPECT_EQ(s.robots[1].max_speed, 0.5);
  EXPECT_EQ(s.reference_length, 100.0);
  // The row describes the two-robot scene in the paper's frame.
  const PointResult r = RunSingle(Parse(Config(Payloads()[0], "corridor-corner")));
  EXPECT_TRUE(std::isfinite(r.row.L));
  EXPECT_TRUE(std::isfinite(r.row.alpha_deg));
  EXPECT_EQ(r.row.robot_count, 2);
  EXPECT_EQ(r.row.scene_sha256, SceneSha256(Build(Config(Payloads()[0], "corridor-corner"))));
}

// Multiplying every length key and the payload (and the robots' radii) by s multiplies every
// obstacle vertex, bound and start and goal position by s: each derived length is a multiple of
// the payload's diameter and the robots' radius.
TEST_F(SceneTemplatesTest, AScaledTemplateIsTheScaledScene) {
  struct Case {
    const char* name;
    std::vector<std::pair<std::string, double>> lengths;  // given lengths (the rest derived)
    std::string other;                                    // keys that are no lengths
  };
  const std::vector<Case> cases = {
      {"corridor-corner", {{"width_a", 100}, {"width_b", 95}}, ""},
      {"corridor-corner",
       {{"width_a", 100}, {"width_b", 120}, {"length_a", 300}, {"length_b", 250}},
       ""},
      {"doorway", {}, ""},
      {"doorway", {{"door_width", 40}, {"wall_thickness", 15}, {"room_height", 260}}, ""},
      {"two-rooms", {}, ""},
      {"two-rooms", {{"corridor_length", 60}, {"corridor_width", 110}}, ""},
      {"random-polygons", {}, "seed = 3\ncount = 10\n"},
      {"random-polygons", {{"size_min", 5}, {"size_max", 20}, {"width", 900}}, "count = 20\n"},
      {"maze", {}, "rows = 4\ncolumns = 3\nseed = 9\n"},
      {"maze", {{"cell_size", 200}, {"wall_thickness", 12}}, ""},
  };
  for (const Case& c : cases) {
    for (const double s : {2.0, 0.5, 3.0}) {
      SCOPED_TRACE(std::string(c.name) + " scaled by " + FormatNumber(s));
      auto config = [&](double k) {
        std::string keys = c.other;
        for (const auto& [name, value] : c.lengths)
          keys += name + " = " + FormatNumber(value * k) + "\n";
        return std::string(kPlugins) +
               "[scene]\npolygon_sides = 5\npolygon_radius = " + FormatNumber(40 * k) +
               "\nrobot_radius = " + FormatNumber(8 * k) + "\ntemplate = \"" + c.name + "\"\n" +
               keys;
      };
      const Scene one = Build(config(1.0));
      const Scene scaled = Build(config(s));
      const double tolerance = 1e-9 * one.reference_length * s;
      ASSERT_EQ(scaled.obstacles.size(), one.obstacles.size());
      for (size_t k = 0; k < one.obstacles.size(); ++k) {
        ASSERT_EQ(scaled.obstacles[k].size(), one.obstacles[k].size());
        for (size_t v = 0; v < one.obstacles[k].size(); ++v) {
          EXPECT_LE((scaled.obstacles[k][v] - s * one.obstacles[k][v]).norm(), tolerance)
              << "obstacle " << k << " vertex " << v;
        }
      }
      EXPECT_LE((scaled.bounds_min - s * one.bounds_min).norm(), tolerance);
      EXPECT_LE((scaled.bounds_max - s * one.bounds_max).norm(), tolerance);
      for (size_t i = 0; i < one.robot_count(); ++i) {
        EXPECT_LE((scaled.start[i] - s * one.start[i]).norm(), tolerance);
        EXPECT_LE((scaled.goal[i] - s * one.goal[i]).norm(), tolerance);
      }
    }
  }
}

// The corner's geometry is exact: leg A is x in [-length_a, width_b], y in [0, width_a]; leg B is
// x in [0, width_b], y in [0, width_a + length_b]; one obstacle fills the rest of the bounds.
TEST_F(SceneTemplatesTest, TheCornersGeometryIsTheDocumentedOne) {
  const Scene s = Build(Config(Payloads()[1], "corridor-corner",
                               "width_a = 80\nwidth_b = 60\nlength_a = 400\nlength_b = 300\n"));
  EXPECT_EQ(s.bounds_min, Vec2(-400, 0));
  EXPECT_EQ(s.bounds_max, Vec2(60, 380));
  ASSERT_EQ(s.obstacles.size(), 1u);
  EXPECT_EQ(s.obstacles[0],
            (std::vector<Vec2>{Vec2(-400, 80), Vec2(0, 80), Vec2(0, 380), Vec2(-400, 380)}));
  // Start on leg A's centre line along x, goal on leg B's along y, each near its leg's far end.
  EXPECT_NEAR(s.start_pose.position.y(), 40.0, 1e-12);
  EXPECT_EQ(s.start_pose.theta, 0.0);
  EXPECT_NEAR(s.goal_pose.position.x(), 30.0, 1e-12);
  EXPECT_EQ(s.goal_pose.theta, 0.5 * kPi);
  EXPECT_NEAR(std::min(s.start[0].x(), s.start[1].x()), -400 + 1.0, 1e-9);  // margin 1 % of l
  EXPECT_NEAR(std::max(s.goal[0].y(), s.goal[1].y()), 380 - 1.0, 1e-9);
  // Derived lengths: diameter + 2 r + the other leg's width.
  const Scene derived =
      Build(Config(Payloads()[0], "corridor-corner", "width_a = 80\nwidth_b = 60\n"));
  EXPECT_EQ(derived.bounds_min, Vec2(-(100 + 20 + 60), 0));
  EXPECT_EQ(derived.bounds_max, Vec2(60, 80 + 100 + 20 + 80));
}

// A segment of length l (robots of radius 0) turns the corner of legs a and b exactly when
// l <= (a^(2/3) + b^(2/3))^(3/2). Placed through the inner corner (0, a) at angle phi, the segment
// is free exactly when its length is at most a / sin(phi) + b / cos(phi), whose least value over
// phi is that bound, at tan(phi) = (a / b)^(1/3); checked with the engine's collision test on the
// built scene, without a planner.
TEST_F(SceneTemplatesTest, TheCornerAgreesWithTheTheoremOfTheLongestSegmentThatTurnsIt) {
  for (const auto& widths : std::vector<std::pair<double, double>>{
           {100, 100}, {60, 140}, {150, 40}, {1, 1}, {30, 30.5}}) {
    const double a = widths.first;
    const double b = widths.second;
    const double bound = std::pow(std::pow(a, 2.0 / 3) + std::pow(b, 2.0 / 3), 1.5);
    const double critical = std::atan(std::cbrt(a / b));
    auto scene_of = [&](double l) {
      return Build(std::string(kPlugins) +
                   "[instance]\nrobot_radius = 0\nladder_length = " + FormatNumber(l) +
                   "\n[scene]\ntemplate = \"corridor-corner\"\nwidth_a = " + FormatNumber(a) +
                   "\nwidth_b = " + FormatNumber(b) + "\n");
    };
    const Vec2 corner(0, a);
    // The segment through the corner at angle phi, the corner `s` from its lower end.
    auto placed = [&](double l, double phi, double s) {
      const Vec2 u(std::cos(phi), std::sin(phi));
      return std::vector<Vec2>{corner - s * u, corner + (l - s) * u};
    };
    // At the bound, the segment at the critical angle touching the inner corner and both outer
    // walls is free (contact only), and its ends are on the walls.
    {
      SCOPED_TRACE("a = " + FormatNumber(a) + ", b = " + FormatNumber(b) + ", l = bound");
      const Scene scene = scene_of(bound);
      const std::vector<Vec2> p = placed(bound, critical, a / std::sin(critical));
      EXPECT_NEAR(p[0].y(), 0.0, 1e-9 * bound);
      EXPECT_NEAR(p[1].x(), b, 1e-9 * bound);
      EXPECT_FALSE(FindCollision(scene, p, p));
      // Moved into the walls by a little, it collides: the placement is the touching one.
      const std::vector<Vec2> deeper =
          placed(bound * 1.001, critical, a / std::sin(critical) * 1.0005);
      EXPECT_TRUE(FindCollision(scene, deeper, deeper));
    }
    for (const double factor : {1.01, 0.99}) {
      const double l = factor * bound;
      SCOPED_TRACE("a = " + FormatNumber(a) + ", b = " + FormatNumber(b) +
                   ", l = " + FormatNumber(factor) + " bound");
      const Scene scene = scene_of(l);
      int blocked = 0;
      for (int k = 1; k < 900; ++k) {  // phi over (0, 90) degrees, every 0.1 degree
        const double phi = k * 0.1 * kPi / 180;
        const double longest = a / std::sin(phi) + b / std::cos(phi);
        // Too near the boundary for the grid of placements to tell.
        if (std::abs(longest - l) < 0.005 * l) continue;
        bool free = false;
        for (int j = 0; j <= 400 && !free; ++j) {
          const std::vector<Vec2> p = placed(l, phi, l * j / 400.0);
          free = !FindCollision(scene, p, p);
        }
        EXPECT_EQ(free, l < longest) << "phi = " << phi * 180 / kPi << " degrees";
        if (!free) ++blocked;
      }
      // Beyond the bound, a band of angles about the critical one is blocked in every placement
      // touching the corner: no motion turns the corner; below it, none is.
      if (factor > 1) {
        EXPECT_GT(blocked, 0);
        for (int j = 0; j <= 400; ++j) {
          const std::vector<Vec2> p = placed(l, critical, l * j / 400.0);
          EXPECT_TRUE(FindCollision(scene, p, p)) << j;
        }
      } else {
        EXPECT_EQ(blocked, 0);
      }
    }
  }
}

TEST_F(SceneTemplatesTest, ASeedGivesTheSameSceneOnEveryRunAndEveryPlatform) {
  // std::mt19937_64's sequence is the standard's (its 10000th output of the default seed), and
  // the doubles come from its raw output alone.
  std::mt19937_64 rng;
  rng.discard(9999);
  EXPECT_EQ(rng(), 9981545732273789042ULL);
  EXPECT_EQ(UnitDouble(0), 0.0);
  EXPECT_EQ(UnitDouble(~0ULL), 1.0 - 0x1.0p-53);
  EXPECT_EQ(UnitDouble(1ULL << 63), 0.5);
  for (const char* name : {"random-polygons", "maze"}) {
    SCOPED_TRACE(name);
    std::set<std::string> hashes;
    for (int seed = 0; seed < 6; ++seed) {
      const std::string text = Config(Payloads()[0], name, "seed = " + std::to_string(seed) + "\n");
      const std::string hash = SceneSha256(Build(text));
      EXPECT_EQ(SceneSha256(Build(text)), hash);
      hashes.insert(hash);
    }
    EXPECT_EQ(hashes.size(), 6u);  // different seeds, different scenes
  }
  // The hashes of two seeds, pinned: a change of the generators or of the RNG's use shows here.
  EXPECT_EQ(SceneSha256(Build(Config(Payloads()[0], "random-polygons", "seed = 7\n"))),
            "27f4943d2c44ede67bcf8977a5f8495e488f56815e7ba132cf26d9d65ef133f9");
  EXPECT_EQ(SceneSha256(Build(Config(Payloads()[0], "maze", "seed = 1\n"))),
            "92a766655338d179c88a8d9fb3a8867e992c606a7602aecaf3546b1598016eed");
}

// The maze is a spanning tree of its cells: rows x columns cells, rows x columns - 1 openings, so
// (rows - 1) columns + rows (columns - 1) - (rows columns - 1) inner walls.
TEST_F(SceneTemplatesTest, TheMazeIsASpanningTreeOfItsCells) {
  for (int seed = 0; seed < 5; ++seed) {
    for (const auto& [rows, columns] : std::vector<std::pair<int, int>>{{3, 4}, {1, 5}, {6, 2}}) {
      const Scene s =
          Build(Config(Payloads()[2], "maze",
                       "rows = " + std::to_string(rows) + "\ncolumns = " + std::to_string(columns) +
                           "\nseed = " + std::to_string(seed) + "\n"));
      const int walls = (rows - 1) * columns + rows * (columns - 1) - (rows * columns - 1);
      EXPECT_EQ(s.obstacles.size(), static_cast<size_t>(walls)) << rows << " x " << columns;
    }
  }
}

TEST_F(SceneTemplatesTest, ExplicitStartGoalObstaclesAndBoundsWithATemplate) {
  const std::string base = Config(Payloads()[0], "two-rooms");
  const Scene plain = Build(base);
  // start and goal replace the template's.
  const Scene moved = Build(base + "start = [" + FormatNumber(plain.start_pose.position.x()) +
                            ", " + FormatNumber(plain.start_pose.position.y()) + ", 60]\ngoal = [" +
                            FormatNumber(plain.goal_pose.position.x()) + ", " +
                            FormatNumber(plain.goal_pose.position.y()) + ", 120]\n");
  EXPECT_NEAR(moved.start_pose.theta, kPi / 3, 1e-15);
  EXPECT_NEAR(moved.goal_pose.theta, 2 * kPi / 3, 1e-15);
  EXPECT_EQ(moved.obstacles, plain.obstacles);
  // obstacles are added after the template's; bounds replace the template's.
  const Scene more = Build(base +
                           "obstacles = [[[10, 10], [20, 10], [15, 18]]]\n"
                           "bounds = [[-10, -10], [1000, 500]]\n");
  ASSERT_EQ(more.obstacles.size(), plain.obstacles.size() + 1);
  EXPECT_EQ(more.obstacles.back(), (std::vector<Vec2>{Vec2(10, 10), Vec2(20, 10), Vec2(15, 18)}));
  EXPECT_EQ(more.bounds_min, Vec2(-10, -10));
  EXPECT_EQ(more.bounds_max, Vec2(1000, 500));
  // An added obstacle on the start is refused as any scene's, naming the template.
  EXPECT_EQ(ErrorOf(base, {"scene.obstacles=[[[" + FormatNumber(plain.start[0].x() - 1) + ", " +
                           FormatNumber(plain.start[0].y() - 1) + "], [" +
                           FormatNumber(plain.start[0].x() + 1) + ", " +
                           FormatNumber(plain.start[0].y() - 1) + "], [" +
                           FormatNumber(plain.start[0].x()) + ", " +
                           FormatNumber(plain.start[0].y() + 1) + "]]]"}),
            "cfg.toml:8:1: scene template 'two-rooms': the scene's start is in collision: robot 0 "
            "meets obstacle 2; move the payload's start or the obstacle");
}

TEST_F(SceneTemplatesTest, EveryRefusalSaysWhatAndWhere) {
  const std::string ladder = Payloads()[0];
  EXPECT_EQ(ErrorOf(Config(ladder, "corridor")),
            "cfg.toml:9:12: scene.template = \"corridor\" is not a template of the scene library; "
            "the templates are: corridor-corner, doorway, two-rooms, random-polygons, maze; did "
            "you mean 'corridor-corner'?");
  EXPECT_EQ(ErrorOf(Config(ladder, "doorway", "width_a = 50\n")),
            "cfg.toml:10:1: scene.width_a is a key of the scene template corridor-corner, not of "
            "template \"doorway\"; remove it (the keys of \"doorway\" are: door_width, "
            "wall_thickness, room_width, room_height)");
  EXPECT_EQ(ErrorOf(Config(ladder, "doorway", "seed = 5\n")),
            "cfg.toml:10:1: scene.seed is a key of the scene templates random-polygons and maze, "
            "not of template \"doorway\"; remove it (the keys of \"doorway\" are: door_width, "
            "wall_thickness, room_width, room_height)");
  EXPECT_EQ(ErrorOf(std::string(kPlugins) +
                    "[instance]\nL = 200\nalpha_deg = 10\n[scene]\nwidth_b = 50\n"),
            "cfg.toml:9:1: scene.width_b is a key of the scene template corridor-corner, but "
            "[scene] gives no template; give template = \"corridor-corner\" or remove width_b");
  EXPECT_EQ(ErrorOf(Config(ladder, "corridor-corner"), {"scene.width_a=0"}),
            "--set scene.width_a: scene.width_a = 0 is out of range; scene template "
            "'corridor-corner' declares width_a (double, default 100, range [1e-100, 1e+100]) — "
            "corridor-corner: leg A's width, its free region y in [0, width_a]");
  EXPECT_EQ(ErrorOf(Config(ladder, "maze", "rows = 0\n")),
            "cfg.toml:10:8: scene.rows = 0 is out of range; scene template 'maze' declares rows "
            "(int, default 3, range [1, 64]) — maze: the number of rows of cells");
  EXPECT_EQ(ErrorOf(Config(ladder, "doorway", "door_width = \"wide\"\n")),
            "cfg.toml:10:14: scene.door_width must be a number, not string \"wide\"; scene "
            "template 'doorway' declares door_width (double, default 0, range [0, 1e+100])");
  // [instance] places the ladder, or a template does, not both; without a template it must.
  EXPECT_EQ(ErrorOf(std::string(kPlugins) +
                    "[instance]\nL = 200\nalpha_deg = 10\n[scene]\ntemplate = \"maze\"\n"),
            "cfg.toml:5:1: [instance] places the ladder (L and alpha_deg, or the explicit points), "
            "but [scene] template = \"maze\" places it too; remove them from [instance] (the "
            "template gives the start and goal; scene.start and scene.goal override them)");
  EXPECT_EQ(ErrorOf(std::string(kPlugins) + "[instance]\nladder_length = 100\n"),
            "cfg.toml:5:1: [instance] describes no instance: give L and alpha_deg (the paper's "
            "family) or a_start, b_start, a_goal, b_goal");
  EXPECT_EQ(ErrorOf(std::string(kPlugins) + "[scene]\ntemplate = \"maze\"\n"),
            "cfg.toml:5:1: [scene] template = \"maze\" needs a payload to place: give payload = "
            "[[x, y], ...] (or polygon_sides and polygon_radius) in [scene], or an [instance] of "
            "the paper's ladder (ladder_length, robot_radius, max_speed, without L and "
            "alpha_deg)");
  // Keys that cannot make a scene.
  EXPECT_EQ(ErrorOf(Config(ladder, "corridor-corner", "width_a = 15\n")),
            "cfg.toml:8:1: scene template 'corridor-corner': the payload lying along leg A needs "
            "width_a >= 20 (its extent across the leg plus both robots' radii), but width_a = 15; "
            "widen leg A");
  EXPECT_EQ(ErrorOf(Config(ladder, "random-polygons",
                           "count = 1\nsize_min = 40\nwidth = 230\nheight = 85\n")),
            "cfg.toml:8:1: scene template 'random-polygons': placed only 0 of count = 1 polygons "
            "clear of the start and goal in 200 draws; give fewer or smaller polygons, or a larger "
            "field");
}

// A sweep over a template's key resolves each point exactly as the whole document does.
TEST_F(SceneTemplatesTest, SweepsOverTemplateKeysResolveAsWholeDocuments) {
  const std::string text = Config(Payloads()[1], "corridor-corner") +
                           "[sweep]\n\"scene.width_a\" = [50, 100, 0, 150]\n"
                           "\"instance.ladder_length\" = [100, 200]\n";
  const SweepPlan plan = SweepPlan::Parse(text, "cfg.toml");
  ASSERT_EQ(plan.size(), 8u);
  const ConfigDocument document(text, "cfg.toml", {});
  const PointResolver resolver(document, registry());
  std::set<std::string> hashes;
  for (uint64_t i = 0; i < plan.size(); ++i) {
    std::string whole, part, whole_json, part_json;
    try {
      const ExperimentConfig c = document.Resolve(registry(), plan.Overrides(i));
      whole = c.ResolvedJson().dump() + SceneSha256(BuildProblem(c).scene);
      whole_json = c.ParamsJson();
    } catch (const InputError& e) {
      whole = e.what();
    }
    try {
      const ExperimentConfig c = resolver.Resolve(plan.Overrides(i), &part_json);
      part = c.ResolvedJson().dump() + SceneSha256(BuildProblem(c).scene);
    } catch (const InputError& e) {
      part = e.what();
      part_json = "";
    }
    EXPECT_EQ(part, whole) << plan.PointKey(i);
    EXPECT_EQ(part_json, whole_json) << plan.PointKey(i);
    if (!part_json.empty()) hashes.insert(part);
  }
  EXPECT_EQ(hashes.size(), 6u);  // width_a = 0 is refused for both lengths
}

}  // namespace
}  // namespace ladder
