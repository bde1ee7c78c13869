// Plugins built against the ABI 1.3 SDK as it was released, before 1.4 added scenes
// (tests/e2e/fixtures/abi_1_3/README.md), in today's ladder: they load, `ladder plugins` shows
// their ABI and that they handle the paper's scene only, their runs of the paper's instances are
// today's alg1 and ideal_spring bit for bit, and a scene they cannot handle is refused before
// anything runs, naming the plugin and what the scene needs.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.h"
#include "ladder/plugin_abi.h"
#include "sha256.h"

namespace ladder {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;
using testing::CliResult;

const std::string kFixtureDir = LADDER_ABI_1_3_DIR;             // the built libraries
const std::string kFixtureSources = LADDER_ABI_1_3_SOURCE_DIR;  // the frozen SDK and the sources

// `ladder --plugin-path <the fixtures' folder> ARGS...`: the 1.3 plugins, then today's.
CliResult Ladder(const std::vector<std::string>& args) {
  std::vector<std::string> all = {"--plugin-path", kFixtureDir};
  all.insert(all.end(), args.begin(), args.end());
  return testing::RunProgram(LADDER_CLI, all);
}

fs::path Dir() {
  return testing::ScratchDir(::testing::TempDir(), "ladder-abi-compat");
}

std::string WriteConfig(const std::string& name, const std::string& text) {
  return testing::WriteTextFile(Dir().string(), name, text);
}

std::string Library(const std::string& name) {
  return kFixtureDir + "/" + name + ".so";
}

// The bits of a double: equal bits are the same number, +0 and -0 differ, NaN equals itself.
uint64_t Bits(double v) {
  return std::bit_cast<uint64_t>(v);
}

// A double with its bits, for a failure message that shows a difference below the 17th digit.
std::string Exact(double v) {
  char text[64];
  std::snprintf(text, sizeof text, "%.17g (0x%016llx)", v,
                static_cast<unsigned long long>(Bits(v)));
  return text;
}

// Every cell of `sql` on `db`, a REAL as Exact() gives it (bit for bit, unlike SQLite's own text of
// a double), the others as SQLite's text; one string per row, cells joined by '|'.
std::vector<std::string> ExactRows(const std::string& db, const std::string& sql) {
  sqlite3* h = nullptr;
  EXPECT_EQ(sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK) << db;
  sqlite3_stmt* s = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(h, sql.c_str(), -1, &s, nullptr), SQLITE_OK) << sqlite3_errmsg(h);
  std::vector<std::string> rows;
  while (s != nullptr && sqlite3_step(s) == SQLITE_ROW) {
    std::string row;
    for (int c = 0; c < sqlite3_column_count(s); ++c) {
      if (c > 0) row += "|";
      if (sqlite3_column_type(s, c) == SQLITE_FLOAT) {
        row += Exact(sqlite3_column_double(s, c));
      } else if (sqlite3_column_type(s, c) == SQLITE_NULL) {
        row += "NULL";
      } else {
        row += reinterpret_cast<const char*>(sqlite3_column_text(s, c));
      }
    }
    rows.push_back(row);
  }
  sqlite3_finalize(s);
  sqlite3_close(h);
  return rows;
}

// A config of the paper's family with this world and controller.
std::string PaperConfig(const std::string& world, const std::string& controller,
                        const std::string& rest) {
  return "name = \"abi-compat\"\n[world]\nplugin = \"" + world + "\"\n[controller]\nplugin = \"" +
         controller + "\"\n" + rest;
}

// ---- the libraries -----------------------------------------------------------------------------

// The frozen headers are the released ones byte for byte below their top comment; a change to
// them (a reformat included) would test something no user built against.
TEST(AbiCompat, TheFrozenHeadersAreTheReleasedOnes) {
  struct Frozen {
    const char* file;
    const char* released_start;  // the released file's first line, where the top comment ends
    const char* sha256;          // of `git show 27f2722:engine/include/ladder/<file>`
  };
  for (const Frozen& f :
       {Frozen{"plugin_abi.h", "\n/* ladder plugin ABI: the C boundary between the engine",
               "a94a11c6ac703472b5edca794198581a31a14f99eebd1235514dee6103fd352a"},
        Frozen{"plugin.h", "\n// The C++ side of the plugin SDK: write an ordinary class",
               "02e45ec04961f63188c975e221546b15a5d1c8a5b6ba3eb21945a435ac09f059"}}) {
    const std::string text = testing::ReadWholeFile(kFixtureSources + "/ladder/" + f.file);
    EXPECT_NE(text.find("FROZEN: "), std::string::npos) << f.file << " lost its top comment";
    const size_t start = text.find(f.released_start);
    ASSERT_NE(start, std::string::npos) << f.file;
    EXPECT_EQ(Sha256Hex(text.substr(start + 1)), f.sha256)
        << f.file << ": the frozen copy of the ABI 1.3 SDK was edited; restore it";
  }
  const std::string abi = testing::ReadWholeFile(kFixtureSources + "/ladder/plugin_abi.h");
  EXPECT_NE(abi.find("#define LADDER_ABI_MINOR 3u"), std::string::npos);
  EXPECT_EQ(abi.find("scene_support"), std::string::npos);
}

// The fixtures see the frozen SDK and never today's: engine/include is on no compile line of
// theirs (compile_commands.json of this build).
TEST(AbiCompat, TheFixturesAreCompiledAgainstTheFrozenHeadersAlone) {
  std::ifstream in(LADDER_COMPILE_COMMANDS);
  ASSERT_TRUE(in) << LADDER_COMPILE_COMMANDS;
  const Json commands = Json::parse(in);
  int fixtures = 0;
  for (const Json& c : commands) {
    const std::string file = c.value("file", "");
    if (file.rfind(kFixtureSources + "/", 0) != 0) continue;
    ++fixtures;
    std::string line = c.value("command", "");
    for (const Json& argument : c.value("arguments", Json::array())) {
      line += argument.get<std::string>() + " ";
    }
    EXPECT_NE(line.find("-I" + kFixtureSources + " "), std::string::npos) << file << ": " << line;
    EXPECT_EQ(line.find("engine/include"), std::string::npos) << file << ": " << line;
  }
  EXPECT_EQ(fixtures, 3) << "the three fixture sources of " << kFixtureSources;
}

struct Fixture {
  const char* name;
  const char* kind;
};
constexpr Fixture kFixtures[] = {
    {"alg1_v13", "controller"}, {"ideal_spring_v13", "world"}, {"scaffold_v13", "controller"}};

TEST(AbiCompat, CheckShowsAbi13AndThePapersScenesOnly) {
  for (const Fixture& f : kFixtures) {
    SCOPED_TRACE(f.name);
    const CliResult r = Ladder({"plugins", "--check", Library(f.name), "--json"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const Json j = Json::parse(r.out);
    EXPECT_EQ(j["abi"], "1.3");
    // The table ends where 1.3's ends: at exclusive_resources, before 1.4's scene_support.
    EXPECT_EQ(j["struct_size"], LADDER_PLUGIN_MIN_SIZE_V1_3);
    EXPECT_LT(j["struct_size"].get<uint32_t>(), LADDER_PLUGIN_MIN_SIZE_V1_4);
    EXPECT_EQ(j["kind"], f.kind);
    EXPECT_EQ(j["name"], f.name);
    EXPECT_EQ(j["path"], Library(f.name));
    EXPECT_EQ(j["scenes"], (Json{{"paper", true},
                                 {"scene_functions", false},
                                 {"many_robots", false},
                                 {"unequal_robots", false},
                                 {"obstacles", false},
                                 {"requires", Json::array()}}))
        << j["scenes"].dump();
    const CliResult text = Ladder({"plugins", "--check", Library(f.name)});
    ASSERT_EQ(text.exit_code, 0) << text.err;
    EXPECT_NE(text.out.find(Library(f.name) + ": a usable ladder plugin\n"), std::string::npos)
        << text.out;
    EXPECT_NE(text.out.find("  ABI          1.3 (table of " +
                            std::to_string(LADDER_PLUGIN_MIN_SIZE_V1_3) +
                            " bytes; this ladder speaks " + std::to_string(LADDER_ABI_MAJOR) + "." +
                            std::to_string(LADDER_ABI_MINOR) + ")\n"),
              std::string::npos)
        << text.out;
    EXPECT_NE(text.out.find("  scenes       the paper's only (no scene functions of ABI 1.4)\n"),
              std::string::npos)
        << text.out;
  }
}

// On the search path beside today's plugins: listed under their own names, shadowing nothing, and
// with no line of scenes beyond the paper's (today's ideal_spring has one).
TEST(AbiCompat, TheListingShowsThemBesideTodaysPlugins) {
  const CliResult r = Ladder({"plugins", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  int found = 0;
  for (const Json& p : Json::parse(r.out)) {
    EXPECT_EQ(p["shadowed"], Json::array()) << p["name"];
    for (const Fixture& f : kFixtures) {
      if (p["name"] != f.name) continue;
      ++found;
      EXPECT_EQ(p["kind"], f.kind);
      EXPECT_EQ(p["path"], Library(f.name));
      EXPECT_EQ(p["scenes"]["paper"], true);
      EXPECT_EQ(p["scenes"]["scene_functions"], false);
    }
    if (p["name"] == "alg1" || p["name"] == "ideal_spring") {
      EXPECT_EQ(fs::path(p["path"].get<std::string>()).parent_path().filename(), "plugins")
          << p["path"];
    }
  }
  EXPECT_EQ(found, 3);
  const CliResult text = Ladder({"plugins"});
  ASSERT_EQ(text.exit_code, 0) << text.err;
  std::istringstream lines(text.out);
  std::vector<std::string> all;
  for (std::string line; std::getline(lines, line);) all.push_back(line);
  auto scenes_line_after = [&](const std::string& kind, const std::string& name) -> std::string {
    for (size_t i = 0; i + 1 < all.size(); ++i) {
      if (all[i].rfind(kind, 0) == 0 && all[i].find(" " + name + " ") != std::string::npos &&
          all[i + 1].rfind("    scenes:", 0) == 0) {
        return all[i + 1];
      }
    }
    return "";
  };
  EXPECT_EQ(scenes_line_after("controller", "alg1_v13"), "") << text.out;
  EXPECT_EQ(scenes_line_after("world", "ideal_spring_v13"), "") << text.out;
  EXPECT_EQ(scenes_line_after("controller", "scaffold_v13"), "") << text.out;
  EXPECT_NE(scenes_line_after("world", "ideal_spring"), "") << text.out;
  EXPECT_NE(text.out.find("alg1_v13"), std::string::npos) << text.out;
}

// ---- the paper's runs, bit for bit -------------------------------------------------------------

// Single runs (--json): every metric, the final errors included, of the 1.3 pair and of today's.
TEST(AbiCompat, PaperRunsGiveTodaysMetricsBitForBit) {
  const char* kNumbers[] = {"steps",         "max_sigma",     "mean_sigma",    "path_length_a",
                            "path_length_b", "final_error_a", "final_error_b", "L",
                            "alpha_deg",     "beta_deg",      "optimal_time",  "ratio"};
  const std::string solver = "[solver]\nplugin = \"chen_optimal\"\n[instance]\nL = 200\n";
  const std::string v13 =
      WriteConfig("v13.toml", PaperConfig("ideal_spring_v13", "alg1_v13", solver));
  const std::string today = WriteConfig("today.toml", PaperConfig("ideal_spring", "alg1", solver));
  int runs = 0, reached = 0;
  for (const char* L : {"200", "400"}) {
    for (const char* alpha : {"1", "45", "90"}) {
      for (const char* s : {"0.5", "3"}) {
        SCOPED_TRACE(std::string("L = ") + L + ", alpha_deg = " + alpha + ", s = " + s);
        const std::vector<std::string> sets = {"--set", std::string("instance.L=") + L,
                                               "--set", std::string("instance.alpha_deg=") + alpha,
                                               "--set", std::string("controller.s=") + s,
                                               "--json"};
        std::vector<std::string> a = {"run", v13}, b = {"run", today};
        a.insert(a.end(), sets.begin(), sets.end());
        b.insert(b.end(), sets.begin(), sets.end());
        const CliResult old_run = Ladder(a), new_run = Ladder(b);
        ASSERT_EQ(old_run.exit_code, 0) << old_run.err;
        ASSERT_EQ(new_run.exit_code, 0) << new_run.err;
        const Json o = Json::parse(old_run.out), n = Json::parse(new_run.out);
        EXPECT_EQ(o["controller"], "alg1_v13");
        EXPECT_EQ(o["world"], "ideal_spring_v13");
        EXPECT_EQ(n["controller"], "alg1");
        EXPECT_EQ(n["world"], "ideal_spring");
        for (const char* key : {"status", "reached", "error", "solver_status"}) {
          EXPECT_EQ(o[key], n[key]) << key;
        }
        for (const char* key : kNumbers) {
          ASSERT_TRUE(o[key].is_number()) << key << ": " << o[key];
          ASSERT_TRUE(n[key].is_number()) << key << ": " << n[key];
          EXPECT_EQ(Bits(o[key].get<double>()), Bits(n[key].get<double>()))
              << key << ": 1.3 " << Exact(o[key].get<double>()) << ", today "
              << Exact(n[key].get<double>());
        }
        ++runs;
        reached += o["status"] == "reached" ? 1 : 0;
      }
    }
  }
  EXPECT_EQ(runs, 12);
  EXPECT_GT(reached, 0) << "no run arrived, so the comparison says little";
}

// A sweep into a results DB: every stored row and every recorded trajectory sample, bit for bit.
TEST(AbiCompat, PaperSweepStoresTodaysRowsAndTrajectoriesBitForBit) {
  const std::string sweep =
      "[solver]\nplugin = \"chen_optimal\"\n[instance]\nL = 200\n[run]\nrecord = \"all\"\n"
      "[sweep]\n\"instance.L\" = [200, 400, 600]\n\"instance.alpha_deg\" = [1, 20, 45, 70, 90]\n";
  const std::string db_v13 = testing::FreshDbPath(Dir().string(), "v13.db");
  const std::string db_today = testing::FreshDbPath(Dir().string(), "today.db");
  CliResult r = Ladder(
      {"run", WriteConfig("sweep-v13.toml", PaperConfig("ideal_spring_v13", "alg1_v13", sweep)),
       "--db", db_v13, "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = Ladder({"run", WriteConfig("sweep-today.toml", PaperConfig("ideal_spring", "alg1", sweep)),
              "--db", db_today, "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;

  const std::string runs =
      "SELECT point_index, point_key, solver, L, alpha_deg, beta_deg, status, steps, reached, "
      "optimal_time, ratio, max_sigma, mean_sigma, path_length_a, path_length_b, error FROM runs "
      "ORDER BY point_index";
  const std::vector<std::string> old_rows = ExactRows(db_v13, runs);
  ASSERT_EQ(old_rows.size(), 15u);
  EXPECT_EQ(old_rows, ExactRows(db_today, runs));
  EXPECT_EQ(ExactRows(db_v13, "SELECT DISTINCT controller, world FROM runs"),
            (std::vector<std::string>{"alg1_v13|ideal_spring_v13"}));
  EXPECT_EQ(ExactRows(db_today, "SELECT DISTINCT controller, world FROM runs"),
            (std::vector<std::string>{"alg1|ideal_spring"}));
  EXPECT_EQ(ExactRows(db_v13, "SELECT count(*) FROM runs WHERE status = 'error'"),
            (std::vector<std::string>{"0"}));
  EXPECT_NE(ExactRows(db_v13, "SELECT count(*) FROM runs WHERE status = 'reached'"),
            (std::vector<std::string>{"0"}));
  // The plugins table records what ran: the 1.3 libraries from their own folder.
  EXPECT_EQ(ExactRows(db_v13,
                      "SELECT kind, name, path FROM plugins WHERE name LIKE '%_v13' ORDER BY kind"),
            (std::vector<std::string>{"controller|alg1_v13|" + Library("alg1_v13"),
                                      "world|ideal_spring_v13|" + Library("ideal_spring_v13")}));

  const std::string samples =
      "SELECT r.point_index, t.t, t.ax, t.ay, t.bx, t.by, t.eax, t.eay, t.ebx, t.eby, t.sigma_a, "
      "t.sigma_b FROM trajectories t JOIN runs r ON r.id = t.run_id ORDER BY r.point_index, t.t";
  const std::vector<std::string> old_samples = ExactRows(db_v13, samples);
  const std::vector<std::string> new_samples = ExactRows(db_today, samples);
  EXPECT_GT(old_samples.size(), 15u * 100u);
  ASSERT_EQ(old_samples.size(), new_samples.size());
  for (size_t i = 0; i < old_samples.size(); ++i) {
    ASSERT_EQ(old_samples[i], new_samples[i]) << "trajectory sample " << i << " differs first";
  }
}

// The controller `ladder new-plugin` scaffolded at ABI 1.3 runs the config it came with (today's
// ideal_spring) and, alone, on the 1.3 world.
TEST(AbiCompat, TheScaffoldedControllerRunsThePapersInstances) {
  // The config new-plugin wrote beside it (the scaffold's @WORLD@ and @SOLVER@ filled in).
  const std::string scaffold_config =
      "name = \"scaffold_v13\"\n\n[world]\nplugin = \"ideal_spring\"\n\n[controller]\n"
      "plugin = \"scaffold_v13\"\n\n[solver]\nplugin = \"chen_optimal\"\n\n[instance]\nL = 400.0\n"
      "alpha_deg = 45.0\n\n[run]\nmax_steps = 5000\n\n[sweep]\n"
      "\"instance.alpha_deg\" = { from = 10, to = 90, step = 10 }\n";
  const std::string db = testing::FreshDbPath(Dir().string(), "scaffold.db");
  CliResult r =
      Ladder({"run", WriteConfig("scaffold_v13.toml", scaffold_config), "--db", db, "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<std::string> rows =
      ExactRows(db,
                "SELECT controller, status IN ('reached', 'timeout'), error IS NULL, steps > 0 "
                "FROM runs ORDER BY point_index");
  EXPECT_EQ(rows, std::vector<std::string>(9, "scaffold_v13|1|1|1"));

  r = Ladder(
      {"run",
       WriteConfig("scaffold-v13-world.toml",
                   PaperConfig("ideal_spring_v13", "scaffold_v13",
                               "[instance]\nL = 400\nalpha_deg = 45\n[run]\nmax_steps = 5000\n")),
       "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json j = Json::parse(r.out);
  EXPECT_TRUE(j["status"] == "reached" || j["status"] == "timeout") << j["status"];
  EXPECT_EQ(j["error"], nullptr);
  EXPECT_GT(j["steps"].get<int64_t>(), 0);
}

// ---- scenes ------------------------------------------------------------------------------------

const char* kTriangle =
    "[scene]\npayload = [[0, 0], [100, 0], [50, 80]]\nstart = [0, 0, 0]\ngoal = [400, 0, 30]\n";
const char* kUnequalPair =
    "[scene]\npayload = [[-50, 0], [50, 0]]\nstart = [0, 0, 0]\ngoal = [300, 0, 0]\n"
    "max_speeds = [1, 0.5]\n";
const char* kPaperWithObstacle =
    "[instance]\nL = 400\nalpha_deg = 45\n[scene]\nobstacles = [[[500, 500], [600, 500], [550, "
    "600]]]\n";

// `config` is refused, as a single run and as a run into a results DB, with exit code 2 and one
// line saying that `role` handles only the paper's scene and what this scene has.
void ExpectRefused(const std::string& file, const std::string& config, const std::string& role,
                   const std::string& scene_has) {
  SCOPED_TRACE(file + ": " + role);
  const std::string path = WriteConfig(file, config);
  const std::string db = testing::FreshDbPath(Dir().string(), file + ".db");
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"run", path, "--json"},
        std::vector<std::string>{"run", path, "--db", db, "--quiet"}}) {
    const CliResult r = Ladder(args);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(r.err.rfind("ladder: error: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(role +
                         " handles only the paper's scene (two equal robots, a segment, the "
                         "empty plane: it has no scene functions of plugin ABI 1.4), but "
                         "this scene has " +
                         scene_has + "; choose a "),
              std::string::npos)
        << r.err;
  }
  // Refused before anything ran: no run was stored.
  if (fs::exists(db)) {
    EXPECT_EQ(ExactRows(db, "SELECT count(*) FROM runs"), (std::vector<std::string>{"0"}));
  }
}

TEST(AbiCompat, AControllerOfAbi13IsRefusedInAScene) {
  ExpectRefused("triangle-alg1.toml", PaperConfig("ideal_spring", "alg1_v13", kTriangle),
                "controller 'alg1_v13'", "more than two robots");
  ExpectRefused("triangle-scaffold.toml", PaperConfig("ideal_spring", "scaffold_v13", kTriangle),
                "controller 'scaffold_v13'", "more than two robots");
  ExpectRefused("unequal-alg1.toml", PaperConfig("ideal_spring", "alg1_v13", kUnequalPair),
                "controller 'alg1_v13'", "robots of different capabilities");
  ExpectRefused("obstacle-alg1.toml", PaperConfig("ideal_spring", "alg1_v13", kPaperWithObstacle),
                "controller 'alg1_v13'", "obstacles or workspace bounds");
}

TEST(AbiCompat, AWorldOfAbi13IsRefusedInAScene) {
  ExpectRefused("triangle-world.toml", PaperConfig("ideal_spring_v13", "goal_seeker", kTriangle),
                "world 'ideal_spring_v13'", "more than two robots");
  ExpectRefused("unequal-world.toml", PaperConfig("ideal_spring_v13", "goal_seeker", kUnequalPair),
                "world 'ideal_spring_v13'", "robots of different capabilities");
  ExpectRefused("obstacle-world.toml",
                PaperConfig("ideal_spring_v13", "goal_seeker", kPaperWithObstacle),
                "world 'ideal_spring_v13'", "obstacles or workspace bounds");
}

// A [scene] that needs nothing beyond the paper's (two equal robots, a segment, the empty plane)
// is the paper's problem, which the 1.3 plugins handle: it runs.
TEST(AbiCompat, AScenePosingThePapersProblemRuns) {
  const CliResult r =
      Ladder({"run",
              WriteConfig("paper-scene.toml",
                          PaperConfig("ideal_spring_v13", "alg1_v13",
                                      "[scene]\npayload = [[-50, 0], [50, 0]]\nstart = [0, 0, 0]\n"
                                      "goal = [300, 0, 0]\n")),
              "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json j = Json::parse(r.out);
  EXPECT_EQ(j["status"], "reached") << r.out;
  EXPECT_EQ(j["error"], nullptr);
  EXPECT_EQ(j["controller"], "alg1_v13");
  EXPECT_EQ(j["world"], "ideal_spring_v13");
}

}  // namespace
}  // namespace ladder
