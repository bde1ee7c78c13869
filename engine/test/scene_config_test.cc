// [scene] in configs (docs/scenes.md): what it resolves to, where each refusal points, scene
// files, and sweeps over scene keys resolved exactly as whole documents are.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cli_runner.h"
#include "config.h"
#include "error.h"
#include "experiment.h"
#include "plugin_harness.h"
#include "sha256.h"
#include "sweep.h"
#include "sweep_runner.h"
#include "text.h"

namespace ladder {
namespace {

namespace fs = std::filesystem;

constexpr const char* kScene = R"(name = "s"
[world]
plugin = "scene_world"
[controller]
plugin = "scene_controller"
[scene]
payload = [[0, 0], [100, 0], [50, 80]]
start = [0, 0, 0]
goal = [400, 0, 30]
)";

class SceneConfigTest : public ::testing::Test {
 protected:
  static const PluginRegistry& registry() {
    return testing::RegistryOf(std::string(LADDER_FIXTURE_ROOT) + "/plugins");
  }
  static ExperimentConfig Parse(const std::string& text, const std::vector<std::string>& sets = {},
                                const std::string& source = "cfg.toml") {
    return ParseConfig(text, source, sets, registry());
  }
  static std::string ErrorOf(const std::string& text, const std::vector<std::string>& sets = {},
                             const std::string& source = "cfg.toml") {
    try {
      const ExperimentConfig c = Parse(text, sets, source);
      BuildProblem(c);
    } catch (const InputError& e) {
      return e.what();
    }
    return "(no error)";
  }
};

TEST_F(SceneConfigTest, AScenePosesTheWholeInstance) {
  const ExperimentConfig c = Parse(kScene);
  EXPECT_FALSE(c.has_instance);
  EXPECT_TRUE(c.scene.given);
  ASSERT_EQ(c.scene.payload.size(), 3u);
  EXPECT_TRUE(c.scene.has_goal_pose);
  EXPECT_DOUBLE_EQ(c.scene.goal_pose.theta, 3.141592653589793 / 6);
  EXPECT_EQ(c.scene.location, "cfg.toml:6:1");
  EXPECT_EQ(c.ResolvedJson().contains("instance"), false);
  EXPECT_EQ(c.ResolvedJson()["scene"]["payload"].dump(), "[[0.0,0.0],[100.0,0.0],[50.0,80.0]]");
  // The robots' defaults are the paper's, and in params only when set.
  EXPECT_FALSE(c.scene_params.contains("max_speed"));
  EXPECT_EQ(c.scene_params["contact_tolerance"], 1e-9);
  const PointProblem p = BuildProblem(c);
  EXPECT_FALSE(p.paper);
  EXPECT_FALSE(p.instance);
  EXPECT_EQ(p.scene.robot_count(), 3u);
  EXPECT_EQ(p.scene.robots[2].max_speed, 1.0);
  EXPECT_EQ(p.scene.robots[2].radius, 10.0);
  EXPECT_EQ(p.scene.robots[2].max_accel, HUGE_VAL);
}

TEST_F(SceneConfigTest, ARegularPolygonAndPerRobotCapabilities) {
  const ExperimentConfig c =
      Parse(std::string(kScene),
            {"scene.payload=[[0, 0], [1, 0]]"});  // replaced below by the polygon's sweep
  EXPECT_EQ(c.scene.payload.size(), 2u);
  std::string text = kScene;
  text.replace(text.find("payload = [[0, 0], [100, 0], [50, 80]]"), 38,
               "polygon_sides = 5\npolygon_radius = 40\nmax_speeds = [1, 1, 0.5, 1, 1]\n"
               "max_accel = 2");
  const PointProblem p = BuildProblem(Parse(text));
  ASSERT_EQ(p.scene.robot_count(), 5u);
  EXPECT_DOUBLE_EQ(p.scene.attachment[0].x(), 40.0);
  EXPECT_NEAR((p.scene.attachment[1] - p.scene.attachment[0]).norm(),
              2 * 40 * std::sin(3.141592653589793 / 5), 1e-12);
  EXPECT_EQ(p.scene.robots[2].max_speed, 0.5);
  EXPECT_EQ(p.scene.robots[4].max_accel, 2.0);
  EXPECT_EQ(p.scene.Needs(),
            static_cast<uint32_t>(LADDER_SCENE_MANY_ROBOTS | LADDER_SCENE_UNEQUAL_ROBOTS));
}

TEST_F(SceneConfigTest, ThePapersInstanceWithObstaclesIsASceneOfItsOwn) {
  const std::string text = R"([world]
plugin = "scene_world"
[controller]
plugin = "scene_controller"
[instance]
L = 400
alpha_deg = 30
[scene]
obstacles = [[[150, 200], [250, 200], [200, 300]]]
)";
  const ExperimentConfig c = Parse(text);
  EXPECT_TRUE(c.has_instance);
  const PointProblem p = BuildProblem(c);
  ASSERT_TRUE(p.instance);
  EXPECT_FALSE(p.paper);
  EXPECT_EQ(p.scene.Needs(), static_cast<uint32_t>(LADDER_SCENE_OBSTACLES));
  EXPECT_EQ(p.scene.start[0], p.instance->a_start);
  // The same instance without the obstacle runs the paper's path, with plugins that have it.
  std::string plain = text.substr(0, text.find("[scene]"));
  plain.replace(plain.find("scene_world"), 11, "kinematic");
  plain.replace(plain.find("scene_controller"), 16, "go_to_goal");
  EXPECT_TRUE(BuildProblem(Parse(plain)).paper);
  EXPECT_FALSE(BuildProblem(Parse(text.substr(0, text.find("[scene]")))).paper);
}

TEST_F(SceneConfigTest, EachBadSceneIsRefusedSayingWhereAndWhat) {
  auto error = [&](const std::string& replace, const std::string& with) {
    std::string text = kScene;
    text.replace(text.find(replace), replace.size(), with);
    return ErrorOf(text);
  };
  EXPECT_EQ(error("[[0, 0], [100, 0], [50, 80]]", "[[0, 0]]"),
            "cfg.toml:7:11: scene.payload has 1 attachment point; a payload is carried by at "
            "least 2 robots: give at least 2 points");
  EXPECT_EQ(error("[[0, 0], [100, 0], [50, 80]]", "[[0, 0], [100, 0], [0, 0]]"),
            "cfg.toml:7:11: scene.payload's points 0 and 2 coincide at (0, 0); each robot "
            "carries its own attachment point: give distinct points");
  EXPECT_EQ(error("[[0, 0], [100, 0], [50, 80]]", "[[0, 0], [100, 0], [0, 100], [120, 100]]"),
            "cfg.toml:7:11: scene.payload is not a simple polygon: edges 1 and 3 cross or touch; "
            "give the attachment points in order around the payload");
  EXPECT_EQ(error("goal = [400, 0, 30]",
                  "goal = [400, 0, 30]\nobstacles = [[[0, 500], [10, 500], [10, 600]],\n"
                  "  [[0, 0], [10, 10], [0, 10], [12, 0]]]"),
            "cfg.toml:11:3: scene.obstacles[1] is not a simple polygon: edges 0 and 2 cross or "
            "touch; give its vertices in order around it, without crossings");
  EXPECT_EQ(error("[[0, 0], [100, 0], [50, 80]]", "[[0, 0], [100, \"x\"]]"),
            "cfg.toml:7:20: scene.payload[1] must be a point [x, y] of two numbers, but its y is "
            "string \"x\"");
  EXPECT_EQ(error("start = [0, 0, 0]", "start = [0, 0]"),
            "cfg.toml:8:9: scene.start must be a pose [x, y, theta_deg] of three numbers, not an "
            "array of 2 values");
  EXPECT_EQ(error("start = [0, 0, 0]", "start_points = [[0, 0], [100, 0], [50, 81]]"),
            "cfg.toml:6:1: [scene] start_points are not congruent with the payload: point 0 (0, "
            "0) is 0.33333333333333215 from the best rigid placement of the payload (0, "
            "0.33333333333333215) (allowed: 9.999999999999999e-05, 1e-6 of the payload's "
            "diameter); give points of a rigid image of the payload, or a pose");
  EXPECT_EQ(error("goal = [400, 0, 30]", "goal = [400, 0, 30]\nmax_speeds = [1, 0]"),
            "cfg.toml:10:18: scene.max_speeds[1] = 0 is out of range; [scene] declares "
            "max_speeds (list of numbers in [1e-100, 1e+100], no default) — each robot's max "
            "speed [v_0, v_1, ...]");
  EXPECT_EQ(error("goal = [400, 0, 30]", "goal = [400, 0, 30]\nbounds = [[0, 0], [-5, 10]]"),
            "cfg.toml:10:10: scene.bounds = [(0, 0), (-5, 10)] encloses nothing; give [[x_min, "
            "y_min], [x_max, y_max]] with each min below its max");
  EXPECT_EQ(error("goal = [400, 0, 30]",
                  "goal = [400, 0, 30]\nobstacles = [[[40, 20], [60, 20], [50, 40]]]"),
            "cfg.toml:6:1: the scene's start is in collision: the payload meets obstacle 0; move "
            "the payload's start or the obstacle");
  EXPECT_EQ(error("goal = [400, 0, 30]",
                  "goal = [400, 0, 30]\nobstacles = [[[1e300, 0], [2e300, 0], [1e300, 1e300]]]"),
            "cfg.toml:6:1: scene.obstacles[0] has the point (1e+300, 0), beyond 1e+06 payload "
            "diameters from the origin; move the obstacle nearer or rescale the scene");
  EXPECT_EQ(error("goal = [400, 0, 30]",
                  "goal = [400, 0, 30]\nbounds = [[-1.7e308, -1.7e308], [1.7e308, 1.7e308]]"),
            "cfg.toml:6:1: scene.bounds reach beyond 1e+06 payload diameters from the origin; give "
            "bounds nearer the scene, or none for an unbounded plane");
  EXPECT_EQ(error("[scene]", "[scene]\npolygon_sides = 4"),
            "cfg.toml:8:11: [scene] gives both payload and a regular polygon (polygon_sides, "
            "polygon_radius); give one or the other");
}

TEST_F(SceneConfigTest, InstanceAndSceneAreOneOrTheOther) {
  EXPECT_EQ(ErrorOf(std::string(kScene) + "[instance]\nL = 200\nalpha_deg = 10\n"),
            "cfg.toml:6:1: [scene] gives a payload and the config also has [instance]; a scene "
            "with a payload poses the whole instance (robots, start, goal): remove [instance], "
            "or remove the payload from [scene] to add obstacles to the paper's instance");
  // Without either, the message a config without [instance] always had.
  EXPECT_EQ(ErrorOf("[world]\nplugin = \"kinematic\"\n[controller]\nplugin = \"go_to_goal\"\n"),
            "cfg.toml: missing [instance]: give L and alpha_deg (the paper's family) or the "
            "explicit points a_start, b_start, a_goal, b_goal");
  EXPECT_EQ(ErrorOf("[world]\nplugin = \"kinematic\"\n[controller]\nplugin = \"go_to_goal\"\n"
                    "[instance]\nL = 200\nalpha_deg = 10\n[scene]\nmax_speeds = [1, 2]\n"),
            "cfg.toml:8:1: [scene] gives robots' starts, goals or capabilities but no payload; "
            "give payload = [[x, y], ...] (or polygon_sides and polygon_radius), or set the "
            "paper's instance in [instance] and only obstacles and bounds in [scene]");
}

TEST_F(SceneConfigTest, PluginsThatCannotHandleTheSceneAreRefusedBeforeAnythingRuns) {
  EXPECT_EQ(ErrorOf(kScene, {"controller.plugin=go_to_goal"}),
            "cfg.toml:6:1: controller 'go_to_goal' handles only the paper's scene (two equal "
            "robots, a segment, the empty plane: it has no scene functions of plugin ABI 1.4), "
            "but this scene has more than two robots; choose a controller that handles such "
            "scenes ('ladder plugins' lists the scenes each handles beyond the paper's)");
  EXPECT_EQ(ErrorOf(kScene, {"scene.robot_radii=[1, 2, 3]", "controller.plugin=many_only"}),
            "cfg.toml:6:1: controller 'many_only' does not declare that it handles robots of "
            "different capabilities, which this scene has; choose a controller that does "
            "('ladder plugins' lists the scenes each handles beyond the paper's)");
  EXPECT_NE(ErrorOf(kScene, {"solver.plugin=lower_bound"})
                .find("solver 'lower_bound' handles only the paper's scene"),
            std::string::npos);
  // A paper-shaped scene keeps a paper solver.
  EXPECT_EQ(ErrorOf(kScene, {"scene.payload=[[-50, 0], [50, 0]]", "solver.plugin=lower_bound"}),
            "(no error)");
}

TEST_F(SceneConfigTest, AWorldThatRequiresMaxAccelerationIsRefusedForASceneWithoutIt) {
  EXPECT_EQ(ErrorOf(kScene, {"world.plugin=accel_world"}),
            "cfg.toml:6:1: world 'accel_world' requires every robot's max acceleration, but no "
            "robot has one; give scene.max_accel (one for every robot) or scene.max_accels (one "
            "per robot) in a [scene] with a payload (docs/scenes.md)");
  EXPECT_EQ(ErrorOf(kScene, {"world.plugin=accel_world", "scene.max_accel=0.5"}), "(no error)");
  EXPECT_EQ(ErrorOf(kScene, {"world.plugin=accel_world", "scene.max_accels=[0.5, 1, 2]"}),
            "(no error)");
  // The paper's instance has no accelerations: refused where [instance] is.
  EXPECT_EQ(ErrorOf("[world]\nplugin = \"accel_world\"\n[controller]\nplugin = "
                    "\"scene_controller\"\n[instance]\nL = 200\nalpha_deg = 10\n"),
            "cfg.toml:5:1: world 'accel_world' requires every robot's max acceleration, but no "
            "robot has one; give scene.max_accel (one for every robot) or scene.max_accels (one "
            "per robot) in a [scene] with a payload (docs/scenes.md)");
}

TEST_F(SceneConfigTest, ASceneFileGivesObstaclesAndBoundsAndItsHashIsStored) {
  const std::string dir = testing::ScratchDir(::testing::TempDir(), "ladder-scene-file");
  const std::string scene_text =
      "# a shared scene\nobstacles = [[[150, 200], [250, 200], [200, 300]]]\n"
      "bounds = [[-100, -100], [1000, 1000]]\n";
  testing::WriteTextFile(dir, "room.toml", scene_text);
  const std::string config = std::string(kScene) + "file = \"room.toml\"\n";
  const std::string source = (fs::path(dir) / "cfg.toml").string();
  const ExperimentConfig c = Parse(config, {}, source);
  EXPECT_EQ(c.scene.file, "room.toml");
  EXPECT_EQ(c.scene.file_sha256, Sha256Hex(scene_text));
  EXPECT_EQ(c.scene_params["file_sha256"], Sha256Hex(scene_text));
  const PointProblem p = BuildProblem(c);
  ASSERT_EQ(p.scene.obstacles.size(), 1u);
  EXPECT_TRUE(p.scene.has_bounds);
  // The config's own obstacles win over the file's.
  const PointProblem own = BuildProblem(Parse(config, {"scene.obstacles=[]"}, source));
  EXPECT_TRUE(own.scene.obstacles.empty());
  EXPECT_TRUE(own.scene.has_bounds);

  testing::WriteTextFile(dir, "bad.toml", "bounds = [[0, 0], [10, 10]]\npayload = [[0, 0]]\n");
  EXPECT_EQ(ErrorOf(config, {"scene.file=bad.toml"}, source),
            (fs::path(dir) / "bad.toml").string() +
                ":2:1: unknown key 'payload' in a scene file; a scene file gives obstacles and "
                "bounds (the rest of the scene is the config's [scene])");
  testing::WriteTextFile(dir, "crossed.toml",
                         "obstacles = [\n  [[0, 0], [10, 10], [0, 10], [12, 0]]]\n");
  EXPECT_EQ(ErrorOf(config, {"scene.file=crossed.toml"}, source),
            (fs::path(dir) / "crossed.toml").string() +
                ":2:3: scene.obstacles[0] is not a simple polygon: edges 0 and 2 cross or touch; "
                "give its vertices in order around it, without crossings");
  EXPECT_NE(ErrorOf(config, {"scene.file=missing.toml"}, source)
                .find("--set scene.file: scene.file = \"missing.toml\" cannot be used: "),
            std::string::npos)
      << ErrorOf(config, {"scene.file=missing.toml"}, source);
}

// A solver with scene functions gives a scene's reference, through the engine's scene path.
TEST_F(SceneConfigTest, ASolverOfScenesGivesTheReferenceOfAScene) {
  std::string text = kScene;
  text += "max_speeds = [1, 0.5, 1]\n[solver]\nplugin = \"scene_lower_bound\"\n";
  const ExperimentConfig c = Parse(text);
  const PointResult r = RunSingle(c);
  ASSERT_TRUE(r.reference);
  EXPECT_TRUE(r.reference->ok) << r.reference->message;
  EXPECT_EQ(r.reference->message, "lower bound of 3 robots");
  // Robot 1, the slow one, travels the farthest in time: its distance over 0.5.
  const PointProblem p = BuildProblem(c);
  double bound = 0.0;
  for (size_t i = 0; i < 3; ++i) {
    bound =
        std::max(bound, (p.scene.goal[i] - p.scene.start[i]).norm() / p.scene.robots[i].max_speed);
  }
  ASSERT_TRUE(r.row.optimal_time);
  EXPECT_EQ(*r.row.optimal_time, bound);
  EXPECT_EQ(r.row.status, "reached");
  ASSERT_TRUE(r.row.ratio);
  // No run beats the bound but by the arrival test's slack: the slow robot stops within the
  // tolerance 0.5 of its goal, 0.5 / 0.5 = 1 time unit early at most.
  EXPECT_GE(static_cast<double>(r.row.steps), bound - 1.0);
  EXPECT_EQ(*r.row.ratio, static_cast<double>(r.row.steps) / bound);
}

// The host refuses a time below the bound the solver reported itself (a bug in the solver): the
// run is stored without a reference time, with the reason. The bound itself is accepted.
TEST_F(SceneConfigTest, ATimeBelowTheSolversOwnLowerBoundIsRefused) {
  for (const double claim : {0.0, 1.0, 1.01}) {
    std::string text = kScene;
    text += "max_speeds = [1, 0.5, 1]\n[solver]\nplugin = \"scene_lower_bound\"\nclaim_bound = " +
            std::to_string(claim) + "\n";
    const PointResult r = RunSingle(Parse(text));
    ASSERT_TRUE(r.reference);
    if (claim <= 1.0) {
      EXPECT_TRUE(r.reference->ok) << claim << ": " << r.reference->message;
      EXPECT_TRUE(r.row.optimal_time) << claim;
      continue;
    }
    EXPECT_FALSE(r.reference->ok);
    EXPECT_NE(r.reference->message.find("below the lower bound"), std::string::npos)
        << r.reference->message;
    EXPECT_NE(r.reference->message.find("it reported itself"), std::string::npos)
        << r.reference->message;
    EXPECT_FALSE(r.row.optimal_time);
    EXPECT_FALSE(r.row.ratio);
    EXPECT_EQ(r.row.status, "reached");
  }
}

// The resolver reads [scene] apart, as it reads the other sections (config_test.cc holds the
// general property); a sweep of scene keys gives each point exactly what the whole document does.
TEST_F(SceneConfigTest, SweepsOverSceneKeysResolveAsWholeDocuments) {
  const std::string text = std::string(kScene) +
                           "[sweep]\n\"scene.max_speed\" = [0.5, 1]\n"
                           "\"scene.payload\" = [[[0, 0], [1, 0]], [[0, 0], [1, 0], [0, 1]], "
                           "[[0, 0]]]\n\"controller.probe\" = [false, true]\n";
  const SweepPlan plan = SweepPlan::Parse(text, "cfg.toml");
  ASSERT_EQ(plan.size(), 12u);
  const ConfigDocument document(text, "cfg.toml", {});
  const PointResolver resolver(document, registry());
  for (int pass = 0; pass < 2; ++pass) {
    for (uint64_t i = 0; i < plan.size(); ++i) {
      std::string whole, part, whole_json, part_json;
      try {
        const ExperimentConfig c = document.Resolve(registry(), plan.Overrides(i));
        whole = c.ResolvedJson().dump() + c.scene.location;
        for (const Vec2& q : c.scene.payload) whole += FormatNumber(q.x()) + FormatNumber(q.y());
        whole_json = c.ParamsJson();
      } catch (const InputError& e) {
        whole = e.what();
      }
      try {
        const ExperimentConfig c = resolver.Resolve(plan.Overrides(i), &part_json);
        part = c.ResolvedJson().dump() + c.scene.location;
        for (const Vec2& q : c.scene.payload) part += FormatNumber(q.x()) + FormatNumber(q.y());
      } catch (const InputError& e) {
        part = e.what();
        part_json = "";
      }
      EXPECT_EQ(part, whole) << plan.PointKey(i);
      EXPECT_EQ(part_json, whole_json) << plan.PointKey(i);
    }
  }
  EXPECT_LT(resolver.counts().sections_resolved, 2 * plan.size());
}

}  // namespace
}  // namespace ladder
