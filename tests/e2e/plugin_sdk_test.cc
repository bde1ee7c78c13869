// The plugin SDK as a user meets it: every command of docs/plugin-guide.md run in order against a
// ladder installed into a scratch prefix (scaffold, out-of-tree build, test, sweep, query, report,
// install, run without --plugin-path); the other two kinds scaffolded and run; new-plugin's
// refusals; plugins --check on good and broken libraries.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_runner.h"
#include "sqlite_rows.h"

namespace ladder {
namespace {

namespace fs = std::filesystem;
using testing::CliResult;
using testing::ShellQuote;

fs::path Dir() {
  return testing::ScratchDir(::testing::TempDir(), "ladder-plugin-sdk");
}

// The commands of the guide: the lines starting with "$ " inside ```console blocks.
std::vector<std::string> GuideCommands() {
  std::istringstream in(testing::ReadWholeFile(LADDER_SOURCE_DIR "/docs/plugin-guide.md"));
  std::vector<std::string> commands;
  bool console = false;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("```", 0) == 0) {
      console = line == "```console";
      continue;
    }
    if (console && line.rfind("$ ", 0) == 0) commands.push_back(line.substr(2));
  }
  return commands;
}

// A shell script that installs nothing itself: `prelude` sets the scene, then `commands` run in
// order, each echoed, stopping at the first failure.
CliResult RunScript(const std::string& prelude, const std::vector<std::string>& commands) {
  std::string script = "set -e\n" + prelude + "\n";
  for (const std::string& c : commands) script += "echo " + ShellQuote("+ " + c) + "\n" + c + "\n";
  return testing::RunProgram("/bin/sh", {"-c", script});
}

// One installed ladder for the whole test program.
const fs::path& Prefix() {
  static const fs::path prefix = [] {
    fs::path p = Dir() / "prefix";
    fs::remove_all(p);
    const CliResult r =
        testing::RunProgram("cmake", {"--install", LADDER_BUILD_DIR, "--prefix", p.string()});
    EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
    return p;
  }();
  return prefix;
}

std::string Prelude(const fs::path& work) {
  return "export LADDER_BUILD=" + ShellQuote(LADDER_BUILD_DIR) +
         " PREFIX=" + ShellQuote(Prefix().string()) +
         "\nexport PATH=\"$PREFIX/bin:$PATH\"\nunset LADDER_PLUGIN_PATH\ncd " +
         ShellQuote(work.string());
}

TEST(PluginSdk, EveryCommandOfThePluginGuideWorksAsWritten) {
  const std::vector<std::string> commands = GuideCommands();
  ASSERT_GE(commands.size(), 15u) << "the guide lost its commands";
  const fs::path work = Dir() / "guide";
  fs::remove_all(work);
  fs::create_directories(work);
  const CliResult r = RunScript(Prelude(work), commands);
  ASSERT_EQ(r.exit_code, 0) << r.out << "\n" << r.err;

  // The scaffold, the out-of-tree build and its own test.
  const fs::path project = work / "my_controller";
  for (const char* f : {"CMakeLists.txt", "src/my_controller.cc", "test/my_controller_test.cc",
                        "my_controller.toml", "README.md", "results/.gitignore"}) {
    EXPECT_TRUE(fs::exists(project / f)) << f;
  }
  EXPECT_NE(r.out.find("100% tests passed"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("my_controller.so: a usable ladder plugin"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("ABI          1.1"), std::string::npos) << r.out;

  // The sweep (twice, the second with gain 0.5) and the run of the installed plugin.
  const std::string db = (project / "results/my_controller.db").string();
  EXPECT_EQ(testing::QueryRows(db, "SELECT count(*) FROM experiments"),
            std::vector<std::string>{"2"});
  EXPECT_EQ(testing::QueryRows(db,
                               "SELECT experiment_id, controller, count(*), sum(reached) FROM "
                               "runs GROUP BY 1, 2 ORDER BY 1"),
            (std::vector<std::string>{"1|my_controller|9|9", "2|my_controller|9|9"}));
  // Half the speed, about twice the steps.
  const std::vector<std::string> ratio =
      testing::QueryRows(db,
                         "SELECT round(avg(CASE experiment_id WHEN 2 THEN steps END) * 1.0 / "
                         "avg(CASE experiment_id WHEN 1 THEN steps END), 1) FROM runs");
  EXPECT_EQ(ratio, std::vector<std::string>{"2.0"});
  EXPECT_TRUE(fs::is_regular_file(project / "results/report/index.html"));
  const std::string installed = (project / "results/installed.db").string();
  EXPECT_EQ(testing::QueryRows(installed, "SELECT controller, count(*), sum(reached) FROM runs"),
            std::vector<std::string>{"my_controller|9|9"});
  EXPECT_TRUE(fs::is_regular_file(Prefix() / "lib/ladder/plugins/my_controller.so"));
}

TEST(PluginSdk, WorldAndSolverScaffoldsBuildTestAndRun) {
  const fs::path work = Dir() / "kinds";
  fs::remove_all(work);
  fs::create_directories(work);
  for (const std::string kind : {"world", "solver"}) {
    const std::string name = "my_" + kind;
    const CliResult r =
        RunScript(Prelude(work), {"ladder new-plugin " + kind + " " + name, "cd " + name,
                                  "cmake -S . -B build -DCMAKE_PREFIX_PATH=\"$PREFIX\" >/dev/null",
                                  "cmake --build build >/dev/null", "ctest --test-dir build",
                                  "ladder --plugin-path build/lib/ladder/plugins run " + name +
                                      ".toml --db results/" + name + ".db --quiet"});
    ASSERT_EQ(r.exit_code, 0) << r.out << "\n" << r.err;
    EXPECT_NE(r.out.find("100% tests passed"), std::string::npos) << r.out;
    const std::string column = kind == "world" ? "world" : "solver";
    EXPECT_EQ(testing::QueryRows((work / name / "results" / (name + ".db")).string(),
                                 "SELECT " + column +
                                     ", count(*), sum(reached), "
                                     "min(optimal_time) > 0 FROM runs"),
              std::vector<std::string>{name + "|9|9|1"});
  }
}

TEST(PluginSdk, NewPluginRefusesBadNamesClashesAndNonEmptyFoldersWritingNothing) {
  const fs::path work = Dir() / "refusals";
  fs::remove_all(work);
  fs::create_directories(work / "taken");
  testing::WriteTextFile((work / "taken").string(), "keep.txt", "mine");
  const fs::path ladder = Prefix() / "bin/ladder";
  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{"controller", "9lives"}, "plugin name '9lives' is not an identifier"},
      {{"controller", "my-controller"}, "plugin name 'my-controller' is not an identifier"},
      {{"controller", "alg1"}, "a controller plugin named 'alg1' already exists"},
      {{"world", "ideal_spring"}, "a world plugin named 'ideal_spring' already exists"},
      {{"gadget", "x"}, "unknown plugin kind 'gadget'; write controller, world or solver"},
      {{"controller", "fresh", "-o", (work / "taken").string()},
       "already exists and is not an empty folder"}};
  for (const Case& c : cases) {
    std::vector<std::string> args = {"new-plugin"};
    args.insert(args.end(), c.args.begin(), c.args.end());
    const CliResult r = testing::RunProgram(ladder.string(), args);
    EXPECT_EQ(r.exit_code, 2) << c.message;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
  }
  // The same name of another kind is fine; nothing was written by the refusals.
  EXPECT_FALSE(fs::exists(work / "9lives"));
  EXPECT_EQ(testing::ReadWholeFile((work / "taken/keep.txt").string()), "mine");
  EXPECT_EQ(std::distance(fs::directory_iterator(work / "taken"), fs::directory_iterator{}), 1);
  const CliResult ok = testing::RunProgram(
      ladder.string(), {"new-plugin", "solver", "alg1", "-o", (work / "alg1").string()});
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
}

TEST(PluginSdk, PluginsCheckSaysWhatALibraryIsOrWhyItIsNotAPlugin) {
  const std::string root = LADDER_FIXTURE_ROOT;
  struct Case {
    std::string file, message;
  };
  const std::vector<Case> bad = {
      {root + "/abi_mismatch/other_abi.so", "it was built for plugin ABI 2.0"},
      {root + "/small_table/small_table.so", "its plugin table is 24 bytes"},
      {root + "/no_entry/no_entry.so", "does not export the entry symbol ladder_plugin_entry"},
      {root + "/not_elf/garbage.so", "not a shared library"},
      {root + "/string_on_1_0/string_on_1_0.so", "needs plugin ABI 1.1"},
      {root + "/missing.so", "does not exist or is not a regular file"}};
  for (const Case& c : bad) {
    const CliResult r = testing::RunProgram(LADDER_CLI, {"plugins", "--check", c.file});
    EXPECT_EQ(r.exit_code, 2) << c.file;
    EXPECT_NE(r.err.find("'" + c.file + "'"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
  }
  const CliResult json = testing::RunProgram(
      LADDER_CLI, {"plugins", "--check", root + "/plugins/text_param.so", "--json"});
  ASSERT_EQ(json.exit_code, 0) << json.err;
  const nlohmann::json j = nlohmann::json::parse(json.out);
  EXPECT_EQ(j["name"], "text_param");
  EXPECT_EQ(j["kind"], "controller");
  EXPECT_EQ(j["abi"], "1.1");
  EXPECT_EQ(j["entry_point"], "ladder_plugin_entry");
  EXPECT_EQ(j["params"][1]["type"], "string");
  EXPECT_EQ(j["params"][1]["default"], "direct");
}

}  // namespace
}  // namespace ladder
