// What a results DB can be trusted with, through the real CLI: a damaged DB (pages overwritten,
// runs missing from a finished experiment) is refused by every command that opens it and left
// byte for byte as it was; --resume refuses another build of a plugin; a device is never taken
// as a DB; `ladder query` streams its rows with bounded memory, stops at --max-rows, binds
// :experiment and keeps JSON valid whatever bytes the DB holds; the README's tour does not
// double-count a DB that holds the paper's sweep twice.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <vector>

#include "cli_runner.h"
#include "sqlite_rows.h"

namespace ladder {
namespace {

namespace fs = std::filesystem;
using testing::CliResult;

CliResult Ladder(const std::vector<std::string>& args, const std::string& env = "") {
  return testing::RunProgram(LADDER_CLI, args, env);
}

fs::path Dir() {
  return testing::ScratchDir(::testing::TempDir(), "ladder-db-trust");
}

// 20 points, the runs of L = 200, alpha = 1 recorded (as configs/paper.toml records some).
const char* kSweep = R"(name = "small"
[world]
plugin = "ideal_spring"
[controller]
plugin = "alg2"
[solver]
plugin = "chen_optimal"
[instance]
alpha_deg = 1
[run]
record = 'instance.L == 200 && instance.alpha_deg == 1'
[sweep]
"instance.L" = [200, 400]
"instance.alpha_deg" = { from = 1, to = 41, step = 10 }
controller = [{ plugin = "alg1", s = 3 }, { plugin = "alg2", c = 0.5 }]
)";

std::string Config() {
  return testing::WriteTextFile(Dir().string(), "small.toml", kSweep);
}

// A fresh DB holding `times` experiments of kSweep (or of `args` added to the run).
std::string SweepDb(const std::string& name, int times = 1,
                    const std::vector<std::string>& args = {}) {
  std::string db = (Dir() / name).string();
  for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(db + suffix);
  for (int i = 0; i < times; ++i) {
    std::vector<std::string> run = {"run", Config(), "--db", db, "-q"};
    run.insert(run.end(), args.begin(), args.end());
    const CliResult r = Ladder(run);
    EXPECT_EQ(r.exit_code, 0) << r.err;
  }
  return db;
}

void Exec(const std::string& db, const std::string& sql) {
  sqlite3* h = nullptr;
  ASSERT_EQ(sqlite3_open(db.c_str(), &h), SQLITE_OK);
  char* error = nullptr;
  const int rc = sqlite3_exec(h, sql.c_str(), nullptr, nullptr, &error);
  const std::string message = error ? error : "";
  sqlite3_free(error);
  sqlite3_close(h);
  ASSERT_EQ(rc, SQLITE_OK) << message;
}

// The commands that open `db`, each of which must refuse it when it is damaged: a new
// experiment, --resume, query (the summary and SQL), report, render, merge from it and into it.
std::vector<std::vector<std::string>> EveryCommandOn(const std::string& db) {
  const std::string config = Config();
  const std::string good = SweepDb("good-shard.db", 1, {"--shard", "1/2"});
  return {{"run", config, "--db", db},
          {"run", config, "--db", db, "--resume"},
          {"query", db},
          {"query", db, "SELECT count(*) FROM runs"},
          {"report", db, "-o", (Dir() / "never-report").string()},
          {"render", db, "--run", "1", "-o", (Dir() / "never.png").string()},
          {"merge", (Dir() / "never-merged.db").string(), db},
          {"merge", db, good}};
}

void ExpectEveryCommandRefuses(const std::string& db, const std::regex& why) {
  const std::string before = testing::ReadWholeFile(db);
  ASSERT_FALSE(before.empty());
  for (const std::vector<std::string>& args : EveryCommandOn(db)) {
    const std::string command = ::testing::PrintToString(args);
    const CliResult r = Ladder(args);
    EXPECT_EQ(r.exit_code, 2) << command << "\n" << r.err;
    EXPECT_NE(r.err.find("' is damaged: "), std::string::npos) << command << "\n" << r.err;
    EXPECT_TRUE(std::regex_search(r.err, why)) << command << "\n" << r.err;
    EXPECT_NE(r.err.find("it is left untouched"), std::string::npos) << command << "\n" << r.err;
    EXPECT_EQ(r.out, "") << command;
    EXPECT_TRUE(testing::ReadWholeFile(db) == before) << command << " changed the DB's bytes";
    // A read-only open of a WAL-mode DB may leave an empty WAL file; never a written one.
    EXPECT_TRUE(!fs::exists(db + "-wal") || fs::file_size(db + "-wal") == 0) << command;
  }
  EXPECT_FALSE(fs::exists(Dir() / "never-report"));
  EXPECT_FALSE(fs::exists(Dir() / "never.png"));
  EXPECT_FALSE(fs::exists(Dir() / "never-merged.db"));
}

// The DB's page size and page count, from its header.
std::pair<size_t, size_t> Pages(const std::string& db) {
  const std::string bytes = testing::ReadWholeFile(db);
  size_t page =
      (static_cast<unsigned char>(bytes.at(16)) << 8) | static_cast<unsigned char>(bytes.at(17));
  if (page == 1) page = 65536;
  return {page, bytes.size() / page};
}

TEST(DamagedDb, OverwrittenPagesAreRefusedByEveryCommandAndTheBytesStayAsTheyWere) {
  const std::string clean = SweepDb("clean.db");
  const auto [page, pages] = Pages(clean);
  ASSERT_GE(pages, 4u) << "the DB is too small to damage a page past the first";
  // Each b-tree page past the header page, in turn: 32 bytes of its page header overwritten.
  int damaged_pages = 0;
  for (size_t p = 1; p < pages; ++p) {
    const std::string db = (Dir() / ("damaged-" + std::to_string(p) + ".db")).string();
    fs::copy_file(clean, db, fs::copy_options::overwrite_existing);
    {
      std::fstream f(db, std::ios::in | std::ios::out | std::ios::binary);
      f.seekp(static_cast<std::streamoff>(p * page));
      f.write(std::string(32, '\xa5').data(), 32);
    }
    // Damage quick_check lists, or damage that stops SQLite reading the page at all.
    ExpectEveryCommandRefuses(
        db,
        std::regex("is damaged: (PRAGMA quick_check finds (1 problem|[0-9]+ problems, the first): "
                   "'[^']+'|"
                   "SQLite cannot read it \\(database disk image is malformed\\))"));
    ++damaged_pages;
    if (damaged_pages == 2) break;  // two pages are enough; each costs eight commands
  }
  EXPECT_EQ(damaged_pages, 2);
  // The undamaged DB is read as before.
  const CliResult r = Ladder({"query", clean, "SELECT count(*) AS n FROM runs"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "n\n20\n");
}

// `bytes` written over the file at `offset`.
void Overwrite(const std::string& file, std::streamoff offset, const std::string& bytes) {
  std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
  f.seekp(offset);
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// SQLite opens a file whose header gives a write version above 2 read-only: a sweep into it is
// bad input at the start (exit 2), not a failure of its first write (exit 1); reading it works.
TEST(DamagedDb, AHeaderThatForbidsWritingIsRefusedBeforeTheSweepStarts) {
  const std::string db = SweepDb("write-version-3.db");
  ASSERT_FALSE(fs::exists(db + "-wal")) << "the test patches the main file of a closed DB";
  Overwrite(db, 18, std::string(1, '\x03'));
  const std::string before = testing::ReadWholeFile(db);
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"run", Config(), "--db", db},
        std::vector<std::string>{"run", Config(), "--db", db, "--resume"}}) {
    const CliResult r = Ladder(args);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("ladder: error: the results DB '" + db +
                         "' cannot be written: its header gives file format write version 3 "
                         "(SQLite writes versions 1 and 2), so SQLite opens it read-only; it is "
                         "left untouched; choose another --db"),
              std::string::npos)
        << r.err;
    EXPECT_TRUE(testing::ReadWholeFile(db) == before) << "the DB's bytes changed";
  }
  const CliResult q = Ladder({"query", db, "SELECT count(*) AS n FROM runs"});
  EXPECT_EQ(q.exit_code, 0) << q.err;
  EXPECT_EQ(q.out, "n\n20\n");
}

// A results DB of ladder whose schema version is gone or unreadable is damaged; calling it
// another program's DB would send the user looking for the wrong cause.
TEST(DamagedDb, ALadderDbThatLostItsSchemaVersionIsCalledDamagedNotAnotherProgramsDb) {
  for (const char* sql : {"UPDATE meta SET value = 'x' WHERE key = 'schema_version'",
                          "DELETE FROM meta WHERE key = 'schema_version'"}) {
    const std::string db = SweepDb("lost-version.db");
    Exec(db, sql);
    const std::string before = testing::ReadWholeFile(db);
    const CliResult r = Ladder({"run", Config(), "--db", db});
    EXPECT_EQ(r.exit_code, 2) << sql << "\n" << r.err;
    EXPECT_NE(r.err.find("ladder: error: the results DB '" + db +
                         "' is damaged: it has the tables of a results DB of ladder but its meta "
                         "table holds no schema version that can be read; it is left untouched"),
              std::string::npos)
        << sql << "\n"
        << r.err;
    EXPECT_EQ(r.err.find("another program"), std::string::npos) << r.err;
    EXPECT_TRUE(testing::ReadWholeFile(db) == before) << sql << ": the DB's bytes changed";
  }
}

TEST(DamagedDb, ADoneExperimentWithoutAllItsRunsIsRefusedByEveryCommand) {
  const std::string db = SweepDb("short.db");
  Exec(db, "DELETE FROM runs WHERE point_index = 7");
  ExpectEveryCommandRefuses(
      db, std::regex("experiment 1 \\('small'\\) is marked done but holds 19 runs where its 20 "
                     "points call for 20"));
  // An extra run is as wrong as a missing one.
  const std::string extra = SweepDb("extra.db");
  Exec(extra,
       "INSERT INTO runs (experiment_id, point_index, point_key, controller, world, params_json, "
       "status, steps, reached, wall_us) VALUES (1, 20, 'x', 'alg1', 'ideal_spring', '{}', "
       "'reached', 1, 1, 0)");
  const CliResult r = Ladder({"query", extra});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("holds 21 runs where its 20 points call for 20"), std::string::npos)
      << r.err;
  // A finished shard holds only its own share, and an unfinished experiment may hold fewer.
  const std::string shard = SweepDb("shard.db", 1, {"--shard", "0/3"});
  EXPECT_EQ(Ladder({"query", shard}).exit_code, 0);
  Exec(db, "UPDATE experiments SET status = 'interrupted'");
  EXPECT_EQ(Ladder({"query", db}).exit_code, 0);
}

TEST(Resume, AnotherBuildOfAPluginIsRefusedNamingItAndBothHashes) {
  const std::string db = SweepDb("other-build.db");
  // Left unfinished: half the points, marked interrupted.
  Exec(db,
       "DELETE FROM trajectories; DELETE FROM optimal_trajectories; "
       "DELETE FROM runs WHERE point_index >= 10; UPDATE experiments SET status = 'interrupted'");
  const std::string alg2 =
      testing::QueryRows(db, "SELECT path FROM plugins WHERE name = 'alg2'").at(0);
  const std::string stored =
      testing::QueryRows(db, "SELECT sha256 FROM plugins WHERE name = 'alg2'").at(0);
  // Another build: the same library with a byte appended, which the loader does not mind.
  const fs::path other = Dir() / "other-build";
  fs::create_directories(other);
  const fs::path copy = other / fs::path(alg2).filename();
  fs::copy_file(alg2, copy, fs::copy_options::overwrite_existing);
  std::ofstream(copy, std::ios::binary | std::ios::app) << '\n';
  const std::string before = testing::ReadWholeFile(db);
  CliResult r = Ladder({"--plugin-path", other.string(), "run", Config(), "--db", db, "--resume"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  const std::regex message(
      "(^|\\n)ladder: error: --resume: the controller plugin 'alg2' \\('[^']*other-build/[^']*'\\) "
      "is "
      "another library \\(SHA-256 [0-9a-f]{12}\\.\\.\\.\\) than experiment 1 was started with "
      "\\(" +
      stored.substr(0, 12) +
      "\\.\\.\\.\\); resume with that build, or run without --resume to start a new experiment\n$");
  EXPECT_TRUE(std::regex_search(r.err, message)) << r.err;
  // The copy shadows the build tree's alg2, which the search path warns about first.
  EXPECT_NE(r.err.find("controller 'alg2' is on the search path 2 times"), std::string::npos)
      << r.err;
  EXPECT_TRUE(testing::ReadWholeFile(db) == before) << "the refused resume changed the DB";
  // With the build it was started with, the resume goes on and finishes the experiment.
  r = Ladder({"run", Config(), "--db", db, "--resume", "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(testing::QueryRows(db, "SELECT status, (SELECT count(*) FROM runs) FROM experiments"),
            std::vector<std::string>{"done|20"});
}

TEST(DbPath, ADeviceIsRefusedBeforeAnythingIsCreatedBesideIt) {
  const std::string config = Config();
  for (const std::string device : {"/dev/null", "/dev/full"}) {
    std::vector<std::string> existed;
    for (const char* suffix : {"-journal", "-wal", "-shm"}) {
      if (fs::exists(device + suffix)) existed.push_back(device + suffix);
    }
    for (const std::vector<std::string>& args :
         {std::vector<std::string>{"run", config, "--db", device},
          std::vector<std::string>{"run", config, "--db", device, "--resume"},
          std::vector<std::string>{"query", device},
          std::vector<std::string>{"report", device, "-o", (Dir() / "never-report").string()},
          std::vector<std::string>{"merge", device, SweepDb("input.db", 1, {"--shard", "0/2"})},
          std::vector<std::string>{"merge", (Dir() / "never-merged.db").string(), device}}) {
      const CliResult r = Ladder(args);
      const std::string command = ::testing::PrintToString(args);
      EXPECT_EQ(r.exit_code, 2) << command << "\n" << r.err;
      EXPECT_NE(r.err.find("the results DB '" + device +
                           "' is not a regular file (a device, a pipe or a socket)"),
                std::string::npos)
          << command << "\n"
          << r.err;
      EXPECT_EQ(r.out, "") << command;
    }
    for (const char* suffix : {"-journal", "-wal", "-shm"}) {
      const std::string beside = device + suffix;
      if (std::find(existed.begin(), existed.end(), beside) == existed.end()) {
        EXPECT_FALSE(fs::exists(beside)) << beside << " was created";
      }
    }
  }
  EXPECT_FALSE(fs::exists(Dir() / "never-merged.db"));
}

// Runs `ladder args...` with stdout and stderr thrown away; its exit code and peak RSS (kB).
std::pair<int, long> RunMeasured(const std::vector<std::string>& args) {
  std::vector<std::string> all = {LADDER_CLI};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  argv.reserve(all.size() + 1);
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
#if defined(__SANITIZE_ADDRESS__) || defined(LADDER_ASAN_BUILD)
  // AddressSanitizer (in the ladder executable run here) holds freed memory back (256 MB by
  // default) to catch use after free; a small quarantine keeps the figure about the program's
  // own memory.
  const char* asan = std::getenv("ASAN_OPTIONS");
  const std::string options =
      std::string(asan ? asan : "") + (asan && *asan ? ":" : "") + "quarantine_size_mb=1";
  setenv("ASAN_OPTIONS", options.c_str(), 1);
#endif
  const pid_t pid = fork();
  if (pid == 0) {
    const int null = open("/dev/null", O_WRONLY);
    dup2(null, STDOUT_FILENO);
    dup2(null, STDERR_FILENO);
    execv(LADDER_CLI, argv.data());
    _exit(127);
  }
  int status = 0;
  struct rusage usage {};
  wait4(pid, &status, 0, &usage);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), usage.ru_maxrss};
}

std::string Counting(int64_t rows) {
  return "WITH RECURSIVE c(x) AS (SELECT 1 UNION ALL SELECT x + 1 FROM c WHERE x < " +
         std::to_string(rows) + ") SELECT x, 'row number ' || x AS label, x * 0.5 AS half FROM c";
}

TEST(Query, StreamsRowsSoThatMemoryDoesNotGrowWithTheirNumber) {
  const std::string db = SweepDb("stream.db");
  for (const char* format : {"csv", "json", "table"}) {
    const auto [few_exit, few_kb] = RunMeasured({"query", db, Counting(10), "--format", format});
    const auto [many_exit, many_kb] =
        RunMeasured({"query", db, Counting(500000), "--format", format});
    EXPECT_EQ(few_exit, 0) << format;
    EXPECT_EQ(many_exit, 0) << format;
    // Holding 500 000 rows of three cells takes well over 100 MB; streamed, they take none.
    EXPECT_LT(many_kb - few_kb, 20 * 1024)
        << format << ": peak RSS " << few_kb << " kB for 10 rows, " << many_kb << " kB for 500000";
  }
}

TEST(Query, MaxRowsStopsAnEndlessQueryAndSaysSo) {
  const std::string db = SweepDb("endless.db");
  const std::string endless =
      "WITH RECURSIVE c(x) AS (SELECT 1 UNION ALL SELECT x + 1 FROM c) SELECT x FROM c";
  CliResult r =
      Ladder({"query", db, endless, "--max-rows", "1000", "--format", "csv"}, "timeout 60");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::string expected = "x\n";
  for (int i = 1; i <= 1000; ++i) expected += std::to_string(i) + "\n";
  EXPECT_EQ(r.out, expected);
  EXPECT_EQ(r.err, "ladder: note: stopped after 1000 rows (--max-rows); the query returns more\n");
  // Exactly as many rows as the limit: all of them, and no note.
  r = Ladder(
      {"query", db, "SELECT id FROM runs ORDER BY id", "--max-rows", "20", "--format", "json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out).size(), 20u);
  EXPECT_EQ(r.err, "");
  r = Ladder({"query", db, "SELECT id FROM runs ORDER BY id", "--max-rows", "3"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "id\n1\n2\n3\n");
  r = Ladder({"query", db, "--max-rows", "0"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--max-rows"), std::string::npos) << r.err;
}

// A pragma with no value reads a setting, although SQLite marks some such pragmas as statements
// that may write (journal_mode); with a value it sets it and is refused like any write.
TEST(Query, ReadsAPragmaSettingAndRefusesSettingIt) {
  const std::string db = SweepDb("pragma.db");
  CliResult r = Ladder({"query", db, "PRAGMA journal_mode", "--format", "csv"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "journal_mode\nwal\n");
  r = Ladder({"query", db, " pragma MAIN.page_size ; ", "--format", "csv"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "page_size\n16384\n");
  const std::string before = testing::ReadWholeFile(db);
  for (const char* set :
       {"PRAGMA journal_mode = DELETE", "PRAGMA journal_mode(DELETE)", "PRAGMA user_version = 7"}) {
    r = Ladder({"query", db, set});
    EXPECT_EQ(r.exit_code, 2) << set << "\n" << r.err;
    EXPECT_NE(r.err.find("opens the DB read-only and this statement would change it"),
              std::string::npos)
        << set << "\n"
        << r.err;
  }
  EXPECT_TRUE(testing::ReadWholeFile(db) == before) << "the DB's bytes changed";
  r = Ladder({"query", db, "PRAGMA user_version", "--format", "csv"});
  EXPECT_EQ(r.out, "user_version\n0\n");
}

TEST(Query, JsonOfTextThatIsNotUtf8IsValidAndSaysSo) {
  const std::string db = SweepDb("utf8.db");
  const std::string sql =
      "SELECT CAST(X'66FF6F' AS TEXT) AS bad, 'ok' AS good, CAST(X'C3A9' AS TEXT) AS accent";
  const CliResult r = Ladder({"query", db, sql, "--format", "json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j[0]["bad"], "f\xEF\xBF\xBDo");  // U+FFFD for the byte 0xFF
  EXPECT_EQ(j[0]["good"], "ok");
  EXPECT_EQ(j[0]["accent"], "\xC3\xA9");
  EXPECT_NE(r.err.find("ladder: warning: some text in the result is not UTF-8"), std::string::npos)
      << r.err;
  // CSV keeps the bytes as they are.
  const CliResult csv =
      Ladder({"query", db, "SELECT CAST(X'66FF6F' AS TEXT) AS bad", "--format", "csv"});
  ASSERT_EQ(csv.exit_code, 0) << csv.err;
  EXPECT_EQ(csv.out, "bad\nf\xFFo\n");
}

TEST(Query, ExperimentBindsTheNewestOrTheOneAskedFor) {
  const std::string db = SweepDb("two.db", 1);
  ASSERT_EQ(Ladder({"run", Config(), "--db", db, "-q", "--set", "world.k=5"}).exit_code, 0);
  const std::string sql =
      "SELECT count(*) AS n, min(experiment_id) AS e FROM runs WHERE experiment_id = :experiment";
  CliResult r = Ladder({"query", db, sql, "--format", "csv"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "n,e\n20,2\n");
  r = Ladder({"query", db, sql, "--format", "csv", "--experiment", "1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "n,e\n20,1\n");
  // :experiment may appear more than once; it is one parameter.
  const std::string twice =
      "SELECT :experiment AS a, count(*) AS n FROM runs WHERE experiment_id = :experiment";
  r = Ladder({"query", db, twice, "--format", "csv"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "a,n\n2,20\n");
  r = Ladder({"query", db, sql, "--experiment", "3"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("ladder: error: the results DB '" + db +
                       "' has no experiment 3; see them with: ladder query " + db),
            std::string::npos)
      << r.err;
  r = Ladder({"query", db, "SELECT count(*) FROM runs", "--experiment", "1"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--experiment 1 is given but the query does not use :experiment"),
            std::string::npos)
      << r.err;
  r = Ladder({"query", db, "SELECT count(*) FROM runs WHERE experiment_id = :exp"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("the query has the parameter ':exp', which is never bound"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.out, "");
}

// The SQL of every `ladder query` line of the README's tour.
std::vector<std::string> TourQueries() {
  std::ifstream in(std::string(LADDER_SOURCE_DIR) + "/README.md");
  std::vector<std::string> queries;
  const std::regex line(R"re(\$B query results/\S+\.db "([^"]+)")re");
  for (std::string text; std::getline(in, text);) {
    std::smatch m;
    if (std::regex_search(text, m, line)) queries.push_back(m[1]);
  }
  return queries;
}

// After scripts/quickstart has run configs/paper.toml into results/paper.db, the tour runs it
// again: its queries must give the rows of one experiment, not of both.
TEST(Readme, TheTourQueriesGiveTheSameRowsWhenTheDbHoldsTheSweepTwice) {
  const std::vector<std::string> queries = TourQueries();
  ASSERT_GE(queries.size(), 4u) << "the README's tour has fewer query lines than expected";
  const std::string once = SweepDb("tour-once.db", 1), twice = SweepDb("tour-twice.db", 2);
  int with_rows = 0;
  for (const std::string& sql : queries) {
    const CliResult a = Ladder({"query", once, sql, "--format", "json"});
    const CliResult b = Ladder({"query", twice, sql, "--format", "json"});
    ASSERT_EQ(a.exit_code, 0) << sql << "\n" << a.err;
    ASSERT_EQ(b.exit_code, 0) << sql << "\n" << b.err;
    nlohmann::json rows_a = nlohmann::json::parse(a.out), rows_b = nlohmann::json::parse(b.out);
    EXPECT_EQ(rows_a.size(), rows_b.size()) << sql;
    // Run ids are the second experiment's own; everything else is the same.
    for (nlohmann::json* rows : {&rows_a, &rows_b}) {
      for (nlohmann::json& row : *rows) row.erase("id");
    }
    EXPECT_EQ(rows_a, rows_b) << sql;
    if (!rows_a.empty()) ++with_rows;
  }
  EXPECT_GE(with_rows, 3) << "the tour's queries should find rows in a sweep of L = 200";
}

}  // namespace
}  // namespace ladder
