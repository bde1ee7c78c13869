// Robots of different speeds through the real CLI (docs/capabilities.md): a sweep of B's speed
// with the collocation reference in parallel threads, its rows at equal speeds identical to the
// same points without the new keys, and `ladder solve --max-speed-b`.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_runner.h"
#include "sqlite_rows.h"

namespace ladder {
namespace {

using testing::CliResult;

CliResult Ladder(const std::vector<std::string>& args) {
  return testing::RunProgram(LADDER_CLI, args, "");
}

std::string Config(const std::string& dir, const std::string& name, const std::string& speeds) {
  std::string path = dir + "/" + name + ".toml";
  std::ofstream(path) << "name = \"" << name << "\"\n"
                      << "[world]\nplugin = \"ideal_spring\"\n"
                      << "[controller]\nplugin = \"alg2\"\n"
                      << "[solver]\nplugin = \"collocation\"\n"
                      << "[instance]\nL = 200.0\nalpha_deg = 10.0\n"
                      << "[sweep]\n"
                      << "controller = [{ plugin = \"alg1\" }, { plugin = \"alg2\" }, "
                         "{ plugin = \"alg3\" }, { plugin = \"pacer\" }]\n"
                      << "\"instance.L\" = [200, 400]\n"
                      << "\"instance.alpha_deg\" = [10, 60]\n"
                      << speeds;
  return path;
}

// Two threads solve with collocation at once (Ipopt's MUMPS is not thread-safe: the solves take
// turns): every point is stored, reached, and above its lower bound; the capabilities report runs.
TEST(CapabilitiesCli, ASweepOfSpeedsRunsInParallelAboveTheLowerBound) {
  const std::string dir = testing::ScratchDir(::testing::TempDir(), "ladder-capabilities");
  const std::string config = Config(dir, "speeds", "\"instance.max_speed_b\" = [0.5, 1.0, 2.0]\n");
  const std::string db = dir + "/speeds.db";
  const CliResult r = Ladder({"run", config, "--db", db, "--threads", "2", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<std::string> rows = testing::QueryRows(
      db,
      "SELECT status, L, alpha_deg, json_extract(params_json, '$.instance.max_speed_b'), "
      "optimal_time, steps, ratio FROM runs ORDER BY point_index");
  ASSERT_EQ(rows.size(), 48u);
  for (const std::string& row : rows) {
    double L = 0, alpha = 0, vb = 0, t = 0, ratio = 0;
    long steps = 0;
    char status[32] = "";
    ASSERT_EQ(std::sscanf(row.c_str(), "%31[^|]|%lf|%lf|%lf|%lf|%ld|%lf", status, &L, &alpha, &vb,
                          &t, &steps, &ratio),
              7)
        << row;
    EXPECT_STREQ(status, "reached") << row;
    // B travels L at vb; A's way is shorter than B's in the paper's family.
    EXPECT_GE(t, L / vb * (1 - 1e-12)) << row;
    EXPECT_GE(ratio, 0.99) << row;
  }
  // The report of configs/capabilities.toml draws from such a DB (only the figures of its points).
  const CliResult report =
      Ladder({"report", db, "-o", dir + "/report", "--spec",
              std::string(LADDER_SOURCE_DIR) + "/reports/specs/capabilities.toml"});
  ASSERT_EQ(report.exit_code, 0) << report.err;
  EXPECT_NE(report.out.find("14 figures"), std::string::npos) << report.out;
  // The robots' speeds are stored with each run's scene.
  EXPECT_EQ(testing::QueryRows(db,
                               "SELECT count(*) FROM runs WHERE robot_count = 2 AND "
                               "scene_sha256 IN (SELECT sha256 FROM scenes)")[0],
            "32");
}

// At equal speeds given explicitly the rows are those of the same points without the keys, bit
// for bit (the paper's path), and params_json holds the keys only where the config gives them.
TEST(CapabilitiesCli, EqualSpeedsGivenExplicitlyAreThePapersRunsBitForBit) {
  const std::string dir = testing::ScratchDir(::testing::TempDir(), "ladder-capabilities-equal");
  const std::string plain = dir + "/plain.db", given = dir + "/given.db";
  ASSERT_EQ(Ladder({"run", Config(dir, "plain", ""), "--db", plain, "--quiet"}).exit_code, 0);
  ASSERT_EQ(Ladder({"run", Config(dir, "given", "\"instance.max_speed_b\" = [1.0]\n"), "--db",
                    given, "--quiet"})
                .exit_code,
            0);
  const std::string columns =
      "SELECT controller, L, alpha_deg, status, steps, printf('%.17g|%.17g|%.17g|%.17g', "
      "optimal_time, ratio, max_sigma, mean_sigma), path_length_a, path_length_b, robot_count, "
      "scene_sha256 FROM runs ORDER BY point_index";
  EXPECT_EQ(testing::QueryRows(plain, columns), testing::QueryRows(given, columns));
  EXPECT_EQ(testing::QueryRows(plain,
                               "SELECT count(*) FROM runs WHERE params_json LIKE "
                               "'%max_speed_b%'")[0],
            "0");
  EXPECT_EQ(testing::QueryRows(given,
                               "SELECT count(*) FROM runs WHERE params_json LIKE "
                               "'%\"max_speed_b\":1.0%'")[0],
            "16");
}

TEST(CapabilitiesCli, SolveWithASlowerRobotBPrintsOneJsonObject) {
  const CliResult r = Ladder({"solve", "--L", "400", "--alpha-deg", "10", "--max-speed-b", "0.5",
                              "--solver", "collocation", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);  // exactly one object
  EXPECT_EQ(j["status"], "optimal");
  EXPECT_EQ(j["max_speed_a"], 1.0);
  EXPECT_EQ(j["max_speed_b"], 0.5);
  EXPECT_DOUBLE_EQ(j["lower_bound"].get<double>(), 800.0);
  EXPECT_GE(j["optimal_time"].get<double>(), 800.0);
  EXPECT_LT(j["optimal_time"].get<double>(), 800.0 * 1.001);
  EXPECT_GT(j["iterations"].get<int>(), 0);
  EXPECT_GE(j["mesh_intervals"].get<int>(), 16);
}

// A mixed pair: [controller_b] gives robot B its own controller. The rows name both ("alg2+pacer")
// and store B's in params_json; B given A's own controller is the plain pair, bit for bit; a scene
// of three robots refuses it.
TEST(CapabilitiesCli, EachRobotOfAPairRunsItsOwnController) {
  const std::string dir = testing::ScratchDir(::testing::TempDir(), "ladder-mixed-pairs");
  const std::string config = dir + "/mixed.toml";
  std::ofstream(config) << "[world]\nplugin = \"ideal_spring\"\n"
                        << "[controller]\nplugin = \"alg2\"\n"
                        << "[solver]\nplugin = \"collocation\"\n"
                        << "[instance]\nL = 400.0\nalpha_deg = 10.0\n"
                        << "[sweep]\n"
                        << "\"controller_b\" = [{ plugin = \"alg2\" }, { plugin = \"pacer\" }]\n"
                        << "\"instance.max_speed_b\" = [0.5, 1.0]\n";
  const std::string db = dir + "/mixed.db";
  ASSERT_EQ(Ladder({"run", config, "--db", db, "--quiet"}).exit_code, 0);
  EXPECT_EQ(testing::QueryRows(db,
                               "SELECT controller, json_extract(params_json, "
                               "'$.controller_b.plugin') FROM runs ORDER BY point_index"),
            (std::vector<std::string>{"alg2+alg2|alg2", "alg2+alg2|alg2", "alg2+pacer|pacer",
                                      "alg2+pacer|pacer"}));
  // alg2 for both, given twice, is alg2's pair.
  const std::string plain = dir + "/plain.toml", plain_db = dir + "/plain.db";
  std::ofstream(plain) << "[world]\nplugin = \"ideal_spring\"\n"
                       << "[controller]\nplugin = \"alg2\"\n"
                       << "[solver]\nplugin = \"collocation\"\n"
                       << "[instance]\nL = 400.0\nalpha_deg = 10.0\n"
                       << "[sweep]\n\"instance.max_speed_b\" = [0.5, 1.0]\n";
  ASSERT_EQ(Ladder({"run", plain, "--db", plain_db, "--quiet"}).exit_code, 0);
  const std::string metrics =
      "SELECT steps, printf('%.17g|%.17g|%.17g', optimal_time, max_sigma, mean_sigma), "
      "path_length_a, path_length_b FROM runs";
  EXPECT_EQ(
      testing::QueryRows(db, metrics + " WHERE controller = 'alg2+alg2' ORDER BY point_index"),
      testing::QueryRows(plain_db, metrics + " ORDER BY point_index"));
  // Not for three robots.
  const std::string three = dir + "/three.toml";
  std::ofstream(three) << "[world]\nplugin = \"ideal_spring\"\n"
                       << "[controller]\nplugin = \"goal_seeker\"\n"
                       << "[controller_b]\nplugin = \"goal_seeker\"\n"
                       << "[scene]\npayload = [[0, 0], [100, 0], [50, 80]]\n"
                       << "start = [0, 0, 0]\ngoal = [400, 0, 30]\n";
  const CliResult r = Ladder({"run", three, "--db", dir + "/three.db"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("[controller_b] gives robot B of a pair its own controller, but this scene "
                       "has 3 robots"),
            std::string::npos)
      << r.err;
}

// A pool in small: two controllers at two speeds, every ordered pair. The pool report
// (reports/specs/pool.toml) draws its figures from it, and the recorded run of robots of unequal
// speeds keeps its optimal motion: from the run's start, ending at the optimal time, rigid, each
// robot within its own speed between samples.
TEST(CapabilitiesCli, APoolOfRobotsPairsEveryTwoAndKeepsTheRecordedRunsOptimalMotion) {
  const std::string dir = testing::ScratchDir(::testing::TempDir(), "ladder-pool");
  const std::string config = dir + "/pool.toml";
  std::ofstream(config)
      << "[world]\nplugin = \"ideal_spring\"\n[controller]\nplugin = \"alg2\"\n"
      << "[solver]\nplugin = \"collocation\"\n[instance]\nL = 200.0\nalpha_deg = 10.0\n"
      << "[run]\nrecord = '''instance.max_speed_a == 0.5 && instance.max_speed_b == 1 && "
         "controller.plugin == \"pacer\" && controller_b.plugin == \"pacer\"'''\n"
      << "[sweep]\ncontroller = [{ plugin = \"alg1\" }, { plugin = \"pacer\" }]\n"
      << "controller_b = [{ plugin = \"alg1\" }, { plugin = \"pacer\" }]\n"
      << "\"instance.max_speed_a\" = [1.0, 0.5]\n\"instance.max_speed_b\" = [1.0, 0.5]\n";
  const std::string db = dir + "/pool.db";
  const CliResult r = Ladder({"run", config, "--db", db, "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(testing::QueryRows(db, "SELECT count(DISTINCT controller), count(*) FROM runs")[0],
            "4|16");
  const std::vector<std::string> recorded =
      testing::QueryRows(db, "SELECT DISTINCT run_id FROM optimal_trajectories");
  ASSERT_EQ(recorded.size(), 1u);
  double optimal_time = 0;
  ASSERT_EQ(std::sscanf(
                testing::QueryRows(db, "SELECT optimal_time FROM runs WHERE id = " + recorded[0])[0]
                    .c_str(),
                "%lf", &optimal_time),
            1);
  const auto read = [&](const std::string& table) {
    std::vector<std::vector<double>> out;
    for (const std::string& row : testing::QueryRows(
             db, "SELECT printf('%.17g %.17g %.17g %.17g %.17g', t, ax, ay, bx, by) FROM " + table +
                     " WHERE run_id = " + recorded[0] + " ORDER BY t")) {
      std::vector<double> v(5);
      EXPECT_EQ(std::sscanf(row.c_str(), "%lf %lf %lf %lf %lf", &v[0], &v[1], &v[2], &v[3], &v[4]),
                5);
      out.push_back(v);
    }
    return out;
  };
  const std::vector<std::vector<double>> samples = read("optimal_trajectories");
  const std::vector<std::vector<double>> run = read("trajectories");
  ASSERT_GT(samples.size(), 100u);
  ASSERT_FALSE(run.empty());
  EXPECT_EQ(samples.front()[0], 0.0);
  EXPECT_NEAR(samples.back()[0], optimal_time, 1e-9 * optimal_time);
  for (int k = 1; k <= 4; ++k) EXPECT_NEAR(samples.front()[k], run.front()[k], 1e-6) << k;
  for (size_t k = 1; k < samples.size(); ++k) {
    const std::vector<double>&p = samples[k - 1], &q = samples[k];
    const double dt = q[0] - p[0];
    ASSERT_GT(dt, 0.0);
    EXPECT_LE(std::hypot(q[1] - p[1], q[2] - p[2]), 0.5 * dt * (1 + 1e-6) + 1e-9) << k;
    EXPECT_LE(std::hypot(q[3] - p[3], q[4] - p[4]), 1.0 * dt * (1 + 1e-6) + 1e-9) << k;
    EXPECT_NEAR(std::hypot(q[3] - q[1], q[4] - q[2]), 100.0, 1e-6) << k;
  }
  const CliResult report = Ladder({"report", db, "-o", dir + "/report", "--spec",
                                   std::string(LADDER_SOURCE_DIR) + "/reports/specs/pool.toml"});
  ASSERT_EQ(report.exit_code, 0) << report.err;
  EXPECT_NE(report.out.find("6 figures (1 without data)"), std::string::npos) << report.out;
}

}  // namespace
}  // namespace ladder
