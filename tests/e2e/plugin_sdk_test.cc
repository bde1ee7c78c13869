// The plugin SDK as a user meets it: every command of docs/plugin-guide.md run in order against a
// ladder installed into a scratch prefix (scaffold, out-of-tree build, test, sweep, query, report,
// install, run without --plugin-path); the other two kinds scaffolded and run; new-plugin's
// refusals; plugins --check on good and broken libraries.
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/stat.h>

#include <algorithm>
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

// cmake --install puts the man page beside the rest, as the build wrote it.
TEST(PluginSdk, TheInstallHasTheManPage) {
  const fs::path page = Prefix() / "share" / "man" / "man1" / "ladder.1";
  ASSERT_TRUE(fs::is_regular_file(page)) << page;
  EXPECT_EQ(testing::ReadWholeFile(page.string()),
            testing::RunProgram(LADDER_CLI, {"manpage"}).out);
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
  EXPECT_NE(r.out.find("ABI          1.7"), std::string::npos) << r.out;
  // The scaffold builds Release when no build type is given.
  EXPECT_NE(r.out.find("  build        optimised, assertions off (NDEBUG)\n"), std::string::npos)
      << r.out;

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

  // Asked for Debug, the same project builds a plugin that says it is not optimised, and ladder
  // says how to rebuild it.
  const CliResult debug = RunScript(
      Prelude(project),
      {"cmake -S . -B build-debug -DCMAKE_BUILD_TYPE=Debug -DCMAKE_PREFIX_PATH=\"$PREFIX\" "
       ">/dev/null",
       "cmake --build build-debug --target ladder_plugin_my_controller >/dev/null",
       "ladder plugins --check build-debug/lib/ladder/plugins/my_controller.so"});
  ASSERT_EQ(debug.exit_code, 0) << debug.out << "\n" << debug.err;
  EXPECT_NE(debug.out.find("  build        not optimised, assertions on\n"), std::string::npos)
      << debug.out;
  EXPECT_NE(debug.err.find("ladder: warning: controller 'my_controller' ('"), std::string::npos)
      << debug.err;
  EXPECT_NE(debug.err.find("rebuild it with -DCMAKE_BUILD_TYPE=Release"), std::string::npos)
      << debug.err;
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

size_t Count(const std::string& text, const std::string& part) {
  size_t n = 0;
  for (size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) ++n;
  return n;
}

// A sweep of two points (or, with `sweep` false, one run) with the built-in world and the
// controller `controller`.
std::string SweepConfig(const fs::path& dir, const std::string& controller, bool sweep = true) {
  return testing::WriteTextFile(
      dir.string(), controller + (sweep ? "-sweep" : "-run") + ".toml",
      "name = \"t\"\n[world]\nplugin = \"ideal_spring\"\n[controller]\nplugin = \"" + controller +
          "\"\n[instance]\nL = 200\nalpha_deg = 30\n" +
          (sweep ? "[sweep]\n\"instance.alpha_deg\" = [30, 60]\n" : ""));
}

void Exec(const std::string& db, const std::string& sql) {
  sqlite3* h = nullptr;
  ASSERT_EQ(sqlite3_open(db.c_str(), &h), SQLITE_OK);
  char* error = nullptr;
  EXPECT_EQ(sqlite3_exec(h, sql.c_str(), nullptr, nullptr, &error), SQLITE_OK)
      << (error ? error : "");
  sqlite3_free(error);
  sqlite3_close(h);
}

// A plugin compiled without optimisation is shown as such wherever a plugin is shown, and a run
// that uses it says so once; one that predates the build information is "unknown".
TEST(PluginProvenance, AnUnoptimisedPluginIsShownAndWarnedAboutOnce) {
  const std::string root = LADDER_FIXTURE_ROOT;
  const std::string slow = root + "/unoptimised/unoptimised.so";
  const std::string warning =
      "') was built without optimisation and runs many times slower than "
      "it could; rebuild it with -DCMAKE_BUILD_TYPE=Release";
  const CliResult check = testing::RunProgram(LADDER_CLI, {"plugins", "--check", slow});
  ASSERT_EQ(check.exit_code, 0) << check.err;
  EXPECT_NE(check.out.find("  build        not optimised, assertions on\n"), std::string::npos)
      << check.out;
  EXPECT_EQ(Count(check.err, warning), 1u) << check.err;
  EXPECT_EQ(check.err.rfind("ladder: warning: controller 'unoptimised' ('", 0), 0u) << check.err;
  const CliResult json = testing::RunProgram(LADDER_CLI, {"plugins", "--check", slow, "--json"});
  ASSERT_EQ(json.exit_code, 0) << json.err;
  const nlohmann::json j = nlohmann::json::parse(json.out);
  EXPECT_EQ(j["abi"], "1.7");
  EXPECT_EQ(j["build"]["summary"], "not optimised");
  EXPECT_EQ(j["build"]["optimised"], false);
  EXPECT_EQ(j["build"]["ndebug"], false);

  const CliResult old =
      testing::RunProgram(LADDER_CLI, {"plugins", "--check", root + "/abi_1_0/abi_1_0.so"});
  ASSERT_EQ(old.exit_code, 0) << old.err;
  EXPECT_NE(old.out.find("  build        unknown (the table predates ABI 1.2"), std::string::npos)
      << old.out;
  EXPECT_EQ(old.err, "");
  const CliResult unknown = testing::RunProgram(
      LADDER_CLI, {"plugins", "--check", root + "/no_build_info/no_build_info.so", "--json"});
  ASSERT_EQ(unknown.exit_code, 0) << unknown.err;
  EXPECT_TRUE(nlohmann::json::parse(unknown.out)["build"]["optimised"].is_null()) << unknown.out;

  const CliResult list =
      testing::RunProgram(LADDER_CLI, {"--plugin-path", root + "/unoptimised", "plugins"});
  ASSERT_EQ(list.exit_code, 0) << list.err;
  EXPECT_NE(list.out.find("BUILD"), std::string::npos) << list.out;
  const size_t row = list.out.find("\ncontroller  unoptimised");
  ASSERT_NE(row, std::string::npos) << list.out;
  EXPECT_NE(list.out.find("not optimised  test fixture", row), std::string::npos) << list.out;
  const CliResult list_json = testing::RunProgram(
      LADDER_CLI, {"--plugin-path", root + "/unoptimised", "plugins", "--json"});
  ASSERT_EQ(list_json.exit_code, 0) << list_json.err;
  for (const auto& p : nlohmann::json::parse(list_json.out)) {
    // The built-in plugins are built as this test is.
#ifdef __OPTIMIZE__
    const bool built_in_optimised = true;
#else
    const bool built_in_optimised = false;
#endif
    EXPECT_EQ(p["build"]["optimised"], p["name"] == "unoptimised" ? false : built_in_optimised)
        << p.dump();
  }

  // A sweep of two points: one warning, and the plugins table says which library was which.
  const fs::path work = Dir() / "unoptimised";
  fs::create_directories(work);
  const std::string db = (work / "slow.db").string();
  const CliResult run =
      testing::RunProgram(LADDER_CLI, {"--plugin-path", root + "/unoptimised", "run",
                                       SweepConfig(work, "unoptimised"), "--db", db, "--quiet"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(Count(run.err, warning), 1u) << run.err;
  EXPECT_EQ(testing::QueryRows(db,
                               "SELECT kind, name, optimised, ndebug FROM plugins WHERE kind "
                               "= 'controller'"),
            std::vector<std::string>{"controller|unoptimised|0|0"});
  // One run, not a sweep: the same single warning.
  const CliResult single = testing::RunProgram(
      LADDER_CLI,
      {"--plugin-path", root + "/unoptimised", "run", SweepConfig(work, "unoptimised", false)});
  EXPECT_EQ(single.exit_code, 0) << single.err;
  EXPECT_EQ(Count(single.err, warning), 1u) << single.err;
}

// Two plugins of one kind and name on the search path: both listed with their paths, the first
// wins, and a run that uses it says so once, naming both.
TEST(PluginProvenance, EveryCopyOfAPluginIsListedAndARunNamesTheOneItUses) {
  const std::string root = LADDER_FIXTURE_ROOT;
  const std::vector<std::string> path = {"--plugin-path", root + "/shadow", "--plugin-path",
                                         root + "/plugins"};
  auto with = [&](std::vector<std::string> args) {
    args.insert(args.begin(), path.begin(), path.end());
    return testing::RunProgram(LADDER_CLI, args);
  };
  const std::string used = root + "/shadow/shadow.so";
  const std::string shadowed = root + "/plugins/go_to_goal.so";
  const CliResult list = with({"plugins"});
  ASSERT_EQ(list.exit_code, 0) << list.err;
  EXPECT_NE(list.out.find("    2 copies on the search path; the first wins:\n"
                          "      used      " +
                          used + "\n      shadowed  " + shadowed + " (version 0.0.1, "),
            std::string::npos)
      << list.out;
  const CliResult json = with({"plugins", "--json"});
  ASSERT_EQ(json.exit_code, 0) << json.err;
  for (const auto& p : nlohmann::json::parse(json.out)) {
    ASSERT_TRUE(p["shadowed"].is_array()) << p.dump();
    if (p["name"] != "go_to_goal") {
      EXPECT_TRUE(p["shadowed"].empty()) << p.dump();
      continue;
    }
    EXPECT_EQ(p["path"], used);
    ASSERT_EQ(p["shadowed"].size(), 1u);
    EXPECT_EQ(p["shadowed"][0]["path"], shadowed);
  }

  const fs::path work = Dir() / "copies";
  fs::create_directories(work);
  const std::string warning = "controller 'go_to_goal' is on the search path 2 times: '" + used +
                              "' is used, found first; '" + shadowed + "' is not";
  const CliResult run = with(
      {"run", SweepConfig(work, "go_to_goal"), "--db", (work / "copies.db").string(), "--quiet"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(Count(run.err, warning), 1u) << run.err;
  EXPECT_EQ(testing::QueryRows((work / "copies.db").string(),
                               "SELECT path FROM plugins WHERE kind = 'controller'"),
            std::vector<std::string>{used});
  // The same folder twice is one copy: nothing to say.
  const CliResult once =
      testing::RunProgram(LADDER_CLI, {"--plugin-path", root + "/plugins", "--plugin-path",
                                       root + "/plugins", "run", SweepConfig(work, "go_to_goal"),
                                       "--db", (work / "once.db").string(), "--quiet"});
  ASSERT_EQ(once.exit_code, 0) << once.err;
  EXPECT_EQ(once.err, "");
}

// One plugin whose description and doc are not UTF-8 does not break the JSON listing of all.
TEST(PluginProvenance, TextsThatAreNotUtf8AreEscapedInJson) {
  const std::string root = LADDER_FIXTURE_ROOT;
  const CliResult list =
      testing::RunProgram(LADDER_CLI, {"--plugin-path", root + "/bad_utf8", "plugins", "--json"});
  ASSERT_EQ(list.exit_code, 0) << list.err;
  EXPECT_EQ(list.err, "");
  const nlohmann::json all = nlohmann::json::parse(list.out);
  bool found = false, alg1 = false;
  for (const auto& p : all) {
    alg1 = alg1 || p["name"] == "alg1";
    if (p["name"] != "bad_utf8") continue;
    found = true;
    EXPECT_EQ(p["description"], "test fixture: \\xFF is not UTF-8");
    EXPECT_EQ(p["params"][0]["doc"], "fraction of max speed \\xC3");
  }
  EXPECT_TRUE(found && alg1) << list.out;
  const CliResult check = testing::RunProgram(
      LADDER_CLI, {"plugins", "--check", root + "/bad_utf8/bad_utf8.so", "--json"});
  ASSERT_EQ(check.exit_code, 0) << check.err;
  EXPECT_EQ(nlohmann::json::parse(check.out)["description"], "test fixture: \\xFF is not UTF-8");
}

// A library others could change is refused by every command, saying why and how to override.
TEST(PluginProvenance, AWorldWritableLibraryIsRefusedWithTheReasonAndTheOverride) {
  const fs::path work = Dir() / "insecure";
  fs::create_directories(work / "plugins");
  const std::string copy = (work / "plugins/go_to_goal.so").string();
  fs::copy_file(std::string(LADDER_FIXTURE_ROOT) + "/plugins/go_to_goal.so", copy,
                fs::copy_options::overwrite_existing);
  ASSERT_EQ(chmod(copy.c_str(), 0666), 0);
  const std::string reason = "refused as unsafe: the library '" + copy +
                             "' is writable by every user (mode 0666), so anyone could change "
                             "the code ladder would run; remove that permission (chmod o-w '" +
                             copy + "'), or set LADDER_ALLOW_INSECURE_PLUGINS=1 to load it anyway";
  const CliResult check = testing::RunProgram(LADDER_CLI, {"plugins", "--check", copy});
  EXPECT_EQ(check.exit_code, 2);
  EXPECT_EQ(check.err, "ladder: error: '" + copy + "' is not a usable ladder plugin: " + reason +
                           " (only if you trust every user of this machine)\n");
  const std::string config = SweepConfig(work, "go_to_goal");
  const std::string db = (work / "refused.db").string();
  const CliResult run = testing::RunProgram(
      LADDER_CLI, {"--plugin-path", (work / "plugins").string(), "run", config, "--db", db});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("unknown controller plugin 'go_to_goal'"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find(copy + ": " + reason), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(db));
  const CliResult allowed = testing::RunProgram(
      LADDER_CLI,
      {"--plugin-path", (work / "plugins").string(), "run", config, "--db", db, "--quiet"},
      "LADDER_ALLOW_INSECURE_PLUGINS=1");
  EXPECT_EQ(allowed.exit_code, 0) << allowed.err;
}

// A DB of schema 1 (no build columns) gets them on its next run, with everything stored before
// unchanged and NULL (unknown) for its plugins; merge carries the columns over.
TEST(PluginProvenance, ASchema1DbIsMigratedKeepingEveryStoredRow) {
  const fs::path work = Dir() / "migrate";
  fs::create_directories(work);
  const std::string config = SweepConfig(work, "alg2");
  const std::string db = (work / "old.db").string();
  ASSERT_EQ(testing::RunProgram(LADDER_CLI, {"run", config, "--db", db, "--quiet"}).exit_code, 0);
  // What ladder of schema 1 wrote: no build columns.
  Exec(db,
       "ALTER TABLE plugins DROP COLUMN optimised; ALTER TABLE plugins DROP COLUMN ndebug; "
       "UPDATE meta SET value = '1' WHERE key = 'schema_version'");
  const std::string stored =
      "SELECT e.id, e.name, e.created_at, e.config_sha256, e.status, p.kind, p.name, p.version, "
      "p.path, p.sha256, r.point_index, r.steps, r.optimal_time FROM experiments e JOIN plugins p "
      "ON p.experiment_id = e.id JOIN runs r ON r.experiment_id = e.id ORDER BY 1, 6, 7, 11";
  const std::vector<std::string> before = testing::QueryRows(db, stored);
  ASSERT_EQ(before.size(), 2u * 2u);  // the world and the controller, two points
  // Reading does not change it.
  ASSERT_EQ(testing::RunProgram(LADDER_CLI, {"query", db}).exit_code, 0);
  EXPECT_EQ(testing::QueryRows(db, "SELECT value FROM meta WHERE key = 'schema_version'"),
            std::vector<std::string>{"1"});

  const CliResult again = testing::RunProgram(LADDER_CLI, {"run", config, "--db", db, "--quiet"});
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(testing::QueryRows(db, "SELECT value FROM meta WHERE key = 'schema_version'"),
            std::vector<std::string>{"4"});
  std::vector<std::string> after = testing::QueryRows(db, stored);
  ASSERT_EQ(after.size(), 2 * before.size());
  after.resize(before.size());
  EXPECT_EQ(after, before);
  EXPECT_EQ(testing::QueryRows(db,
                               "SELECT experiment_id, count(*), count(optimised), count(ndebug) "
                               "FROM plugins GROUP BY 1 ORDER BY 1"),
            (std::vector<std::string>{"1|2|0|0", "2|2|2|2"}));
  EXPECT_EQ(testing::QueryRows(db, "PRAGMA integrity_check"), std::vector<std::string>{"ok"});

  // Shards of both schemas merge; the build columns come along from the newer one only.
  const std::string shard0 = (work / "shard-0.db").string();
  const std::string shard1 = (work / "shard-1.db").string();
  for (const auto& [shard, index] : {std::pair{shard0, "0/2"}, std::pair{shard1, "1/2"}}) {
    ASSERT_EQ(
        testing::RunProgram(LADDER_CLI, {"run", config, "--db", shard, "--shard", index, "--quiet"})
            .exit_code,
        0);
  }
  const std::string merged = (work / "merged.db").string();
  const CliResult merge = testing::RunProgram(LADDER_CLI, {"merge", merged, shard0, shard1});
  ASSERT_EQ(merge.exit_code, 0) << merge.err;
  EXPECT_EQ(testing::QueryRows(merged, "SELECT count(*), count(optimised) FROM plugins"),
            std::vector<std::string>{"2|2"});
  Exec(shard0,
       "ALTER TABLE plugins DROP COLUMN optimised; ALTER TABLE plugins DROP COLUMN ndebug; "
       "UPDATE meta SET value = '1' WHERE key = 'schema_version'");
  Exec(shard1,
       "ALTER TABLE plugins DROP COLUMN optimised; ALTER TABLE plugins DROP COLUMN ndebug; "
       "UPDATE meta SET value = '1' WHERE key = 'schema_version'");
  const std::string merged_old = (work / "merged-old.db").string();
  const CliResult merge_old =
      testing::RunProgram(LADDER_CLI, {"merge", merged_old, shard0, shard1});
  ASSERT_EQ(merge_old.exit_code, 0) << merge_old.err;
  EXPECT_EQ(testing::QueryRows(merged_old, "SELECT count(*), count(optimised) FROM plugins"),
            std::vector<std::string>{"2|0"});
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
      {root + "/requires_no_scene/requires_no_scene.so",
       "states what it requires of a scene (scene_requires) but has no scene functions"},
      {root + "/requires_unknown/requires_unknown.so",
       "requires something of a scene this ladder does not know"},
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
  EXPECT_EQ(j["abi"], "1.7");
  EXPECT_EQ(j["entry_point"], "ladder_plugin_entry");
  EXPECT_EQ(j["params"][1]["type"], "string");
  EXPECT_EQ(j["params"][1]["default"], "direct");
  EXPECT_EQ(j["scenes"]["requires"], nlohmann::json::array());

  // A world that requires every robot's max acceleration (ABI 1.5) says so, and that it cannot
  // run the paper's instance.
  const std::string accel = root + "/plugins/accel_world.so";
  const CliResult text = testing::RunProgram(LADDER_CLI, {"plugins", "--check", accel});
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("  scenes       only scenes that give every robot's max acceleration "
                          "(not the paper's), including those with more than two robots"),
            std::string::npos)
      << text.out;
  const CliResult accel_json =
      testing::RunProgram(LADDER_CLI, {"plugins", "--check", accel, "--json"});
  ASSERT_EQ(accel_json.exit_code, 0) << accel_json.err;
  const nlohmann::json a = nlohmann::json::parse(accel_json.out);
  EXPECT_EQ(a["scenes"]["requires"], nlohmann::json::array({"max_accel"}));
  EXPECT_EQ(a["scenes"]["paper"], false);
}

}  // namespace
}  // namespace ladder
