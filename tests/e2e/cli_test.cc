// The real `ladder` executable: shipped configs, plugin listing, and every kind of bad input
// (each must give one sentence on stderr, exit code 2, nothing on stdout, no crash).
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>

#include "cli_runner.h"

namespace ladder {
namespace {

using testing::CliResult;

const std::string kSource = LADDER_SOURCE_DIR;
const std::string kFixtures = LADDER_FIXTURE_ROOT;

CliResult Ladder(const std::vector<std::string>& args, const std::string& env = "") {
  return testing::RunProgram(LADDER_CLI, args, env);
}

std::string WriteConfig(const std::string& name, const std::string& text) {
  return testing::WriteTextFile(testing::ScratchDir(::testing::TempDir(), "ladder-cli"), name,
                                text);
}

const char* kQuickLike = R"(name = "t"
[world]
plugin = "ideal_spring"
[controller]
plugin = "alg2"
[instance]
L = 200
alpha_deg = 30
)";

// A config of ALG1 on the ideal-spring world with explicit points "[x, y]".
std::string ExplicitConfig(const std::string& name, const char* a_start, const char* b_start,
                           const char* a_goal, const char* b_goal) {
  return WriteConfig(name, std::string("[world]\nplugin = \"ideal_spring\"\n[controller]\n") +
                               "plugin = \"alg1\"\n[instance]\na_start = " + a_start +
                               "\nb_start = " + b_start + "\na_goal = " + a_goal +
                               "\nb_goal = " + b_goal + "\n");
}

// A config of one fixture controller on the ideal-spring world, L = 200, alpha = 30 deg.
std::string FixtureControllerConfig(const std::string& name, const std::string& controller_lines) {
  return WriteConfig(name, "[world]\nplugin = \"ideal_spring\"\n[controller]\n" + controller_lines +
                               "[instance]\nL = 200\nalpha_deg = 30\n");
}

// A bad input: exit 2, nothing on stdout, exactly one line on stderr matching `pattern`.
void ExpectBadInput(const CliResult& r, const std::string& pattern) {
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_TRUE(std::regex_search(r.err, std::regex(pattern))) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(r.err.rfind("ladder: error: ", 0), 0u) << r.err;
}

TEST(Cli, VersionNamesEngineAndAbi) {
  const CliResult r = Ladder({"--version"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_TRUE(std::regex_search(r.out, std::regex(R"(^ladder \d+\.\d+\.\d+ \(plugin ABI 1\.7\))")))
      << r.out;
}

TEST(Cli, PluginsJsonListsTheBuiltInPluginsWithTheirSchemas) {
  const CliResult r = Ladder({"plugins", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto all = nlohmann::json::parse(r.out);
  ASSERT_TRUE(all.is_array());
  std::map<std::string, nlohmann::json> by_name;
  for (const auto& p : all) {
    for (const char* key : {"kind", "name", "version", "description", "params"}) {
      EXPECT_TRUE(p.contains(key)) << key;
    }
    by_name[p["name"]] = p;
  }
  ASSERT_TRUE(by_name.count("alg1") && by_name.count("alg2") && by_name.count("ideal_spring"));
  EXPECT_EQ(by_name["alg1"]["kind"], "controller");
  EXPECT_EQ(by_name["ideal_spring"]["kind"], "world");
  const auto& c = by_name["alg2"]["params"][1];
  EXPECT_EQ(c["name"], "c");
  EXPECT_EQ(c["type"], "double");
  EXPECT_EQ(c["default"], 0.5);
  EXPECT_EQ(c["min"], 0.0);
  EXPECT_TRUE(c["doc"].is_string());
  const auto& n = by_name["ideal_spring"]["params"][1];
  EXPECT_EQ(n["type"], "bool");
  EXPECT_EQ(n["default"], true);
}

TEST(Cli, PluginsTableShowsEveryPluginAndParameter) {
  const CliResult r = Ladder({"plugins"});
  ASSERT_EQ(r.exit_code, 0);
  for (const char* word : {"alg1", "alg2", "ideal_spring", "normalize_by_length", "KIND"}) {
    EXPECT_NE(r.out.find(word), std::string::npos) << word;
  }
}

TEST(Cli, QuickConfigReachesTheGoalAndPrintsEveryMetricAsOneJsonObject) {
  const CliResult r = Ladder({"run", kSource + "/configs/quick.toml", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1);
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"status", "steps", "reached", "max_sigma", "mean_sigma", "path_length_a",
                          "path_length_b", "final_error_a", "final_error_b", "wall_us"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["status"], "reached");
  EXPECT_EQ(j["reached"], true);
  EXPECT_GE(j["steps"].get<int>(), 400 - 0.5);
  EXPECT_LE(j["final_error_a"].get<double>(), 0.5);
  EXPECT_LE(j["final_error_b"].get<double>(), 0.5);
  EXPECT_EQ(j["controller"], "alg2");
  EXPECT_EQ(j["params"]["controller"]["c"], 0.5);
  EXPECT_EQ(j["L"], 400.0);
  EXPECT_EQ(j["alpha_deg"], 45.0);
}

TEST(Cli, PaperLiteralConfigRunsTheUnnormalisedSpring) {
  const CliResult lit = Ladder({"run", kSource + "/configs/paper-literal.toml", "--json"});
  const CliResult strain = Ladder({"run", kSource + "/configs/quick.toml", "--json"});
  ASSERT_EQ(lit.exit_code, 0) << lit.err;
  const auto a = nlohmann::json::parse(lit.out), b = nlohmann::json::parse(strain.out);
  EXPECT_EQ(a["params"]["world"]["normalize_by_length"], false);
  EXPECT_EQ(a["status"], "reached");
  // The literal spring is unstable at dt = 1: the normalisation slows the robots down (MODEL §2).
  EXPECT_GT(a["steps"].get<int>(), 2 * b["steps"].get<int>());
}

TEST(Cli, SetOverridesAndTimeoutIsAResultNotAFailure) {
  const CliResult r = Ladder({"run", kSource + "/configs/quick.toml", "--json", "--set",
                              "run.max_steps=10", "--set", "controller.c=0"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "timeout");
  EXPECT_EQ(j["steps"], 10);
  EXPECT_EQ(j["params"]["controller"]["c"], 0.0);
}

TEST(Cli, TextOutputHasOneLinePerMetric) {
  const CliResult r = Ladder({"run", kSource + "/configs/quick.toml"});
  ASSERT_EQ(r.exit_code, 0);
  EXPECT_TRUE(std::regex_search(r.out, std::regex(R"(status\s+reached)"))) << r.out;
  EXPECT_TRUE(std::regex_search(r.out, std::regex(R"(steps\s+\d+)"))) << r.out;
}

TEST(CliBadInput, MalformedTomlGivesFileLineColumn) {
  const std::string path = WriteConfig("malformed.toml", "name = \"x\"\n[world\n");
  ExpectBadInput(Ladder({"run", path}), "malformed\\.toml:2:\\d+: malformed TOML");
}

TEST(CliBadInput, UnknownKey) {
  const std::string path = WriteConfig("unknown.toml", std::string(kQuickLike) + "speed = 3\n");
  ExpectBadInput(Ladder({"run", path}), "unknown\\.toml:9:1: unknown key 'instance\\.speed'");
}

TEST(CliBadInput, UnknownPluginListsTheKnownOnes) {
  ExpectBadInput(
      Ladder({"run", WriteConfig("p.toml", kQuickLike), "--set", "controller.plugin=alg9"}),
      "unknown controller plugin 'alg9'; known controllers: alg1, alg2");
}

TEST(CliBadInput, UnknownParameterListsTheDeclaredOnes) {
  ExpectBadInput(Ladder({"run", WriteConfig("p.toml", kQuickLike), "--set", "controller.q=1"}),
                 "unknown parameter 'q' for controller 'alg2'; its parameters are: s .*c");
}

TEST(CliBadInput, OutOfRangeParameterSaysTheRange) {
  ExpectBadInput(Ladder({"run", WriteConfig("p.toml", kQuickLike), "--set", "controller.c=-1"}),
                 "controller\\.c = -1 is out of range; .*range \\[0, 100\\]");
}

TEST(CliBadInput, WronglyTypedParameter) {
  ExpectBadInput(
      Ladder({"run", WriteConfig("p.toml", kQuickLike), "--set", "world.normalize_by_length=yes"}),
      "world\\.normalize_by_length must be true or false, not string \"yes\"");
  ExpectBadInput(
      Ladder({"run", WriteConfig("t.toml", std::string(kQuickLike) + "[run]\nmax_steps = 1.5\n")}),
      "t\\.toml:10:\\d+: run\\.max_steps must be an integer");
}

TEST(CliBadInput, LadderLengthMismatchGivesBothLengths) {
  const std::string path =
      ExplicitConfig("len.toml", "[0, 0]", "[0, 100]", "[300, 0]", "[300, 90]");
  ExpectBadInput(Ladder({"run", path}), "\\|a_goal - b_goal\\| = 90 but ladder_length = 100");
}

TEST(CliBadInput, CoincidingRobots) {
  const std::string path =
      ExplicitConfig("same.toml", "[5, 5]", "[5, 5]", "[300, 0]", "[300, 100]");
  ExpectBadInput(Ladder({"run", path}),
                 "robots A and B coincide at a_start = b_start = \\(5, 5\\)");
}

TEST(CliBadInput, NonFiniteNumbers) {
  ExpectBadInput(Ladder({"run", WriteConfig("p.toml", kQuickLike), "--set", "instance.L=nan"}),
                 "--set instance\\.L: instance\\.L = nan is not a finite number");
  ExpectBadInput(Ladder({"run", WriteConfig("p.toml", kQuickLike), "--set", "world.k=inf"}),
                 "world\\.k = inf is not a finite number");
}

TEST(CliBadInput, SetWithoutEquals) {
  ExpectBadInput(Ladder({"run", WriteConfig("p.toml", kQuickLike), "--set", "controller.c"}),
                 "--set 'controller\\.c' has no '='");
}

TEST(CliBadInput, MissingConfigFile) {
  ExpectBadInput(Ladder({"run", "/nonexistent/dir/none.toml"}),
                 "cannot read config file '/nonexistent/dir/none\\.toml'");
}

TEST(CliBadInput, UnknownFlagAndMissingArgument) {
  ExpectBadInput(Ladder({"run", kSource + "/configs/quick.toml", "--frobnicate"}), "frobnicate");
  ExpectBadInput(Ladder({"run"}), "config");
}

TEST(CliSweep, EveryShippedConfigPassesItsDryRun) {
  int checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kSource + "/configs")) {
    if (entry.path().extension() != ".toml") continue;
    const CliResult r = Ladder({"run", entry.path().string(), "--dry-run", "--json"});
    EXPECT_EQ(r.exit_code, 0) << entry.path() << ": " << r.err;
    ++checked;
  }
  EXPECT_GE(checked, 3);
  const CliResult sweep =
      Ladder({"run", kSource + "/configs/sweep-l200.toml", "--dry-run", "--json"});
  EXPECT_EQ(nlohmann::json::parse(sweep.out)["points"], 360);
}

TEST(CliSweep, DryRunCountsAndChecksEveryPoint) {
  const std::string path = WriteConfig(
      "dry.toml",
      std::string(kQuickLike) +
          "[sweep]\n\"instance.L\" = { from = 200, to = 1600, step = 200 }\n"
          "\"instance.alpha_deg\" = { from = 1, to = 90, step = 1 }\n"
          "controller = [{ plugin = \"alg1\", s = 3 }, { plugin = \"alg2\", c = 0.5 }]\n");
  const CliResult r = Ladder({"run", path, "--dry-run", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["points"], 2 * 8 * 90);
  EXPECT_EQ(j["first"][0],
            "controller={plugin = \"alg1\", s = 3}; instance.L=200; instance.alpha_deg=1");
  const CliResult text = Ladder({"run", path, "--dry-run"});
  EXPECT_NE(text.out.find("1440 points"), std::string::npos) << text.out;
  // A bad value anywhere in the sweep is found before anything runs.
  const std::string bad = WriteConfig(
      "dry-bad.toml", std::string(kQuickLike) + "[sweep]\n\"controller.c\" = [0.5, 1, -2]\n");
  ExpectBadInput(Ladder({"run", bad, "--dry-run"}),
                 "sweep point controller\\.c=-2: .*controller\\.c = -2 is out of range");
  const std::string zero = WriteConfig(
      "dry-zero.toml",
      std::string(kQuickLike) + "[sweep]\n\"instance.L\" = { from = 1, to = 5, step = 0 }\n");
  ExpectBadInput(Ladder({"run", zero, "--dry-run"}), "dry-zero\\.toml:10:\\d+: .*step is 0");
}

// Beyond 100 000 points only the first point and every value of every key are checked; the
// dry run used to call that "all valid" too.
TEST(CliSweep, DryRunSaysAllValidOnlyWhenEveryPointWasChecked) {
  const std::string path = WriteConfig(
      "dry-big.toml", std::string(kQuickLike) +
                          "[sweep]\n\"instance.L\" = { from = 1, to = 2000, step = 1 }\n"
                          "\"instance.alpha_deg\" = { from = 1, to = 60, step = 1 }\n");
  const CliResult text = Ladder({"run", path, "--dry-run"});
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_EQ(text.out.find("all valid"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("120000 points (instance.L x 2000, instance.alpha_deg x 60); 2059 of "
                          "them checked and valid (the first point and every value of every key"),
            std::string::npos)
      << text.out;
  const CliResult json = Ladder({"run", path, "--dry-run", "--json"});
  ASSERT_EQ(json.exit_code, 0) << json.err;
  const auto j = nlohmann::json::parse(json.out);
  EXPECT_EQ(j["points"], 120000);
  EXPECT_EQ(j["checked"], 2059);
  EXPECT_EQ(j["all_checked"], false);
  const CliResult small =
      Ladder({"run", kSource + "/configs/sweep-l200.toml", "--dry-run", "--json"});
  EXPECT_EQ(nlohmann::json::parse(small.out)["all_checked"], true);
  EXPECT_EQ(nlohmann::json::parse(small.out)["checked"], 360);
}

// `ladder run /dev/zero` read forever; a pipe would wait for a writer. Both are refused at once.
TEST(CliBadInput, ConfigThatIsADeviceOrAPipeIsRefused) {
  ExpectBadInput(Ladder({"run", "/dev/zero"}),
                 "cannot read config file '/dev/zero': it is a character device, not a regular "
                 "file");
  const std::string pipe = testing::ScratchDir(::testing::TempDir(), "ladder-cli") + "/pipe.toml";
  ASSERT_EQ(::mkfifo(pipe.c_str(), 0600), 0);
  ExpectBadInput(Ladder({"run", pipe, "--dry-run"}), "it is a pipe, not a regular file");
  std::filesystem::remove(pipe);
}

TEST(CliBadInput, PluginOfAnotherAbiIsRefusedNamingTheFile) {
  const std::string dir = kFixtures + "/abi_mismatch";
  const CliResult list = Ladder({"--plugin-path", dir, "plugins", "--json"});
  EXPECT_EQ(list.exit_code, 0);
  EXPECT_NE(list.err.find(dir + "/other_abi.so"), std::string::npos) << list.err;
  EXPECT_NE(list.err.find("built for plugin ABI 2.0"), std::string::npos) << list.err;
  // The refused library's plugin is not offered, and asking for it says why.
  ExpectBadInput(Ladder({"--plugin-path", dir, "run", WriteConfig("p.toml", kQuickLike), "--set",
                         "controller.plugin=raw_table"}),
                 "unknown controller plugin 'raw_table'.*other_abi\\.so: it was built for plugin "
                 "ABI 2\\.0");
}

TEST(CliPlugins, EnvironmentAndFlagFoldersAreSearched) {
  const CliResult r = Ladder({"plugins", "--json"}, "LADDER_PLUGIN_PATH=" + kFixtures + "/plugins");
  ASSERT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("\"go_to_goal\""), std::string::npos);
  const CliResult f = Ladder({"--plugin-path", kFixtures + "/plugins", "plugins"});
  EXPECT_NE(f.out.find("kinematic"), std::string::npos);
}

TEST(CliRunErrors, ThrowingControllerEndsTheRunWithStatusErrorAndTheProcessSurvives) {
  const std::string path =
      FixtureControllerConfig("throws.toml", "plugin = \"throws_in_compute\"\nafter = 4\n");
  const CliResult r = Ladder({"--plugin-path", kFixtures + "/plugins", "run", path, "--json"});
  EXPECT_EQ(r.exit_code, 1);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "error");
  EXPECT_EQ(j["reached"], false);
  EXPECT_NE(j["error"].get<std::string>().find("compute failed on purpose"), std::string::npos);
  EXPECT_NE(r.err.find("compute failed on purpose"), std::string::npos);
}

TEST(CliRunErrors, NonFiniteVelocityEndsTheRunWithStatusError) {
  const std::string path = FixtureControllerConfig("nan.toml", "plugin = \"nan_velocity\"\n");
  const CliResult r = Ladder({"--plugin-path", kFixtures + "/plugins", "run", path, "--json"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(nlohmann::json::parse(r.out)["status"], "error");
  EXPECT_NE(r.out.find("non-finite velocity"), std::string::npos);
}

TEST(CliSolver, SolverAddsOptimalTimeAndRatio) {
  const std::string path =
      WriteConfig("solver.toml", std::string(kQuickLike) + "[solver]\nplugin = \"lower_bound\"\n");
  const CliResult r = Ladder({"--plugin-path", kFixtures + "/plugins", "run", path, "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["optimal_time"], 200.0);
  EXPECT_NEAR(j["ratio"].get<double>(), j["steps"].get<double>() / 200.0, 1e-12);
}

TEST(CliSolve, PaperCaseAnswersWithAValidatedTheorem2Solution) {
  const CliResult r = Ladder({"solve", "--L", "200", "--alpha-deg", "1", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "theorem2");
  EXPECT_EQ(j["lower_bound"], 200.0);
  EXPECT_GT(j["optimal_time"].get<double>(), 200.0);
  EXPECT_LT(j["optimal_time"].get<double>(), 210.0);
  EXPECT_GT(j["c"].get<double>(), 0.0);
  EXPECT_TRUE(j["delta"].is_number());
  EXPECT_NE(j["message"].get<std::string>().find("end error"), std::string::npos);
}

TEST(CliSolve, Theorem1AndExplicitPointsAndTrajectory) {
  const CliResult t1 = Ladder({"solve", "--L", "200", "--alpha-deg", "45", "--json"});
  ASSERT_EQ(t1.exit_code, 0) << t1.err;
  const auto a = nlohmann::json::parse(t1.out);
  EXPECT_EQ(a["status"], "theorem1");
  EXPECT_EQ(a["optimal_time"], 200.0);
  EXPECT_TRUE(a["c"].is_null());
  // The same instance given by its points, moved and with the labels swapped.
  const CliResult ex =
      Ladder({"solve", "--a-start", "1000,0", "--b-start", "1070.7107,70.7107", "--a-goal",
              "1000,200", "--b-goal", "1070.7107,129.2893", "--json", "--trajectory-dt", "20"});
  ASSERT_EQ(ex.exit_code, 0) << ex.err;
  const auto b = nlohmann::json::parse(ex.out);
  EXPECT_EQ(b["status"], "theorem1");
  EXPECT_NEAR(b["optimal_time"].get<double>(), 200.0, 1e-3);
  EXPECT_EQ(b["b_is_robot_b"], false);
  ASSERT_TRUE(b["trajectory"].is_array());
  EXPECT_EQ(b["trajectory"].size(), 11u);
  EXPECT_NEAR(b["trajectory"][0][1].get<double>(), 1000.0, 1e-6);
  EXPECT_NEAR(b["trajectory"][10][2].get<double>(), 200.0, 1e-3);
}

TEST(CliSolve, TextOutputNamesStatusAndTime) {
  const CliResult r = Ladder({"solve", "--L", "200", "--alpha-deg", "5"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(std::regex_search(r.out, std::regex(R"(status\s+theorem2)"))) << r.out;
  EXPECT_TRUE(std::regex_search(r.out, std::regex(R"(optimal_time\s+20\d\.)"))) << r.out;
}

TEST(CliSolveBadInput, LengthsThatDifferFromTheLadder) {
  ExpectBadInput(Ladder({"solve", "--a-start", "0,0", "--b-start", "0,100", "--a-goal", "300,0",
                         "--b-goal", "300,90"}),
                 "\\|a_goal - b_goal\\| = 90 but ladder_length = 100");
  ExpectBadInput(Ladder({"solve", "--a-start", "0,0", "--b-start", "0,50", "--a-goal", "300,0",
                         "--b-goal", "300,50", "--ladder-length", "50.5"}),
                 "\\|a_start - b_start\\| = 50 but ladder_length = 50.5");
}

TEST(CliSolveBadInput, CoincidingPointsNonNumbersAndMixedForms) {
  ExpectBadInput(Ladder({"solve", "--a-start", "3,3", "--b-start", "3,3", "--a-goal", "300,0",
                         "--b-goal", "300,100"}),
                 "coincide");
  ExpectBadInput(Ladder({"solve", "--a-start", "abc", "--b-start", "0,100", "--a-goal", "300,0",
                         "--b-goal", "300,100"}),
                 "--a-start 'abc' is not a point");
  ExpectBadInput(Ladder({"solve", "--a-start", "1,2,3", "--b-start", "0,100", "--a-goal", "300,0",
                         "--b-goal", "300,100"}),
                 "is not a point");
  ExpectBadInput(Ladder({"solve", "--L", "abc", "--alpha-deg", "3"}), "--L");
  ExpectBadInput(Ladder({"solve", "--L", "nan", "--alpha-deg", "3"}), "--L nan is not allowed");
  ExpectBadInput(Ladder({"solve", "--L", "200", "--alpha-deg", "3", "--a-start", "0,0"}),
                 "not both");
  ExpectBadInput(Ladder({"solve", "--L", "200"}), "both --L and --alpha-deg");
  ExpectBadInput(Ladder({"solve"}), "no instance given");
  ExpectBadInput(Ladder({"solve", "--L", "200", "--alpha-deg", "1", "--param", "end_tolerance=5"}),
                 "--param solver\\.end_tolerance: solver\\.end_tolerance = 5 is out of range");
  ExpectBadInput(Ladder({"solve", "--L", "200", "--alpha-deg", "1", "--solver", "nope"}),
                 "^ladder: error: --solver: unknown solver plugin 'nope'; known solvers: "
                 "chen_optimal");
}

TEST(CliSolveBadInput, TrajectoryDtThatWouldGiveTooManySamples) {
  // 1e-6 would be some 2e8 samples: refused at once, with a dt that works.
  const CliResult r =
      Ladder({"solve", "--L", "200", "--alpha-deg", "1", "--trajectory-dt", "1e-6"});
  ExpectBadInput(r,
                 "^ladder: error: --trajectory-dt 1e-06 would give \\d+ samples of the optimal "
                 "motion \\(time [0-9.]+\\), more than the limit of 1000000; give "
                 "--trajectory-dt 0\\.001 or larger");
  const CliResult ok =
      Ladder({"solve", "--L", "200", "--alpha-deg", "1", "--trajectory-dt", "0.001", "--json"});
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
}

TEST(CliBadInput, ConfigThatIsAFolderOrNamesNoPlainFile) {
  const std::filesystem::path folder =
      std::filesystem::path(WriteConfig("placeholder.toml", "")).parent_path() / "a-folder";
  std::filesystem::create_directories(folder);
  ExpectBadInput(Ladder({"run", folder.string()}), "': it is a folder; give the path of a \\.toml");
  for (const char* name : {"", ".", "..", "../escape", "a/b"}) {
    const std::string path = WriteConfig("named.toml", std::string("name = \"") + name + "\"\n" +
                                                           "[world]\nplugin = \"ideal_spring\"\n");
    ExpectBadInput(Ladder({"run", path}),
                   "named\\.toml:1:8: name = .* cannot name the default "
                   "results DB results/<name>\\.db");
  }
}

TEST(CliSolve, UnsolvedIsARuntimeFailureWithTheReason) {
  const CliResult r = Ladder(
      {"solve", "--L", "200", "--alpha-deg", "1", "--param", "end_tolerance=1e-16", "--json"});
  EXPECT_EQ(r.exit_code, 1);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "unsolved");
  EXPECT_TRUE(j["optimal_time"].is_null());
  EXPECT_NE(r.err.find("rejected"), std::string::npos) << r.err;
}

TEST(CliRunWithSolver, ChenOptimalAddsOptimalTimeAndRatioToTheRun) {
  const std::string path =
      WriteConfig("ratio.toml", std::string(kQuickLike) + "[solver]\nplugin = \"chen_optimal\"\n");
  const CliResult r = Ladder({"run", path, "--json", "--set", "instance.alpha_deg=1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["solver"], "chen_optimal");
  EXPECT_EQ(j["solver_status"], "theorem2");
  const double optimal = j["optimal_time"].get<double>();
  EXPECT_GT(optimal, 200.0);
  EXPECT_NEAR(j["ratio"].get<double>(), j["steps"].get<double>() / optimal, 1e-12);
  EXPECT_GE(j["ratio"].get<double>(), 1.0);
  // The ratio compares times: with dt = 0.5 each step lasts half a time unit.
  const CliResult half =
      Ladder({"run", path, "--json", "--set", "instance.alpha_deg=1", "--set", "run.dt=0.5"});
  ASSERT_EQ(half.exit_code, 0) << half.err;
  const auto h = nlohmann::json::parse(half.out);
  EXPECT_NEAR(h["ratio"].get<double>(), 0.5 * h["steps"].get<double>() / optimal, 1e-12);
}

}  // namespace
}  // namespace ladder
