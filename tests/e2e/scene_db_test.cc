// Scenes through the real CLI and the results DB of schema 3 (docs/scenes.md, docs/results-db.md):
// every shipped example scene runs; a scene's rows hold its robots, collision, clearance and scene
// hash, and a recorded run of three robots its every state; and a DB written by ladder before
// schema 3 (tests/e2e/fixtures/results_v2.sql, from the results_v2.toml beside it) stays readable
// by query and report, and is migrated, after a copy is kept, by the next run into it or by
// `ladder migrate`, every stored row unchanged.
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>
#include <csignal>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "cli_runner.h"
#include "sqlite_rows.h"

namespace ladder {
namespace {

namespace fs = std::filesystem;
using testing::CliResult;

const std::string kSource = LADDER_SOURCE_DIR;

CliResult Ladder(const std::vector<std::string>& args) {
  return testing::RunProgram(LADDER_CLI, args, "");
}

std::string Dir(const std::string& name) {
  return testing::ScratchDir(::testing::TempDir(), "ladder-scene-db-" + name);
}

// The configs of the scene library (docs/scenes.md, "The scene library") run goal_seeker, which
// ignores obstacles: their runs end reached or, where the straight way meets a wall, collision,
// and never time out or fail.
TEST(SceneCli, EveryShippedExampleSceneRuns) {
  const std::string dir = Dir("examples");
  const std::vector<std::string> library = {"corridor-corner", "doorway", "two-rooms",
                                            "random-polygons", "maze"};
  int configs = 0;
  int templates = 0;
  for (const auto& entry : fs::directory_iterator(kSource + "/configs/scenes")) {
    if (entry.path().extension() != ".toml") continue;
    const std::string stem = entry.path().stem().string();
    const std::string db = (fs::path(dir) / (stem + ".db")).string();
    const CliResult r = Ladder({"run", entry.path().string(), "--db", db, "--quiet", "--json"});
    ASSERT_EQ(r.exit_code, 0) << entry.path() << ": " << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["error"], 0) << entry.path();
    if (std::find(library.begin(), library.end(), stem) != library.end()) {
      EXPECT_EQ(j["timeout"], 0) << entry.path();
      EXPECT_GT(j["points"].get<int>(), 0) << entry.path();
      EXPECT_EQ(j["reached"].get<int>() + j["collision"].get<int>(), j["points"].get<int>())
          << entry.path() << ": " << r.out;
      // The rows name the template, and hold the scene it made.
      const std::vector<std::string> rows =
          testing::QueryRows(db,
                             "SELECT json_extract(params_json, '$.scene.template') || '|' || "
                             "length(scene_sha256) FROM runs");
      ASSERT_FALSE(rows.empty()) << entry.path();
      for (const std::string& row : rows) EXPECT_EQ(row, stem + "|64") << entry.path();
      ++templates;
    } else {
      EXPECT_GT(j["reached"].get<int>(), 0) << entry.path();
    }
    ++configs;
  }
  EXPECT_EQ(configs, 9);
  EXPECT_EQ(templates, 5);
}

// A template's keys through the real CLI (docs/scenes.md, "The scene library"): set with --set,
// swept by [sweep] and by --sweep, each point its own scene; refused out of range with exit code 2
// and where the value came from.
TEST(SceneCli, ATemplatesKeysAreSetAndSweptLikeAnyKey) {
  const std::string corner = kSource + "/configs/scenes/corridor-corner.toml";
  const CliResult one = Ladder({"run", corner, "--set", "scene.width_a=120", "--json"});
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const nlohmann::json j = nlohmann::json::parse(one.out);
  EXPECT_EQ(j["params"]["scene"]["template"], "corridor-corner");
  EXPECT_EQ(j["params"]["scene"]["width_a"], 120.0);
  EXPECT_EQ(j["params"]["scene"]["length_a"], 0.0);  // derived, and in the params as given
  EXPECT_TRUE(j["status"] == "collision" || j["status"] == "reached") << j["status"];
  EXPECT_EQ(j["robots"].size(), 2u);

  const CliResult bad = Ladder({"run", corner, "--set", "scene.width_a=0"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_EQ(bad.out, "");
  EXPECT_EQ(bad.err.rfind("ladder: error: --set scene.width_a: scene.width_a = 0 is out of range; "
                          "scene template 'corridor-corner' declares width_a (double, default "
                          "100, range [1e-100, 1e+100])",
                          0),
            0u)
      << bad.err;
  const CliResult unknown = Ladder({"run", corner, "--set", "scene.template=hallway"});
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("the templates are: corridor-corner, doorway, two-rooms, "
                             "random-polygons, maze"),
            std::string::npos)
      << unknown.err;

  // [sweep] over scene.width_a: one scene (hash) a point, the key in each row's params_json.
  const std::string dir = Dir("template-sweep");
  const std::string text = testing::ReadWholeFile(corner);
  const std::string config = testing::WriteTextFile(
      dir, "corner.toml", text + "\n[sweep]\n\"scene.width_a\" = [60, 100, 140]\n");
  const std::string db = (fs::path(dir) / "sweep.db").string();
  const CliResult swept = Ladder({"run", config, "--db", db, "--quiet", "--json"});
  ASSERT_EQ(swept.exit_code, 0) << swept.err;
  EXPECT_EQ(nlohmann::json::parse(swept.out)["points"], 3);
  EXPECT_EQ(testing::QueryRows(db,
                               "SELECT json_extract(params_json, '$.scene.width_a'), "
                               "count(DISTINCT scene_sha256) FROM runs GROUP BY 1 ORDER BY 1"),
            (std::vector<std::string>{"60.0|1", "100.0|1", "140.0|1"}));
  EXPECT_EQ(testing::QueryRows(db, "SELECT count(DISTINCT scene_sha256) FROM runs"),
            std::vector<std::string>{"3"});
  // --sweep, and a value out of range refused where its axis is.
  const std::string db2 = (fs::path(dir) / "cli-sweep.db").string();
  const CliResult cli = Ladder(
      {"run", corner, "--db", db2, "--quiet", "--json", "--sweep", "scene.width_a=50:150:25"});
  ASSERT_EQ(cli.exit_code, 0) << cli.err;
  EXPECT_EQ(nlohmann::json::parse(cli.out)["points"], 5);
  const std::string out_of_range =
      testing::WriteTextFile(dir, "bad.toml", text + "\n[sweep]\n\"scene.width_a\" = [100, -1]\n");
  const CliResult refused = Ladder({"run", out_of_range, "--dry-run"});
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find(out_of_range + ":"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("scene.width_a = -1 is out of range; scene template "
                             "'corridor-corner' declares width_a"),
            std::string::npos)
      << refused.err;
}

TEST(SceneCli, OneSceneRunPrintsEveryRobot) {
  const CliResult r = Ladder({"run", kSource + "/configs/scenes/triangle.toml", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "reached");
  ASSERT_EQ(j["robots"].size(), 3u);
  for (const auto& robot : j["robots"]) EXPECT_LE(robot["final_error"].get<double>(), 0.5);
  EXPECT_TRUE(j["clearance"].is_null());  // the empty plane: nothing to meet
  EXPECT_TRUE(j["L"].is_null());          // no paper frame for three robots
  const CliResult text = Ladder({"run", kSource + "/configs/scenes/triangle.toml"});
  EXPECT_NE(text.out.find("scene          3 robots, 0 obstacles\n"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("path_lengths   "), std::string::npos) << text.out;
}

TEST(SceneDb, ARunOfASceneStoresItsRobotsCollisionClearanceAndHash) {
  const std::string dir = Dir("rows");
  const std::string db = (fs::path(dir) / "o.db").string();
  const CliResult r =
      Ladder({"run", kSource + "/configs/scenes/paper-with-obstacle.toml", "--db", db, "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("(1 reached, 0 timeout, 0 error, 1 collision)"), std::string::npos) << r.out;
  EXPECT_EQ(testing::QueryRows(db,
                               "SELECT point_index, status, robot_count, collision_part, "
                               "collision_step = steps, clearance > 0, length(scene_sha256), "
                               "error FROM runs ORDER BY point_index"),
            (std::vector<std::string>{"0|reached|2|NULL|NULL|1|64|NULL",
                                      "1|collision|2|the payload|1|0|64|the payload met obstacle "
                                      "0 at step 148"}));
  // One row per robot, its path length the run's own column.
  EXPECT_EQ(testing::QueryRows(db,
                               "SELECT count(*), sum(m.path_length = CASE m.robot WHEN 0 THEN "
                               "r.path_length_a ELSE r.path_length_b END), count(m.max_sigma), "
                               "count(m.final_error) FROM robot_metrics m JOIN runs r ON r.id = "
                               "m.run_id"),
            std::vector<std::string>{"4|4|4|4"});
  // The two points pose different scenes (the obstacle moved) of one instance, each stored once
  // with its geometry.
  EXPECT_EQ(testing::QueryRows(db, "SELECT count(DISTINCT scene_sha256) FROM runs"),
            std::vector<std::string>{"2"});
  EXPECT_EQ(
      testing::QueryRows(db,
                         "SELECT r.point_index, json_extract(s.scene_json, '$.obstacles[0][0]'), "
                         "json_array_length(s.scene_json, '$.robots'), "
                         "json_extract(s.scene_json, '$.bounds') FROM runs r JOIN scenes s ON "
                         "s.sha256 = r.scene_sha256 ORDER BY 1"),
      (std::vector<std::string>{"0|[150.0,200.0]|2|NULL", "1|[150.0,20.0]|2|NULL"}));
}

TEST(SceneDb, ARecordedRunOfThreeRobotsKeepsEveryState) {
  const std::string dir = Dir("record");
  const std::string db = (fs::path(dir) / "t.db").string();
  const CliResult r = Ladder({"run", kSource + "/configs/scenes/triangle.toml", "--db", db, "-q",
                              "--set", "run.record=\"all\""});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<std::string> steps = testing::QueryRows(db, "SELECT steps FROM runs");
  ASSERT_EQ(steps.size(), 1u);
  const int states = std::stoi(steps[0]) + 1;
  EXPECT_EQ(
      testing::QueryRows(db,
                         "SELECT count(*), count(DISTINCT t), min(robot), max(robot) FROM "
                         "scene_trajectories"),
      std::vector<std::string>{std::to_string(3 * states) + "|" + std::to_string(states) + "|0|2"});
  // Sigma as stored is the largest the row says, robot by robot.
  EXPECT_EQ(testing::QueryRows(db,
                               "SELECT count(*) FROM robot_metrics m WHERE m.max_sigma = (SELECT "
                               "max(sigma) FROM scene_trajectories s WHERE s.robot = m.robot)"),
            std::vector<std::string>{"3"});
  // The paper's two-robot table holds no three-robot run.
  EXPECT_EQ(testing::QueryRows(db, "SELECT count(*) FROM trajectories"),
            std::vector<std::string>{"0"});
}

// An experiment keeps the scene files it read; --resume refuses one whose file has changed, and
// merge refuses shards that read different versions of one.
TEST(SceneDb, AChangedSceneFileIsNotMixedIntoAnExperiment) {
  const fs::path dir = Dir("scene-file");
  fs::create_directories(dir / "rooms");
  const std::string room = testing::ReadWholeFile(kSource + "/configs/scenes/rooms/room.toml");
  testing::WriteTextFile((dir / "rooms").string(), "room.toml", room);
  std::string config = testing::ReadWholeFile(kSource + "/configs/scenes/room.toml");
  config += "[sweep]\n\"scene.robot_radius\" = [4, 6, 8]\n";
  const std::string cfg = testing::WriteTextFile(dir.string(), "room.toml", config);
  const std::string db = (dir / "r.db").string();
  const CliResult first = Ladder({"run", cfg, "--db", db, "-q", "--shard", "0/2"});
  ASSERT_EQ(first.exit_code, 0) << first.err;
  EXPECT_EQ(testing::QueryRows(db, "SELECT experiment_id, path, length(sha256) FROM scene_files"),
            std::vector<std::string>{"1|rooms/room.toml|64"});
  // The DB holds the file's geometry with the runs: the walls are the bounds, the pillar.
  EXPECT_EQ(testing::QueryRows(db,
                               "SELECT DISTINCT json_extract(scene_json, '$.bounds'), "
                               "json_array_length(scene_json, '$.obstacles') FROM scenes"),
            std::vector<std::string>{"[[0.0,0.0],[800.0,600.0]]|1"});
  // The same file: --resume goes on.
  EXPECT_EQ(Ladder({"run", cfg, "--db", db, "-q", "--shard", "0/2", "--resume"}).exit_code, 0);
  // Another text of it: refused, nothing stored.
  testing::WriteTextFile((dir / "rooms").string(), "room.toml", room + "# moved nothing\n");
  const CliResult resumed = Ladder({"run", cfg, "--db", db, "-q", "--shard", "0/2", "--resume"});
  EXPECT_EQ(resumed.exit_code, 2);
  EXPECT_NE(resumed.err.find("--resume: the scene file 'rooms/room.toml' has changed"),
            std::string::npos)
      << resumed.err;
  // A shard run with the changed file does not merge with one run with the first.
  const std::string other = (dir / "r1.db").string();
  ASSERT_EQ(Ladder({"run", cfg, "--db", other, "-q", "--shard", "1/2"}).exit_code, 0);
  const CliResult merged = Ladder({"merge", (dir / "m.db").string(), db, other});
  EXPECT_EQ(merged.exit_code, 2);
  EXPECT_NE(merged.err.find("the scene file 'rooms/room.toml' of '"), std::string::npos)
      << merged.err;
  EXPECT_FALSE(fs::exists(dir / "m.db"));
}

// The fixture, loaded into a DB file as ladder wrote it before schema 3.
std::string VersionTwoDb(const std::string& dir, const std::string& name) {
  std::string db = (fs::path(dir) / name).string();
  fs::remove(db);
  sqlite3* h = nullptr;
  EXPECT_EQ(sqlite3_open(db.c_str(), &h), SQLITE_OK);
  const std::string sql = testing::ReadWholeFile(kSource + "/tests/e2e/fixtures/results_v2.sql");
  EXPECT_EQ(sqlite3_exec(h, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK)
      << sqlite3_errmsg(h);
  sqlite3_close(h);
  return db;
}

const char* kStored =
    "SELECT r.id, r.point_index, r.point_key, r.status, r.steps, r.optimal_time, r.ratio, "
    "r.max_sigma, r.path_length_a, r.path_length_b, r.params_json FROM runs r ORDER BY r.id";
const char* kSamples =
    "SELECT run_id, t, ax, ay, bx, by, eax, eay, ebx, eby, sigma_a, sigma_b FROM trajectories "
    "ORDER BY rowid";

// A DB of schema 3 (made here from one of schema 4 by removing what schema 4 added) is migrated
// keeping every row: its experiments get the new columns (NULL: not recorded) and their views,
// with the swept keys read off their point keys.
TEST(SceneDb, ADbOfSchemaThreeIsMigratedWithAViewPerExperiment) {
  const std::string dir = Dir("schema-3");
  const std::string config = testing::WriteTextFile(
      dir, "three.toml",
      "name = \"three\"\n[world]\nplugin = \"ideal_spring\"\n[controller]\nplugin = \"alg2\"\n"
      "[instance]\nL = 200\nalpha_deg = 10\n[sweep]\n\"instance.alpha_deg\" = [10, 20]\n"
      "controller = [{ plugin = \"alg1\" }, { plugin = \"alg2\", c = 0.5 }]\n");
  const std::string db = (fs::path(dir) / "three.db").string();
  fs::remove(db);
  ASSERT_EQ(Ladder({"run", config, "--db", db, "-q"}).exit_code, 0);
  sqlite3* h = nullptr;
  ASSERT_EQ(sqlite3_open(db.c_str(), &h), SQLITE_OK);
  char* error = nullptr;
  ASSERT_EQ(sqlite3_exec(h,
                         "DROP VIEW experiment_1; ALTER TABLE runs DROP COLUMN solver_status; "
                         "ALTER TABLE experiments DROP COLUMN sweeps; "
                         "ALTER TABLE experiments DROP COLUMN tag; "
                         "ALTER TABLE experiments DROP COLUMN note; "
                         "ALTER TABLE experiments DROP COLUMN finished_at; "
                         "ALTER TABLE experiments DROP COLUMN elapsed_s; "
                         "ALTER TABLE experiments DROP COLUMN git_commit; "
                         "ALTER TABLE experiments DROP COLUMN git_dirty; "
                         "UPDATE meta SET value = '3' WHERE key = 'schema_version';",
                         nullptr, nullptr, &error),
            SQLITE_OK)
      << (error ? error : "");
  sqlite3_close(h);
  const std::vector<std::string> before = testing::QueryRows(db, kStored);
  ASSERT_EQ(before.size(), 4u);
  const CliResult m = Ladder({"migrate", db});
  ASSERT_EQ(m.exit_code, 0) << m.err;
  EXPECT_EQ(m.out, "migrated " + db + " from schema version 3 to 4; its copy as it was is " + db +
                       ".schema-3.bak\n");
  EXPECT_EQ(testing::QueryRows(db, kStored), before);
  EXPECT_EQ(testing::QueryRows(db,
                               "SELECT sweeps, tag IS NULL, finished_at IS NULL, git_commit "
                               "IS NULL FROM experiments"),
            std::vector<std::string>{"[]|1|1|1"});
  EXPECT_EQ(testing::QueryRows(db, "SELECT count(*) FROM runs WHERE solver_status IS NULL"),
            std::vector<std::string>{"4"});
  EXPECT_EQ(testing::QueryRows(db,
                               "SELECT json_extract(\"controller\", '$.plugin'), "
                               "\"instance.alpha_deg\", steps FROM experiment_1 ORDER BY "
                               "point_index"),
            testing::QueryRows(db,
                               "SELECT json_extract(params_json, '$.controller.plugin'), "
                               "json_extract(params_json, '$.instance.alpha_deg'), steps FROM "
                               "runs ORDER BY point_index"));
}

TEST(SceneDb, ADbOfSchemaTwoIsReadAsItIs) {
  const std::string dir = Dir("read");
  const std::string db = VersionTwoDb(dir, "old.db");
  const CliResult q = Ladder({"query", db, "SELECT count(*) FROM runs", "--format", "csv"});
  EXPECT_EQ(q.exit_code, 0) << q.err;
  EXPECT_EQ(q.out, "count(*)\n3\n");
  const CliResult report = Ladder({"report", db, "-o", (fs::path(dir) / "report").string()});
  EXPECT_EQ(report.exit_code, 0) << report.err;
  EXPECT_TRUE(fs::exists(fs::path(dir) / "report" / "index.html"));
  EXPECT_EQ(testing::QueryRows(db, "SELECT value FROM meta WHERE key = 'schema_version'"),
            std::vector<std::string>{"2"});
  EXPECT_FALSE(fs::exists(db + ".schema-2.bak"));
}

TEST(SceneDb, WritingToADbOfSchemaTwoMigratesItAfterACopy) {
  const std::string dir = Dir("write");
  const std::string db = VersionTwoDb(dir, "old.db");
  const std::vector<std::string> before = testing::QueryRows(db, kStored);
  const std::vector<std::string> samples = testing::QueryRows(db, kSamples);
  ASSERT_EQ(before.size(), 3u);
  const CliResult r =
      Ladder({"run", kSource + "/tests/e2e/fixtures/results_v2.toml", "--db", db, "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "ladder: warning: the results DB '" + db +
                       "' had schema version 2 and was migrated to 4 (docs/results-db.md); its "
                       "copy as it was is '" +
                       db + ".schema-2.bak', which older versions of ladder can still write to\n");
  EXPECT_EQ(testing::QueryRows(db, "SELECT value FROM meta WHERE key = 'schema_version'"),
            std::vector<std::string>{"4"});
  std::vector<std::string> after = testing::QueryRows(db, kStored);
  ASSERT_EQ(after.size(), 6u);
  after.resize(3);
  EXPECT_EQ(after, before);
  EXPECT_EQ(testing::QueryRows(db, kSamples).size(), 2 * samples.size());
  // The old runs: two robots, their path lengths; sigma and errors per robot were not recorded.
  EXPECT_EQ(testing::QueryRows(db,
                               "SELECT r.experiment_id, count(*), sum(r.robot_count = 2), "
                               "count(m.max_sigma), count(r.scene_sha256) FROM runs r JOIN "
                               "robot_metrics m ON m.run_id = r.id GROUP BY 1 ORDER BY 1"),
            (std::vector<std::string>{"1|6|6|0|0", "2|6|6|6|6"}));
  // The copy is the DB as it was: schema 2, its rows.
  const std::string copy = db + ".schema-2.bak";
  EXPECT_EQ(testing::QueryRows(copy, "SELECT value FROM meta WHERE key = 'schema_version'"),
            std::vector<std::string>{"2"});
  EXPECT_EQ(testing::QueryRows(copy, kStored), before);
  EXPECT_EQ(testing::QueryRows(db, "PRAGMA integrity_check"), std::vector<std::string>{"ok"});
}

TEST(SceneDb, LadderMigrateMigratesOnceAndKeepsEachCopy) {
  const std::string dir = Dir("migrate");
  const std::string db = VersionTwoDb(dir, "old.db");
  const std::vector<std::string> before = testing::QueryRows(db, kStored);
  const CliResult first = Ladder({"migrate", db, "--json"});
  ASSERT_EQ(first.exit_code, 0) << first.err;
  const nlohmann::json j = nlohmann::json::parse(first.out);
  EXPECT_EQ(j["from"], 2);
  EXPECT_EQ(j["to"], 4);
  EXPECT_EQ(j["migrated"], true);
  EXPECT_EQ(j["backup"], db + ".schema-2.bak");
  EXPECT_EQ(testing::QueryRows(db, kStored), before);
  const CliResult again = Ladder({"migrate", db});
  EXPECT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(again.out, db + " has schema version 4 already; nothing to do\n");
  // A second old DB at the same path keeps the first copy and makes its own.
  VersionTwoDb(dir, "old.db");
  const CliResult third = Ladder({"migrate", db});
  EXPECT_EQ(third.exit_code, 0) << third.err;
  EXPECT_EQ(third.out, "migrated " + db + " from schema version 2 to 4; its copy as it was is " +
                           db + ".schema-2.1.bak\n");
  EXPECT_TRUE(fs::exists(db + ".schema-2.bak"));
  // What is not a results DB is refused, and nothing is created.
  const CliResult missing = Ladder({"migrate", (fs::path(dir) / "none.db").string()});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("does not exist"), std::string::npos) << missing.err;
  EXPECT_FALSE(fs::exists(fs::path(dir) / "none.db"));
}

// `ladder migrate DB` killed with SIGKILL `delay` after it started (or ended before it).
void MigrateKilledAfter(const std::string& db, std::chrono::milliseconds delay) {
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    if (!freopen("/dev/null", "w", stdout) || !freopen("/dev/null", "w", stderr)) _exit(99);
    execl(LADDER_CLI, LADDER_CLI, "migrate", db.c_str(), static_cast<char*>(nullptr));
    _exit(98);
  }
  std::this_thread::sleep_for(delay);
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
}

// Killed at any moment, a migration leaves the DB whole (of schema 2 as it was, or 3 with every
// row), and a copy named .bak only when the copy is whole; the next migration completes.
TEST(SceneDb, AMigrationKilledAtAnyMomentLosesNothingAndLeavesNoPartialCopy) {
  const std::string dir = Dir("kill");
  const std::string source = VersionTwoDb(dir, "big.db");
  {
    // About 20 MB of samples, so that copying takes long enough to be interrupted.
    sqlite3* h = nullptr;
    ASSERT_EQ(sqlite3_open(source.c_str(), &h), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(h,
                           "INSERT INTO trajectories (run_id, t, ax, ay, bx, by, eax, eay, ebx, "
                           "eby, sigma_a, sigma_b) WITH RECURSIVE c(i) AS (SELECT 1 UNION ALL "
                           "SELECT i + 1 FROM c WHERE i < 200000) SELECT 1, i + 0.5, i * 0.25, "
                           "i * 0.5, i * 0.75, i, i * 1.25, i * 1.5, i * 1.75, i * 2.0, 0.1, "
                           "0.2 FROM c",
                           nullptr, nullptr, nullptr),
              SQLITE_OK)
        << sqlite3_errmsg(h);
    sqlite3_close(h);
  }
  // The schema version, the samples, and every stored run.
  const std::string kState =
      "SELECT (SELECT value FROM meta WHERE key = 'schema_version') AS version, count(*), "
      "sum(t), sum(ax), (SELECT group_concat(id || point_key || status || steps || max_sigma || "
      "params_json) FROM runs) AS runs FROM trajectories";
  // Read as a user reads it: through ladder query, which also opens a DB a killed writer left
  // with its write-ahead log or journal.
  const auto state = [&](const std::string& db) {
    const CliResult r = Ladder({"query", db, kState, "--format", "json"});
    EXPECT_EQ(r.exit_code, 0) << db << ": " << r.err;
    nlohmann::json j = r.exit_code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json::array();
    return j.empty() ? nlohmann::json() : j[0];
  };
  const nlohmann::json before = state(source);
  ASSERT_EQ(before["version"], "2");
  const auto same_rows = [&](nlohmann::json j) {
    j.erase("version");
    nlohmann::json b = before;
    b.erase("version");
    return j == b;
  };
  int copies_seen = 0, migrated_seen = 0, partial_seen = 0, journal_seen = 0;
  for (const int ms : {0, 10, 30, 60, 100, 150, 3000}) {
    const std::string db = (fs::path(dir) / ("kill-" + std::to_string(ms) + ".db")).string();
    fs::copy_file(source, db, fs::copy_options::overwrite_existing);
    MigrateKilledAfter(db, std::chrono::milliseconds(ms));
    partial_seen += fs::exists(db + ".schema-2.bak.partial");
    journal_seen += fs::exists(db + "-journal") || fs::exists(db + "-wal");
    const nlohmann::json after = state(db);
    EXPECT_TRUE(after["version"] == "2" || after["version"] == "4") << ms << ": " << after;
    EXPECT_TRUE(same_rows(after)) << ms << ": " << after;
    const std::string copy = db + ".schema-2.bak";
    const bool migrated = after["version"] == "4";
    migrated_seen += migrated;
    // Migrated only after a whole copy was kept, and a copy named .bak is whole.
    EXPECT_TRUE(!migrated || fs::exists(copy)) << ms;
    if (fs::exists(copy)) {
      ++copies_seen;
      EXPECT_EQ(state(copy), before) << ms;
    }
    // The next migration completes and keeps a whole copy; no partial one is left.
    const CliResult again = Ladder({"migrate", db});
    ASSERT_EQ(again.exit_code, 0) << again.err;
    const nlohmann::json now = state(db);
    EXPECT_EQ(now["version"], "4") << ms;
    EXPECT_TRUE(same_rows(now)) << ms;
    EXPECT_EQ(state(copy), before) << ms;
    EXPECT_FALSE(fs::exists(copy + ".partial")) << ms;
    EXPECT_FALSE(fs::exists(copy + ".partial-journal")) << ms;
    EXPECT_EQ(Ladder({"query", db, "PRAGMA integrity_check", "--format", "csv"}).out,
              "integrity_check\nok\n")
        << ms;
  }
  // The last kill comes after the migration ended: at least that one left a whole copy.
  EXPECT_GE(copies_seen, 1);
  EXPECT_GE(migrated_seen, 1);
  // Kills before, during and after the copy (how many of each depends on the machine's speed).
  std::printf(
      "of 7 killed migrations, %d left a partial copy, %d a journal or log to recover, %d a whole "
      "copy, and %d had migrated\n",
      partial_seen, journal_seen, copies_seen, migrated_seen);
}

TEST(SceneDb, MergeCarriesARunOfSchemaTwoAsMigrationWould) {
  const std::string dir = Dir("merge");
  const std::string db = VersionTwoDb(dir, "old.db");
  const std::string out = (fs::path(dir) / "merged.db").string();
  const CliResult r = Ladder({"merge", out, db});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(testing::QueryRows(out,
                               "SELECT count(*), sum(r.robot_count = 2), sum(m.path_length = CASE "
                               "m.robot WHEN 0 THEN r.path_length_a ELSE r.path_length_b END) FROM "
                               "runs r JOIN robot_metrics m ON m.run_id = r.id"),
            std::vector<std::string>{"6|6|6"});
  EXPECT_EQ(testing::QueryRows(out, "SELECT count(*) FROM trajectories"),
            testing::QueryRows(db, "SELECT count(*) FROM trajectories"));
}

}  // namespace
}  // namespace ladder
