// Sweeps run by the real CLI into a results DB: one row per point, the same rows for any number
// of threads, provenance, experiments appended, and bad DB paths refused without damage.
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_runner.h"
#include "sqlite_rows.h"

namespace ladder {
namespace {

namespace fs = std::filesystem;
using testing::CliResult;

CliResult Ladder(const std::vector<std::string>& args) {
  return testing::RunProgram(LADDER_CLI, args);
}

fs::path Dir() {
  return testing::ScratchDir(::testing::TempDir(), "ladder-sweep-db");
}

const char* kSweep = R"(name = "small"
[world]
plugin = "ideal_spring"
[controller]
plugin = "alg2"
[solver]
plugin = "chen_optimal"
[instance]
alpha_deg = 1
[sweep]
"instance.L" = [200, 400]
"instance.alpha_deg" = { from = 1, to = 41, step = 10 }
controller = [{ plugin = "alg1", s = 3 }, { plugin = "alg2", c = 0.5 }]
)";

std::string WriteFile(const std::string& name, const std::string& text) {
  return testing::WriteTextFile(Dir().string(), name, text);
}

// Rows of a query as text, one string per row.
std::vector<std::string> Query(const std::string& db, const std::string& sql) {
  return testing::QueryRows(db, sql);
}

const char* kRowColumns =
    "point_key, controller, world, solver, L, alpha_deg, beta_deg, params_json, status, steps, "
    "reached, optimal_time, ratio, max_sigma, mean_sigma, path_length_a, path_length_b, error";

TEST(SweepDb, OneRowPerPointWithTheSameNumbersForOneAndTwoThreads) {
  const std::string config = WriteFile("small.toml", kSweep);
  const std::string db1 = (Dir() / "one.db").string(), db2 = (Dir() / "two.db").string();
  fs::remove(db1);
  fs::remove(db2);
  const CliResult a = Ladder({"run", config, "--db", db1, "--threads", "1", "--json"});
  const CliResult b = Ladder({"run", config, "--db", db2, "--threads", "2", "--json"});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_EQ(nlohmann::json::parse(a.out)["points"], 20);
  // In point order: rows are written as their points finish, so their ids may differ.
  const std::string select =
      std::string("SELECT ") + kRowColumns + " FROM runs ORDER BY point_index";
  const std::vector<std::string> rows1 = Query(db1, select), rows2 = Query(db2, select);
  ASSERT_EQ(rows1.size(), 20u);
  EXPECT_EQ(rows1, rows2);
  EXPECT_EQ(Query(db1, "SELECT count(DISTINCT point_key), sum(reached) FROM runs")[0], "20|20");
  // Every run has its reference time and ratio = steps / optimal_time >= 1.
  EXPECT_EQ(Query(db1, "SELECT count(*) FROM runs WHERE optimal_time IS NULL OR ratio < 1")[0],
            "0");
  EXPECT_EQ(
      Query(db1, "SELECT count(*) FROM runs WHERE abs(ratio - steps / optimal_time) > 1e-9").at(0),
      "0");
}

TEST(SweepDb, ExperimentsCarryProvenanceAndAreAppendedNeverOverwritten) {
  const std::string config = WriteFile("small.toml", kSweep);
  const std::string db = (Dir() / "append.db").string();
  fs::remove(db);
  ASSERT_EQ(Ladder({"run", config, "--db", db, "--quiet"}).exit_code, 0);
  ASSERT_EQ(Ladder({"run", config, "--db", db, "--set", "world.k=5"}).exit_code, 0);
  const std::vector<std::string> e =
      Query(db,
            "SELECT id, name, status, length(config_sha256), engine_version != '', threads >= 1, "
            "config = '" +
                std::string(kSweep) + "' FROM experiments ORDER BY id");
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e[0], "1|small|done|64|1|1|1");
  EXPECT_EQ(e[1], "2|small|done|64|1|1|1");
  EXPECT_NE(Query(db, "SELECT config_sha256 FROM experiments WHERE id = 1")[0],
            Query(db, "SELECT config_sha256 FROM experiments WHERE id = 2")[0]);
  EXPECT_EQ(Query(db, "SELECT count(*) FROM runs GROUP BY experiment_id"),
            (std::vector<std::string>{"20", "20"}));
  EXPECT_EQ(Query(db,
                  "SELECT group_concat(name, ',') FROM (SELECT name FROM plugins WHERE "
                  "experiment_id = 1 ORDER BY name)")[0],
            "alg1,alg2,chen_optimal,ideal_spring");
  EXPECT_EQ(Query(db, "SELECT count(*) FROM plugins WHERE length(sha256) != 64")[0], "0");
}

// --sweep gives the rows the same axes give in [sweep], bit for bit; the experiment stores its
// --sweep arguments, --tag and --note, when it finished and how long it ran, and the engine's
// commit; its view has every swept key as a column beside each run's outcome.
TEST(SweepDb, CommandLineSweepsStoreTheRowsOfTheSameAxesInTheFileAndAView) {
  const char* base = R"(name = "small"
[world]
plugin = "ideal_spring"
[controller]
plugin = "alg2"
[solver]
plugin = "chen_optimal"
[instance]
alpha_deg = 1
)";
  const std::string file = WriteFile("small.toml", kSweep);
  const std::string plain = WriteFile("plain.toml", base);
  const std::string db_file = (Dir() / "in-file.db").string();
  const std::string db_cli = (Dir() / "on-command-line.db").string();
  fs::remove(db_file);
  fs::remove(db_cli);
  ASSERT_EQ(Ladder({"run", file, "--db", db_file, "--quiet"}).exit_code, 0);
  const CliResult r =
      Ladder({"run", plain, "--db", db_cli, "--quiet", "--sweep", "instance.L=200,400", "--sweep",
              "instance.alpha_deg=1:41:10", "--sweep",
              "controller={ plugin = \"alg1\", s = 3 },{ plugin = \"alg2\", c = 0.5 }", "--tag",
              "pilot", "--note", "first look at ALG1 against ALG2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string rows =
      std::string("SELECT point_index, ") + kRowColumns + " FROM runs ORDER BY point_index";
  EXPECT_EQ(Query(db_cli, rows), Query(db_file, rows));
  EXPECT_EQ(Query(db_cli, "SELECT count(*) FROM runs"), std::vector<std::string>{"20"});
  const std::vector<std::string> e =
      Query(db_cli,
            "SELECT sweeps, tag, note, status, finished_at >= created_at, elapsed_s > 0, "
            "length(git_commit), git_dirty IN (0, 1) FROM experiments");
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0],
            "[\"instance.L=200,400\",\"instance.alpha_deg=1:41:10\",\"controller={ plugin = "
            "\\\"alg1\\\", s = 3 },{ plugin = \\\"alg2\\\", c = 0.5 }\"]|pilot|first look at ALG1 "
            "against ALG2|done|1|1|40|1");
  // Without --sweep, --tag and --note: the columns say so.
  EXPECT_EQ(Query(db_file, "SELECT sweeps, tag IS NULL, note IS NULL FROM experiments"),
            std::vector<std::string>{"[]|1|1"});
  // The view: a row per run, the swept keys as columns, the outcome beside them.
  EXPECT_EQ(Query(db_cli,
                  "SELECT \"instance.L\", \"instance.alpha_deg\", json_extract(controller_1, "
                  "'$.plugin'), status, solver_status, final_error <= 0.5, wall_s >= 0 FROM "
                  "(SELECT *, \"controller\" AS controller_1 FROM experiment_1) ORDER BY "
                  "point_index LIMIT 2"),
            (std::vector<std::string>{"200.0|1.0|alg1|reached|theorem2|1|1",
                                      "200.0|11.0|alg1|reached|theorem2|1|1"}));
  EXPECT_EQ(Query(db_cli, "SELECT count(*) FROM experiment_1"), std::vector<std::string>{"20"});
  // No two columns share a name: the swept controller table is the column `controller`.
  EXPECT_EQ(Query(db_cli,
                  "SELECT count(*) = count(DISTINCT name), sum(name = 'controller'), "
                  "sum(instr(name, ':') > 0) FROM pragma_table_info('experiment_1')"),
            std::vector<std::string>{"1|1|0"});
  EXPECT_EQ(Query(db_cli, "SELECT DISTINCT json_valid(controller) FROM experiment_1"),
            std::vector<std::string>{"1"});
  // The file's view is the same (but for the wall times).
  const std::string view =
      "SELECT run_id, point_index, point_key, \"controller\", \"instance.L\", "
      "\"instance.alpha_deg\", status, steps, ratio, solver_status, final_error, final_error_a, "
      "final_error_b, max_sigma FROM experiment_1 ORDER BY point_index";
  EXPECT_EQ(Query(db_cli, view), Query(db_file, view));
  // --resume needs the same --sweep arguments (they are the experiment's inputs).
  const CliResult other =
      Ladder({"run", plain, "--db", db_cli, "--resume", "--sweep", "instance.L=200,400,600"});
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_NE(other.err.find("--resume: the config and its --set overrides differ"),
            std::string::npos)
      << other.err;
  // --tag on a run that stores nothing is refused.
  const CliResult single = Ladder({"run", plain, "--tag", "x"});
  EXPECT_EQ(single.exit_code, 2);
  EXPECT_NE(single.err.find("--tag labels a sweep's experiment in a results DB"), std::string::npos)
      << single.err;
}

TEST(SweepDb, BadDbPathsAreRefusedAndExistingFilesAreLeftAlone) {
  const std::string config = WriteFile("small.toml", kSweep);
  CliResult r = Ladder({"run", config, "--db", (Dir() / "no/such/folder/x.db").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("does not exist"), std::string::npos) << r.err;
  const std::string junk = WriteFile("junk.db", "this is not a database, but it is mine\n");
  r = Ladder({"run", config, "--db", junk});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("cannot be used as a results DB"), std::string::npos) << r.err;
  EXPECT_EQ(testing::ReadWholeFile(junk), "this is not a database, but it is mine\n");
  // A DB written by a newer ladder is refused and not touched.
  const std::string newer = (Dir() / "newer.db").string();
  fs::remove(newer);
  sqlite3* h = nullptr;
  sqlite3_open(newer.c_str(), &h);
  sqlite3_exec(h,
               "CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);"
               "INSERT INTO meta VALUES ('schema_version', '99');",
               nullptr, nullptr, nullptr);
  sqlite3_close(h);
  r = Ladder({"run", config, "--db", newer});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("schema version 99, newer than"), std::string::npos) << r.err;
  EXPECT_EQ(Query(newer, "SELECT count(*) FROM sqlite_master WHERE name = 'runs'")[0], "0");
}

TEST(SweepDb, ForeignFolderAndReadOnlyDbsAreRefusedSayingWhatTheyAre) {
  const std::string config = WriteFile("small.toml", kSweep);
  // Another program's SQLite DB: refused, and not a byte of it changed (no ladder tables, no
  // WAL mode).
  const std::string other = (Dir() / "other.db").string();
  fs::remove(other);
  sqlite3* h = nullptr;
  sqlite3_open(other.c_str(), &h);
  sqlite3_exec(h, "CREATE TABLE contacts (name TEXT); INSERT INTO contacts VALUES ('ada');",
               nullptr, nullptr, nullptr);
  sqlite3_close(h);
  const std::string before = testing::ReadWholeFile(other);
  CliResult r = Ladder({"run", config, "--db", other});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("is an SQLite DB of another program, not a results DB written by ladder"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(testing::ReadWholeFile(other), before);
  // A folder.
  const fs::path folder = Dir() / "a-folder";
  fs::create_directories(folder);
  r = Ladder({"run", config, "--db", folder.string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("' is a folder; give the path of a file"), std::string::npos) << r.err;
  // A file where the DB's folder should be.
  const std::string file = WriteFile("plain-file", "x\n");
  r = Ladder({"run", config, "--db", file + "/x.db"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("plain-file' is not a folder"), std::string::npos) << r.err;
  // A read-only DB file (root writes it anyway).
  if (geteuid() != 0) {
    const std::string ro = (Dir() / "ro.db").string();
    fs::remove(ro);
    ASSERT_EQ(Ladder({"run", config, "--db", ro, "-q"}).exit_code, 0);
    fs::permissions(ro, fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read);
    r = Ladder({"run", config, "--db", ro});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("' is not writable; make it writable (chmod u+w"), std::string::npos)
        << r.err;
    fs::permissions(ro, fs::perms::owner_write, fs::perm_options::add);
  }
}

TEST(Query, ANewerSchemaIsRefusedLikeRunAndMerge) {
  const std::string newer = (Dir() / "newer-query.db").string();
  fs::remove(newer);
  sqlite3* h = nullptr;
  sqlite3_open(newer.c_str(), &h);
  sqlite3_exec(h,
               "CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);"
               "INSERT INTO meta VALUES ('schema_version', '99');"
               "CREATE TABLE experiments (id INTEGER PRIMARY KEY);",
               nullptr, nullptr, nullptr);
  sqlite3_close(h);
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"query", newer},
        std::vector<std::string>{"report", newer, "-o", (Dir() / "newer-report").string()}}) {
    const CliResult r = Ladder(args);
    EXPECT_EQ(r.exit_code, 2) << args[0];
    EXPECT_NE(r.err.find("has schema version 99, newer than this ladder's 4; use a newer ladder"),
              std::string::npos)
        << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
  EXPECT_FALSE(fs::exists(Dir() / "newer-report"));
}

TEST(SweepDb, APointThatFailsIsAnErrorRowAndTheSweepGoesOn) {
  const std::string config = WriteFile("faulty.toml", R"(name = "faulty"
[world]
plugin = "ideal_spring"
[controller]
plugin = "alg1"
[instance]
L = 200
alpha_deg = 10
[sweep]
controller = [{ plugin = "alg1" }, { plugin = "throws_in_compute", after = 2 }]
)");
  const std::string db = (Dir() / "faulty.db").string();
  fs::remove(db);
  const CliResult r = Ladder(
      {"--plugin-path", std::string(LADDER_FIXTURE_ROOT) + "/plugins", "run", config, "--db", db});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(Query(db,
                  "SELECT controller, status, error LIKE '%failed on purpose%' FROM runs "
                  "ORDER BY point_index"),
            (std::vector<std::string>{"alg1|reached|NULL", "throws_in_compute|error|1"}));
}

TEST(Query, ReadsTheDbInEveryFormatAndSummarisesExperiments) {
  const std::string config = WriteFile("small.toml", kSweep);
  const std::string db = (Dir() / "query.db").string();
  fs::remove(db);
  ASSERT_EQ(Ladder({"run", config, "--db", db}).exit_code, 0);
  CliResult r = Ladder({"query", db});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("small"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("20"), std::string::npos) << r.out;
  r = Ladder({"query", db, "SELECT controller, c, count(*) AS n FROM run_summary GROUP BY 1, 2",
              "--format", "json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.size(), 2u);
  EXPECT_EQ(j[0]["controller"], "alg1");
  EXPECT_TRUE(j[0]["c"].is_null());
  EXPECT_EQ(j[1]["c"], 0.5);
  EXPECT_EQ(j[1]["n"], 10);
  r = Ladder(
      {"query", db, "SELECT point_key FROM runs ORDER BY point_index LIMIT 1", "--format", "csv"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out,
            "point_key\n\"controller={plugin = \"\"alg1\"\", s = 3}; instance.L=200; "
            "instance.alpha_deg=1\"\n");
}

TEST(Query, WritesAreRefusedAndTheDbIsUntouched) {
  const std::string config = WriteFile("small.toml", kSweep);
  const std::string db = (Dir() / "readonly.db").string();
  fs::remove(db);
  ASSERT_EQ(Ladder({"run", config, "--db", db}).exit_code, 0);
  const std::string before = testing::ReadWholeFile(db);
  for (const char* sql : {"DELETE FROM runs", "DROP TABLE runs", "UPDATE runs SET steps = 0",
                          "SELECT 1; DELETE FROM runs"}) {
    const CliResult r = Ladder({"query", db, sql});
    EXPECT_EQ(r.exit_code, 2) << sql;
    EXPECT_EQ(r.out, "");
  }
  EXPECT_EQ(testing::ReadWholeFile(db), before);
  EXPECT_EQ(Query(db, "SELECT count(*) FROM runs")[0], "20");
  CliResult r = Ladder({"query", db, "SELEC 1"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("syntax error"), std::string::npos) << r.err;
  r = Ladder({"query", (Dir() / "none.db").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("does not exist"), std::string::npos) << r.err;
  r = Ladder({"query", db, "--format", "xml"});
  EXPECT_EQ(r.exit_code, 2);
}

}  // namespace
}  // namespace ladder
