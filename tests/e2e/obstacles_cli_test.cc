// The ompl_planner reference through the real CLI (docs/obstacles.md): `ladder solve CONFIG` of a
// ladder round a corridor's corner, below and above the ladder-round-a-corner bound; its motion
// free of the walls and within the robots' speeds; the same plan for the same seed whatever the
// threads of a sweep; and the solve command's errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.h"
#include "ladder/scene.h"
#include "sqlite_rows.h"

namespace ladder {
namespace {

using testing::CliResult;
using Json = nlohmann::json;

CliResult Ladder(const std::vector<std::string>& args) {
  return testing::RunProgram(LADDER_CLI, args, "");
}

// The corner of widths a and b: leg A along x (y in [0, a]), leg B along y (x in [0, b]), the
// block x < 0, y > a between them. A segment of length l with robots of radius 0, from leg A to
// leg B; it can turn the corner exactly when l <= (a^(2/3) + b^(2/3))^(3/2).
struct Corner {
  double a, b, l;
  double la() const { return l + b + 10; }
  double lb() const { return l + a + 10; }
  std::string Toml(const std::string& extra = "") const {
    std::ostringstream t;
    t.precision(17);
    t << "name = \"corner\"\n[world]\nplugin = \"ideal_spring\"\n[controller]\nplugin = "
         "\"goal_seeker\"\n[solver]\nplugin = \"ompl_planner\"\nmax_seconds = 600\n"
      << extra << "[scene]\npayload = [[" << -l / 2 << ", 0], [" << l / 2 << ", 0]]\n"
      << "robot_radius = 0\nstart = [" << -la() + l / 2 + 1 << ", " << a / 2 << ", 0]\n"
      << "goal = [" << b / 2 << ", " << a + lb() - l / 2 - 1 << ", 90]\n"
      << "bounds = [[" << -la() << ", 0], [" << b << ", " << a + lb() << "]]\n"
      << "obstacles = [[[" << -la() << ", " << a << "], [0, " << a << "], [0, " << a + lb()
      << "], [" << -la() << ", " << a + lb() << "]]]\n"
      << "[run]\nmax_steps = 3000\n";
    return t.str();
  }
  // Whether the segment p-q is inside the corridor (contact allowed, to rounding).
  bool Free(const Vec2& p, const Vec2& q) const {
    const double e = 1e-7;
    for (const Vec2& v : {p, q}) {
      if (v.x() < -la() - e || v.x() > b + e || v.y() < -e || v.y() > a + lb() + e) return false;
      if (v.x() < -e && v.y() > a + e) return false;
    }
    const Vec2 d = q - p;
    if (d.x() == 0.0) return true;
    const double u = -p.x() / d.x();
    return u <= 0.0 || u >= 1.0 || p.y() + u * d.y() <= a + e;
  }
};

double Bound(double a, double b) {
  return std::pow(std::cbrt(a * a) + std::cbrt(b * b), 1.5);
}

std::string Write(const std::string& dir, const std::string& name, const std::string& text) {
  std::string path = dir + "/" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(ObstaclesCli, ALadderBelowTheBoundIsCarriedRoundTheCornerFreeAndWithinItsSpeeds) {
  const std::string dir = testing::ScratchDir(::testing::TempDir(), "ladder-obstacles");
  const Corner corner{100, 60, 0.9 * Bound(100, 60)};
  const std::string config = Write(dir, "corner.toml", corner.Toml());
  const CliResult r = Ladder({"solve", config, "--json", "--trajectory-dt", "1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json j = Json::parse(r.out);
  EXPECT_EQ(j["solver"], "ompl_planner");
  EXPECT_EQ(j["status"], "local") << j["message"];
  EXPECT_EQ(j["message"].get<std::string>().rfind("solved: RRT*", 0), 0U) << j["message"];
  EXPECT_EQ(j["robot_count"], 2);
  EXPECT_EQ(j["obstacle_count"], 1);
  EXPECT_EQ(j["iterations"], 8000);  // the default budget
  const double time = j["optimal_time"].get<double>();
  EXPECT_GE(time, j["lower_bound"].get<double>());
  const Json& samples = j["trajectory"];
  ASSERT_GT(samples.size(), 100U);
  EXPECT_EQ(j["trajectory_columns"], Json::array({"t", "x0", "y0", "x1", "y1"}));
  EXPECT_EQ(samples.back()[0].get<double>(), time);
  for (size_t k = 0; k < samples.size(); ++k) {
    const Json& s = samples[k];
    const Vec2 p(s[1].get<double>(), s[2].get<double>()), q(s[3].get<double>(), s[4].get<double>());
    ASSERT_TRUE(corner.Free(p, q)) << "sample " << k << ": " << s.dump();
    EXPECT_NEAR((q - p).norm(), corner.l, 1e-9 * corner.l) << "sample " << k;
    if (k > 0) {
      const Json& before = samples[k - 1];
      const double dt = s[0].get<double>() - before[0].get<double>();
      for (int robot = 0; robot < 2; ++robot) {
        const Vec2 was(before[1 + 2 * robot].get<double>(), before[2 + 2 * robot].get<double>());
        const Vec2 now(s[1 + 2 * robot].get<double>(), s[2 + 2 * robot].get<double>());
        EXPECT_LE((now - was).norm(), dt * (1 + 1e-9) + 1e-9) << "robot " << robot << " at " << k;
      }
    }
  }
  // The motion ends at the goal: robot 0 at (b/2, a + lb - 1 - l), robot 1 l above it.
  EXPECT_NEAR(samples.back()[1].get<double>(), corner.b / 2, 1e-6);
  EXPECT_NEAR(samples.back()[4].get<double>(), corner.a + corner.lb() - 1, 1e-6);
}

TEST(ObstaclesCli, ALadderAboveTheBoundHasNoTime) {
  const std::string dir = testing::ScratchDir(::testing::TempDir(), "ladder-obstacles-above");
  const Corner corner{100, 60, 1.05 * Bound(100, 60)};
  const std::string config = Write(dir, "corner.toml", corner.Toml("max_iterations = 20000\n"));
  // As for any solve without a time: the answer on stdout, exit code 1 and the reason on stderr.
  const CliResult r = Ladder({"solve", config, "--json"});
  ASSERT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("ladder: the solver gave no optimal time: "), std::string::npos) << r.err;
  const Json j = Json::parse(r.out);
  EXPECT_EQ(j["status"], "unsolved");
  EXPECT_TRUE(j["optimal_time"].is_null());
  const std::string message = j["message"];
  EXPECT_TRUE(message.rfind("approximate: ", 0) == 0 ||
              message.rfind("none within budget: ", 0) == 0)
      << message;
  // The text form says the same.
  const CliResult text = Ladder({"solve", config});
  ASSERT_EQ(text.exit_code, 1) << text.err;
  EXPECT_NE(text.out.find("optimal_time   none"), std::string::npos) << text.out;
}

// A sweep of seeds stores each seed's own plan, the same in one thread and in two, and the runs'
// rows keep the planner's time and status.
TEST(ObstaclesCli, TheSameSeedGivesTheSameStoredTimeAtAnyThreadCount) {
  const std::string dir = testing::ScratchDir(::testing::TempDir(), "ladder-obstacles-seeds");
  const Corner corner{80, 80, 0.8 * Bound(80, 80)};
  const std::string config =
      Write(dir, "corner.toml",
            corner.Toml("max_iterations = 5000\n") + "[sweep]\n\"solver.seed\" = [1, 2, 3, 4]\n");
  std::vector<std::vector<std::string>> stored;
  for (const char* threads : {"1", "2"}) {
    const std::string db = dir + "/t" + threads + ".db";
    const CliResult r = Ladder({"run", config, "--db", db, "--threads", threads, "--quiet"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    stored.push_back(testing::QueryRows(
        db,
        "SELECT json_extract(params_json, '$.solver.seed'), solver_status, printf('%.17g', "
        "optimal_time) FROM runs ORDER BY point_index"));
  }
  ASSERT_EQ(stored[0].size(), 4U);
  EXPECT_EQ(stored[0], stored[1]);
  for (const std::string& row : stored[0]) EXPECT_NE(row.find("|local|"), std::string::npos) << row;
  EXPECT_NE(stored[0][0].substr(stored[0][0].rfind('|')),
            stored[0][1].substr(stored[0][1].rfind('|')));
}

TEST(ObstaclesCli, SolvingAConfigRefusesInstanceFlagsSweepsAndAMissingSolver) {
  const std::string dir = testing::ScratchDir(::testing::TempDir(), "ladder-obstacles-errors");
  const Corner corner{100, 100, 100};
  const std::string config = Write(dir, "corner.toml", corner.Toml());
  CliResult r = Ladder({"solve", config, "--L", "200", "--solver", "chen_optimal"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--L, --solver describe an instance or its solver"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("--set solver.plugin=NAME"), std::string::npos) << r.err;

  r = Ladder({"solve", "--set", "solver.seed=2", "--L", "200", "--alpha-deg", "10"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--set overrides a config's key, and no config was given"),
            std::string::npos)
      << r.err;

  const std::string swept =
      Write(dir, "swept.toml", corner.Toml() + "[sweep]\n\"solver.seed\" = [1, 2]\n");
  r = Ladder({"solve", swept});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("sweeps solver.seed; solve takes one problem"), std::string::npos) << r.err;
  // Fixing the swept key solves the point.
  r = Ladder({"solve", swept, "--set", "solver.seed=2", "--set", "solver.max_iterations=500"});
  EXPECT_EQ(r.exit_code, 0) << r.err;

  std::string text = corner.Toml();
  text.erase(text.find("[solver]"), text.find("[scene]") - text.find("[solver]"));
  const std::string no_solver = Write(dir, "no-solver.toml", text);
  r = Ladder({"solve", no_solver});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("has no [solver]; add one, or give --set solver.plugin=NAME"),
            std::string::npos)
      << r.err;
  // A solver that cannot handle obstacles is refused with the reason.
  r = Ladder({"solve", no_solver, "--set", "solver.plugin=collocation"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("obstacles"), std::string::npos) << r.err;
  // A sampling step that would give more samples than the limit is refused after the solve,
  // before any sample is made, as for an instance.
  r = Ladder({"solve", config, "--trajectory-dt", "1e-9"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--trajectory-dt 1e-09 would give"), std::string::npos) << r.err;
  // A bad parameter of the planner names it and its range.
  r = Ladder({"solve", config, "--set", "solver.max_iterations=0"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("max_iterations"), std::string::npos) << r.err;
  // The cap that bounds a plan's memory.
  r = Ladder({"solve", config, "--set", "solver.max_iterations=2000001"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("2000000"), std::string::npos) << r.err;
}

// The paper's controllers run among obstacles with their laws unchanged (they ignore the map): on
// the scene library's corner each meets the wall, and the run says so; an obstacle that no run
// comes near changes none of their numbers beyond rounding (the run then goes through the scene
// functions, the obstacle-free one through the paper's).
TEST(ObstaclesCli, ThePapersControllersRunAmongObstaclesAndTheirCollisionsAreMeasured) {
  const std::string dir = testing::ScratchDir(::testing::TempDir(), "ladder-obstacles-algs");
  const std::string free_config = Write(dir, "free.toml",
                                        "name = \"free\"\n[world]\nplugin = \"ideal_spring\"\n"
                                        "[controller]\nplugin = \"alg2\"\n"
                                        "[instance]\nL = 400\nalpha_deg = 45\n");
  const std::string far_config =
      Write(dir, "far.toml",
            "name = \"far\"\n[world]\nplugin = \"ideal_spring\"\n[controller]\nplugin = "
            "\"alg2\"\n[instance]\nL = 400\nalpha_deg = 45\n[scene]\nobstacles = "
            "[[[5000, 5000], [5100, 5000], [5050, 5100]]]\n");
  for (const char* controller : {"alg1", "alg2", "alg3"}) {
    SCOPED_TRACE(controller);
    const std::string set = std::string("controller.plugin=") + controller;
    const CliResult corner =
        Ladder({"run", std::string(LADDER_SOURCE_DIR) + "/configs/scenes/corridor-corner.toml",
                "--set", set, "--set", "solver.max_iterations=200", "--json"});
    ASSERT_EQ(corner.exit_code, 0) << corner.err;
    const Json c = Json::parse(corner.out);
    EXPECT_EQ(c["status"], "collision") << corner.out;
    EXPECT_NE(c["error"].get<std::string>().find("met obstacle 0"), std::string::npos)
        << corner.out;

    const CliResult free = Ladder({"run", free_config, "--set", set, "--json"});
    const CliResult far = Ladder({"run", far_config, "--set", set, "--json"});
    ASSERT_EQ(free.exit_code, 0) << free.err;
    ASSERT_EQ(far.exit_code, 0) << far.err;
    const Json a = Json::parse(free.out), b = Json::parse(far.out);
    EXPECT_EQ(a["status"], "reached");
    // The scene functions place the payload by the rigid fit of its points (docs/model.md §10),
    // the paper's world by its own law: the same motion, to rounding.
    EXPECT_EQ(a["status"], b["status"]);
    EXPECT_EQ(a["steps"], b["steps"]);
    for (const char* key : {"max_sigma", "mean_sigma", "path_length_a", "path_length_b",
                            "final_error_a", "final_error_b"}) {
      const double x = a[key].get<double>(), y = b[key].get<double>();
      EXPECT_NEAR(x, y, 1e-12 * std::max(1.0, std::abs(x))) << key;
    }
    EXPECT_TRUE(!a.contains("clearance") || a.at("clearance").is_null());
    EXPECT_GT(b["clearance"].get<double>(), 4000.0);
  }
}

// configs/obstacles.toml and reports/specs/obstacles.toml on a smaller sweep (docs/obstacles.md,
// "The experiment"): three scenes of the library, four controllers, the planner at 3000
// iterations. The reference passes every scene; guided reaches every goal without a collision
// where goal_seeker, ALG2 and ALG3 meet an obstacle; the rows are the same at one thread and at
// two; and the report draws every figure (the two of the maze, not in this sweep, say no data).
TEST(ObstaclesCli, TheExperimentAndItsReportRunAndRepeatAtAnyThreadCount) {
  const std::string dir = testing::ScratchDir(::testing::TempDir(), "ladder-obstacles-experiment");
  const std::string config = std::string(LADDER_SOURCE_DIR) + "/configs/obstacles.toml";
  const std::string scenes =
      std::string("scene=") + "{template=\"corridor-corner\", width_a=100, width_b=100}," +
      "{template=\"doorway\", door_width=30}," + "{template=\"random-polygons\", seed=2}";
  const std::string controllers = std::string("controller=") + "{plugin=\"goal_seeker\"}," +
                                  "{plugin=\"guided\"},{plugin=\"alg2\"},{plugin=\"alg3\"}";
  std::vector<std::vector<std::string>> stored;
  for (const char* threads : {"1", "2"}) {
    const std::string db = dir + "/t" + threads + ".db";
    const CliResult r =
        Ladder({"run", config, "--db", db, "--threads", threads, "--quiet", "--set",
                "solver.max_iterations=3000", "--sweep", scenes, "--sweep", controllers});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    stored.push_back(testing::QueryRows(
        db,
        "SELECT controller, json_extract(params_json, '$.scene.template'), status, steps, "
        "solver_status, printf('%.17g|%.17g|%.17g|%.17g', optimal_time, ratio, clearance, "
        "max_sigma), collision_step FROM runs ORDER BY point_index"));
  }
  ASSERT_EQ(stored[0].size(), 12U);
  EXPECT_EQ(stored[0], stored[1]);
  for (const std::string& row : stored[0]) {
    SCOPED_TRACE(row);
    EXPECT_NE(row.find("|local|"), std::string::npos) << "the reference passes every scene";
    if (row.rfind("guided|", 0) == 0) {
      EXPECT_NE(row.find("|reached|"), std::string::npos);
    } else {
      EXPECT_NE(row.find("|collision|"), std::string::npos);
    }
  }
  const CliResult report =
      Ladder({"report", dir + "/t1.db", "-o", dir + "/report", "--spec",
              std::string(LADDER_SOURCE_DIR) + "/reports/specs/obstacles.toml"});
  ASSERT_EQ(report.exit_code, 0) << report.err;
  EXPECT_NE(report.out.find("12 figures (2 without data)"), std::string::npos) << report.out;
  const std::string dir_report = dir + "/report/";
  for (const char* id : {"outcome", "success-rate", "ratio", "clearance", "collision-progress",
                         "motion-alg2-corner", "motion-guided-door"}) {
    std::ifstream png(dir_report + id + ".png", std::ios::binary);
    EXPECT_TRUE(png.good()) << id;
  }
}

}  // namespace
}  // namespace ladder
