// Faults and recovery of sweeps, through the real CLI: an interrupted or killed sweep resumed
// gives exactly the rows of an uninterrupted one; shards run by several processes merge into the
// single-machine DB; locked, full and unwritable DBs fail clearly and keep what was stored.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>

#include "cli_runner.h"
#include "sqlite_rows.h"

namespace ladder {
namespace {

namespace fs = std::filesystem;
using testing::CliResult;
using testing::QueryRows;
using testing::ShellQuote;

CliResult Ladder(const std::vector<std::string>& args, const std::string& env = "") {
  return testing::RunProgram(LADDER_CLI, args, env);
}

CliResult Shell(const std::string& script) {
  return testing::RunProgram("/bin/sh", {"-c", script});
}

fs::path Dir() {
  return testing::ScratchDir(::testing::TempDir(), "ladder-resume");
}

std::string Fresh(const std::string& name) {
  return testing::FreshDbPath(Dir().string(), name);
}

std::string WriteFile(const std::string& name, const std::string& text) {
  return testing::WriteTextFile(Dir().string(), name, text);
}

// Everything a run is, except its id, experiment and wall-clock time, in point order (rows are
// written as their points finish, so row ids may differ between runs of the same sweep).
const char* kRunRows =
    "SELECT point_index, point_key, controller, world, solver, L, alpha_deg, beta_deg, "
    "params_json, status, steps, reached, optimal_time, ratio, max_sigma, mean_sigma, "
    "path_length_a, path_length_b, error FROM runs ORDER BY point_index";
const char* kTrajectoryRows =
    "SELECT r.point_index, t.t, t.ax, t.ay, t.bx, t.by, t.eax, t.eay, t.ebx, t.eby, t.sigma_a, "
    "t.sigma_b FROM trajectories t JOIN runs r ON r.id = t.run_id ORDER BY r.point_index, t.t";
const char* kOptimalRows =
    "SELECT r.point_index, o.t, o.ax, o.ay, o.bx, o.by FROM optimal_trajectories o "
    "JOIN runs r ON r.id = o.run_id ORDER BY r.point_index, o.t";

void ExpectSameRuns(const std::string& expected_db, const std::string& db) {
  EXPECT_EQ(QueryRows(db, kRunRows), QueryRows(expected_db, kRunRows));
  EXPECT_EQ(QueryRows(db, kTrajectoryRows), QueryRows(expected_db, kTrajectoryRows));
  EXPECT_EQ(QueryRows(db, kOptimalRows), QueryRows(expected_db, kOptimalRows));
  EXPECT_EQ(QueryRows(db, "PRAGMA integrity_check"), std::vector<std::string>{"ok"});
}

// Long enough (thousands of runs of a thousand steps) to be stopped in the middle; a few runs are
// recorded so that trajectories take part in every comparison.
const char* kLong = R"(name = "long"
[world]
plugin = "ideal_spring"
[controller]
plugin = "alg1"
[instance]
L = 1000
alpha_deg = 1
[run]
record = "instance.alpha_deg == 7 && instance.L in [1000, 1200]"
[sweep]
"instance.L" = { from = 1000, to = 1299, step = 1 }
"instance.alpha_deg" = { from = 1, to = 30, step = 1 }
)";

// Starts `ladder run CONFIG --db DB ARGS` in the background, waits (at most 60 s) until some of
// its rows are committed (as `ladder query` sees them), then sends `signal`; prints
// "exit=<code>".
std::string StopMidway(const std::string& config, const std::string& db, const std::string& args,
                       const char* signal) {
  const std::string cli = ShellQuote(LADDER_CLI);
  return cli + " run " + ShellQuote(config) + " --db " + ShellQuote(db) + " " + args +
         " & pid=$!; i=0; while [ \"$(" + cli + " query " + ShellQuote(db) +
         " 'SELECT count(*) > 0 FROM runs' --format csv 2>/dev/null | tail -n 1)\" != 1 ] && "
         "[ $i -lt 1200 ]; do sleep 0.05; i=$((i+1)); done; kill -" +
         signal + " $pid; wait $pid; echo \"exit=$?\"";
}

int StoredRuns(const std::string& db) {
  return std::stoi(QueryRows(db, "SELECT count(*) FROM runs")[0]);
}

// A killed `ladder run` can leave no file, an empty SQLite file (killed between creating it and
// the one transaction that writes the schema), or a DB with its schema: say which.
enum class Left { kNothing, kEmptyFile, kSchema };
Left WhatIsLeft(const std::string& db) {
  if (!fs::exists(db)) return Left::kNothing;
  const std::vector<std::string> tables =
      QueryRows(db, "SELECT count(*) FROM sqlite_master WHERE name = 'runs'");
  // A DB that cannot be read is a failure of its own (QueryRows says why), not an empty file.
  EXPECT_EQ(tables.size(), 1u) << db << " cannot be read";
  return tables == std::vector<std::string>{"1"} ? Left::kSchema : Left::kEmptyFile;
}

bool HasExperiment(const std::string& db) {
  return WhatIsLeft(db) == Left::kSchema &&
         QueryRows(db, "SELECT count(*) FROM experiments") != std::vector<std::string>{"0"};
}

TEST(Resume, AfterKillNineTheResumedDbEqualsAnUninterruptedRun) {
  const std::string config = WriteFile("long.toml", kLong);
  const std::string whole = Fresh("whole.db"), killed = Fresh("killed.db");
  ASSERT_EQ(Ladder({"run", config, "--db", whole, "--threads", "2", "-q"}).exit_code, 0);
  ASSERT_EQ(StoredRuns(whole), 9000);

  const CliResult r = Shell(StopMidway(config, killed, "--threads 1", "KILL"));
  ASSERT_NE(r.out.find("exit=137"), std::string::npos) << r.out << r.err;
  const int before = StoredRuns(killed);
  ASSERT_GT(before, 0);
  ASSERT_LT(before, 9000) << "the sweep ended before it was killed; make it longer";
  EXPECT_EQ(QueryRows(killed, "SELECT status FROM experiments")[0], "running");

  const CliResult resumed = Ladder({"run", config, "--db", killed, "--resume", "--json"});
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  const auto j = nlohmann::json::parse(resumed.out);
  EXPECT_EQ(j["already_stored"], before);
  EXPECT_EQ(j["points"], 9000 - before);
  EXPECT_EQ(j["experiment_id"], 1);
  EXPECT_EQ(QueryRows(killed, "SELECT count(*), status FROM experiments"),
            std::vector<std::string>{"1|done"});
  ExpectSameRuns(whole, killed);
}

// Crash safety: the same sweep killed with SIGKILL at several seeded random moments (before the DB
// exists, while the experiment is created, mid-transaction, while resuming), each time continued
// with --resume (or started again if no experiment was stored yet), ends with exactly the rows of
// an uninterrupted run and a DB that passes integrity_check after every kill.
TEST(Resume, KilledAtSeededRandomMomentsAndResumedEqualsAnUninterruptedRun) {
  const std::string config = WriteFile("long.toml", kLong);
  const std::string whole = Fresh("whole-random.db");
  std::string killed = Fresh("killed-random.db");
  const auto started = std::chrono::steady_clock::now();
  ASSERT_EQ(Ladder({"run", config, "--db", whole, "--threads", "2", "-q"}).exit_code, 0);
  // The moments are drawn over the time the whole sweep takes on this machine (on two threads;
  // the killed runs use one, so they take about twice as long), so that they fall in every phase
  // however fast or loaded the machine is: before the DB exists, before its schema, before the
  // first commit, between commits. A resumed run only has the points left to do, so its moment is
  // scaled by the share of points left: otherwise most resumes finish before their kill and a DB
  // rarely sees three kills.
  const double duration =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  std::mt19937 rng(20261215);
  std::uniform_real_distribution<double> moment(0.1 * duration, 1.2 * duration);
  int kills = 0, kills_here = 0, verified = 0;
  for (int attempt = 0; attempt < 12 && verified == 0 && kills_here < 5; ++attempt) {
    const double left_share =
        WhatIsLeft(killed) == Left::kSchema ? 1.0 - StoredRuns(killed) / 9000.0 : 1.0;
    const double seconds = moment(rng) * std::max(left_share, 0.05);
    const std::string command = "timeout -s KILL " + std::to_string(seconds) + " " +
                                ShellQuote(LADDER_CLI) + " run " + ShellQuote(config) + " --db " +
                                ShellQuote(killed) + " --threads 1 -q" +
                                (HasExperiment(killed) ? " --resume" : "") + "; echo \"exit=$?\"";
    const CliResult r = Shell(command);
    SCOPED_TRACE("attempt " + std::to_string(attempt) + ", killed after " +
                 std::to_string(seconds) + " s: " + r.out + r.err);
    if (r.out.find("exit=137") != std::string::npos) {
      ++kills;
      ++kills_here;
      const Left left = WhatIsLeft(killed);
      if (left != Left::kNothing) {
        EXPECT_EQ(QueryRows(killed, "PRAGMA integrity_check"), std::vector<std::string>{"ok"});
      }
      std::cout << "kill " << kills << " after " << seconds << " s: "
                << (left == Left::kSchema      ? std::to_string(StoredRuns(killed)) + " runs stored"
                    : left == Left::kEmptyFile ? std::string("an empty DB file")
                                               : std::string("no DB yet"))
                << "\n";
      continue;
    }
    ASSERT_NE(r.out.find("exit=0"), std::string::npos);
    // Finished: whatever the kills before, the rows are the uninterrupted run's. Fewer than three
    // kills on this DB: start again with a new one.
    ExpectSameRuns(whole, killed);
    std::cout << "finished after " << kills_here << " kills\n";
    if (kills_here >= 3) {
      verified = 1;
    } else {
      killed = Fresh("killed-random.db");
      kills_here = 0;
    }
  }
  if (verified == 0) {
    ASSERT_GE(kills_here, 3) << "the kills came too late; make the sweep longer";
    std::vector<std::string> args = {"run", config, "--db", killed, "-q"};
    if (HasExperiment(killed)) args.emplace_back("--resume");
    ASSERT_EQ(Ladder(args).exit_code, 0);
  }
  EXPECT_EQ(QueryRows(killed, "SELECT count(*), status FROM experiments"),
            std::vector<std::string>{"1|done"});
  ExpectSameRuns(whole, killed);
}

TEST(Resume, AfterCtrlCTheResumedDbEqualsAnUninterruptedRun) {
  const std::string config = WriteFile("long.toml", kLong);
  const std::string whole = Fresh("whole-int.db"), stopped = Fresh("interrupted.db");
  ASSERT_EQ(Ladder({"run", config, "--db", whole, "-q"}).exit_code, 0);
  const CliResult r = Shell(StopMidway(config, stopped, "--threads 2", "INT"));
  ASSERT_NE(r.out.find("exit=130"), std::string::npos) << r.out << r.err;
  EXPECT_NE(r.err.find("interrupted"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--resume"), std::string::npos) << r.err;
  const int stored = StoredRuns(stopped);
  ASSERT_GT(stored, 0);
  ASSERT_LT(stored, 9000) << "the sweep ended before it was interrupted; make it longer";
  EXPECT_EQ(QueryRows(stopped, "SELECT status FROM experiments")[0], "interrupted");
  // Each stored point once. The runs in flight when the signal came are not stored, so what is
  // stored need not be a prefix of the point order; the resume below runs exactly the rest.
  EXPECT_EQ(QueryRows(stopped, "SELECT count(DISTINCT point_index) FROM runs")[0],
            std::to_string(stored));
  ASSERT_EQ(Ladder({"run", config, "--db", stopped, "--resume", "--threads", "2"}).exit_code, 0);
  ExpectSameRuns(whole, stopped);
  // Resuming a finished experiment adds nothing.
  const CliResult again = Ladder({"run", config, "--db", stopped, "--resume", "--json"});
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(nlohmann::json::parse(again.out)["points"], 0);
  EXPECT_EQ(StoredRuns(stopped), 9000);
}

const char* kSmall = R"(name = "small"
[world]
plugin = "ideal_spring"
[controller]
plugin = "alg1"
[solver]
plugin = "chen_optimal"
[instance]
L = 200
alpha_deg = 1
[run]
record = 'instance.alpha_deg == 31 && controller.plugin == "alg2"'
[sweep]
"instance.L" = [200, 400, 600]
"instance.alpha_deg" = { from = 1, to = 61, step = 15 }
controller = [{ plugin = "alg1", s = 3 }, { plugin = "alg2", c = 0.5 }]
)";

TEST(Progress, ALineOnATerminalNothingOtherwise) {
  const std::string config = WriteFile("small.toml", kSmall);
  // Not a terminal: stderr stays empty, the summary is on stdout.
  CliResult r = Ladder({"run", config, "--db", Fresh("progress.db")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_NE(r.out.find("wrote 30 runs (30 reached, 0 timeout, 0 error)"), std::string::npos)
      << r.out;
  if (Shell("command -v script").exit_code != 0) GTEST_SKIP() << "script(1) is missing";
  // On a terminal (script(1) gives the command one): the line is drawn and cleared in place.
  const std::string command = ShellQuote(LADDER_CLI) + " run " + ShellQuote(config) + " --db " +
                              ShellQuote(Fresh("progress-tty.db"));
  r = Shell("script -qfec " + ShellQuote(command) + " /dev/null");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("\r\033[Kladder: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("/30 points ("), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("points/s, ETA"), std::string::npos) << r.out;
  // --quiet: no progress line even on a terminal.
  r = Shell("script -qfec " + ShellQuote(command + " --quiet") + " /dev/null");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(r.out.find("points/s"), std::string::npos) << r.out;
}

TEST(Resume, RefusesAnotherConfigAnotherShardOrAMissingDbAndChangesNothing) {
  const std::string config = WriteFile("small.toml", kSmall);
  const std::string db = Fresh("refuse.db");
  ASSERT_EQ(Ladder({"run", config, "--db", db, "-q"}).exit_code, 0);
  const std::vector<std::string> before = QueryRows(db, kRunRows);

  CliResult r = Ladder({"run", config, "--db", db, "--resume", "--set", "world.k=5"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("differ from those experiment 1 was started with"), std::string::npos)
      << r.err;
  const std::string edited = WriteFile("edited.toml", std::string(kSmall) + "# edited\n");
  r = Ladder({"run", edited, "--db", db, "--resume"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("SHA-256"), std::string::npos) << r.err;
  r = Ladder({"run", config, "--db", db, "--resume", "--shard", "1/2"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("is shard 0/1"), std::string::npos) << r.err;
  const std::string missing = Fresh("missing.db");
  r = Ladder({"run", config, "--db", missing, "--resume"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no results DB"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(missing));
  EXPECT_EQ(QueryRows(db, kRunRows), before);
  EXPECT_EQ(QueryRows(db, "SELECT count(*), status FROM experiments"),
            std::vector<std::string>{"1|done"});
}

TEST(Record, TheFilterChoosesWhichRunsKeepTrajectoriesAndTheOptimalMotion) {
  const std::string config = WriteFile("small.toml", kSmall);
  const std::string db = Fresh("record.db");
  ASSERT_EQ(Ladder({"run", config, "--db", db, "-q"}).exit_code, 0);
  // alpha = 31 with ALG2 at three L: three recorded runs, one sample per visited state.
  EXPECT_EQ(QueryRows(db,
                      "SELECT r.controller, r.L, r.alpha_deg, count(t.t) = r.steps + 1, min(t.t), "
                      "max(t.t) = r.steps FROM runs r JOIN trajectories t ON t.run_id = r.id "
                      "GROUP BY r.id ORDER BY r.point_index"),
            (std::vector<std::string>{"alg2|200.0|31.0|1|0.0|1", "alg2|400.0|31.0|1|0.0|1",
                                      "alg2|600.0|31.0|1|0.0|1"}));
  // The optimal motion of those runs starts at the start and lasts the optimal time.
  EXPECT_EQ(QueryRows(db,
                      "SELECT count(DISTINCT o.run_id), "
                      "max(abs(o.t - r.optimal_time) < 1.0 AND o.t <= r.optimal_time + 1e-9) "
                      "FROM optimal_trajectories o JOIN runs r ON r.id = o.run_id "
                      "WHERE o.t = (SELECT max(t) FROM optimal_trajectories WHERE run_id = r.id)"),
            std::vector<std::string>{"3|1"});
  // "all" records every run; "none" none.
  const std::string all = Fresh("record-all.db");
  ASSERT_EQ(Ladder({"run", config, "--db", all, "--set", "run.record=\"all\"", "-q"}).exit_code, 0);
  EXPECT_EQ(QueryRows(all, "SELECT count(DISTINCT run_id) FROM trajectories")[0], "30");
  const std::string none = Fresh("record-none.db");
  ASSERT_EQ(Ladder({"run", config, "--db", none, "--set", "run.record=\"none\"", "-q"}).exit_code,
            0);
  EXPECT_EQ(QueryRows(none, "SELECT count(*) FROM trajectories")[0], "0");
}

TEST(Record, ABadFilterIsRefusedBeforeAnythingRuns) {
  const std::string config = WriteFile("small.toml", kSmall);
  const std::string db = Fresh("record-bad.db");
  CliResult r = Ladder({"run", config, "--db", db, "--set", "run.record=\"instance.L == \""});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("[run] record"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("column"), std::string::npos) << r.err;
  r = Ladder({"run", config, "--db", db, "--set", "run.record=\"instance.LL == 200\""});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no point of the sweep has the key 'instance.LL'"), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(db));
}

TEST(Shards, SeveralProcessesThenMergeGiveTheSingleMachineDb) {
  const std::string config = WriteFile("small.toml", kSmall);
  const std::string single = Fresh("single.db");
  ASSERT_EQ(Ladder({"run", config, "--db", single, "-q"}).exit_code, 0);
  std::string script;
  std::vector<std::string> parts;
  for (int i = 0; i < 3; ++i) {
    parts.push_back(Fresh("shard" + std::to_string(i) + ".db"));
    script += ShellQuote(LADDER_CLI) + " run " + ShellQuote(config) + " --db " +
              ShellQuote(parts.back()) + " --threads 1 -q --shard " + std::to_string(i) + "/3 & ";
  }
  script += "wait";
  ASSERT_EQ(Shell(script).exit_code, 0);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(QueryRows(parts[i],
                        "SELECT count(*), min(point_index % 3), max(point_index % 3) "
                        "FROM runs")[0],
              "10|" + std::to_string(i) + "|" + std::to_string(i));
  }
  const std::string merged = Fresh("merged.db");
  const CliResult r = Ladder({"merge", merged, parts[2], parts[0], parts[1], "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "done");
  EXPECT_EQ(j["runs"], 30);
  ExpectSameRuns(single, merged);
  EXPECT_EQ(QueryRows(merged,
                      "SELECT name, status, shard_count, points, config_sha256 FROM "
                      "experiments"),
            QueryRows(single,
                      "SELECT name, status, shard_count, points, config_sha256 FROM "
                      "experiments"));
  EXPECT_EQ(QueryRows(merged, "SELECT kind, name, sha256 FROM plugins ORDER BY kind, name"),
            QueryRows(single, "SELECT kind, name, sha256 FROM plugins ORDER BY kind, name"));
}

// Shards of a sweep given on the command line merge into its experiment: its --sweep arguments,
// tag and note, its view with the swept keys, and the shards' elapsed times summed.
TEST(Shards, MergedShardsOfACommandLineSweepKeepItsSweepsLabelsAndView) {
  const std::string config = WriteFile("plain.toml", R"(name = "plain"
[world]
plugin = "ideal_spring"
[controller]
plugin = "alg2"
[instance]
L = 200
alpha_deg = 1
)");
  const std::vector<std::string> sweep = {"--sweep", "instance.alpha_deg=1:41:10",
                                          "--sweep", "controller.c=0.25,0.5",
                                          "--tag",   "split",
                                          "--note",  "two shards"};
  std::vector<std::string> parts;
  for (int i = 0; i < 2; ++i) {
    parts.push_back(Fresh("cli-shard" + std::to_string(i) + ".db"));
    std::vector<std::string> args = {
        "run", config, "--db", parts.back(), "-q", "--shard", std::to_string(i) + "/2"};
    args.insert(args.end(), sweep.begin(), sweep.end());
    ASSERT_EQ(Ladder(args).exit_code, 0);
  }
  const std::string merged = Fresh("cli-merged.db");
  const CliResult r = Ladder({"merge", merged, parts[0], parts[1]});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(QueryRows(merged,
                      "SELECT sweeps, tag, note, status, finished_at IS NOT NULL FROM "
                      "experiments"),
            std::vector<std::string>{"[\"instance.alpha_deg=1:41:10\",\"controller.c=0.25,0.5\"]|"
                                     "split|two shards|done|1"});
  const double a = std::stod(QueryRows(parts[0], "SELECT elapsed_s FROM experiments")[0]);
  const double b = std::stod(QueryRows(parts[1], "SELECT elapsed_s FROM experiments")[0]);
  EXPECT_NEAR(std::stod(QueryRows(merged, "SELECT elapsed_s FROM experiments")[0]), a + b,
              1e-9 * (a + b));
  EXPECT_EQ(QueryRows(merged,
                      "SELECT count(*), count(DISTINCT \"controller.c\"), count(DISTINCT "
                      "\"instance.alpha_deg\") FROM experiment_1"),
            std::vector<std::string>{"10|2|5"});
}

// configs/slurm/paper-array.sbatch as a job array would run it (the Slurm variables set by hand,
// three tasks at once), on a small config, then merged.
TEST(Shards, TheSlurmArrayScriptRunsShardsThatMergeIntoTheSingleRun) {
  const std::string config = WriteFile("small.toml", kSmall);
  const std::string single = Fresh("slurm-single.db");
  ASSERT_EQ(Ladder({"run", config, "--db", single, "-q"}).exit_code, 0);
  const fs::path out_dir = Dir() / "slurm";
  fs::remove_all(out_dir);
  std::string script;
  for (int task = 0; task < 3; ++task) {
    script += "SLURM_ARRAY_TASK_ID=" + std::to_string(task) +
              " SLURM_ARRAY_TASK_COUNT=3 SLURM_ARRAY_TASK_MIN=0 SLURM_CPUS_PER_TASK=1 LADDER=" +
              ShellQuote(LADDER_CLI) + " CONFIG=" + ShellQuote(config) +
              " OUT_DIR=" + ShellQuote(out_dir.string()) + " bash " +
              ShellQuote(LADDER_SOURCE_DIR "/configs/slurm/paper-array.sbatch") + " & ";
  }
  script += "wait";
  const CliResult r = Shell(script);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Task 1 resubmitted alone (an array of one, the shard count given) finds its DB and resumes
  // it: nothing is run twice.
  ASSERT_EQ(Shell("SLURM_ARRAY_TASK_ID=1 SLURM_ARRAY_TASK_COUNT=1 SLURM_ARRAY_TASK_MIN=1 SHARDS=3 "
                  "LADDER=" +
                  ShellQuote(LADDER_CLI) + " CONFIG=" + ShellQuote(config) +
                  " OUT_DIR=" + ShellQuote(out_dir.string()) + " bash " +
                  ShellQuote(LADDER_SOURCE_DIR "/configs/slurm/paper-array.sbatch"))
                .exit_code,
            0);
  std::vector<std::string> parts;
  parts.reserve(3);
  for (int task = 0; task < 3; ++task) {
    parts.push_back((out_dir / ("paper-" + std::to_string(task) + "-of-3.db")).string());
  }
  EXPECT_EQ(StoredRuns(parts[1]), 10);
  const std::string merged = Fresh("slurm-merged.db");
  const CliResult m = Ladder({"merge", merged, parts[0], parts[1], parts[2]});
  ASSERT_EQ(m.exit_code, 0) << m.err;
  ExpectSameRuns(single, merged);
}

TEST(Shards, MergeRefusesMixedConfigsAndRepeatedShardsAndSaysWhatIsMissing) {
  const std::string config = WriteFile("small.toml", kSmall);
  std::vector<std::string> parts;
  for (int i = 0; i < 2; ++i) {
    parts.push_back(Fresh("half" + std::to_string(i) + ".db"));
    ASSERT_EQ(Ladder({"run", config, "--db", parts[i], "-q", "--shard", std::to_string(i) + "/2"})
                  .exit_code,
              0);
  }
  const std::string other = Fresh("other.db");
  ASSERT_EQ(Ladder({"run", config, "--db", other, "-q", "--shard", "1/2", "--set", "world.k=5"})
                .exit_code,
            0);
  const std::string copy = (Dir() / "half0-copy.db").string();
  fs::copy_file(parts[0], copy, fs::copy_options::overwrite_existing);
  const std::string out = Fresh("refused.db");
  CliResult r = Ladder({"merge", out, parts[0], other});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("of another config"), std::string::npos) << r.err;
  r = Ladder({"merge", out, parts[0], copy});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("are both shard 0/2"), std::string::npos) << r.err;
  r = Ladder({"merge", out, parts[0], parts[0]});
  EXPECT_EQ(r.exit_code, 2);
  r = Ladder({"merge", out, parts[0], (Dir() / "nowhere.db").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("does not exist"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out)) << "a refused merge leaves no new file behind";
  r = Ladder({"merge", parts[1], parts[0], parts[1]});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("is also an input"), std::string::npos) << r.err;
  // One half only: merged, marked partial, and the missing points are named on stderr.
  r = Ladder({"merge", out, parts[0]});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("15 of the 30 points are in none of the inputs"), std::string::npos)
      << r.err;
  EXPECT_EQ(QueryRows(out, "SELECT status FROM experiments")[0], "partial");
  // Merging into an existing DB adds an experiment and leaves the first one as it was.
  const std::vector<std::string> first = QueryRows(out, kRunRows);
  r = Ladder({"merge", out, parts[0], parts[1]});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(QueryRows(out, "SELECT id, status FROM experiments ORDER BY id"),
            (std::vector<std::string>{"1|partial", "2|done"}));
  EXPECT_EQ(QueryRows(out, std::string(kRunRows).replace(std::string(kRunRows).find("FROM runs"), 9,
                                                         "FROM runs WHERE experiment_id = 1")),
            first);
}

TEST(Shards, BadShardFlagsAreRefused) {
  const std::string config = WriteFile("small.toml", kSmall);
  for (const char* bad : {"3/3", "1", "a/b", "0/0", "-1/2", "1/2/3", ""}) {
    const CliResult r = Ladder({"run", config, "--db", Fresh("bad-shard.db"), "--shard", bad});
    EXPECT_EQ(r.exit_code, 2) << bad;
    EXPECT_NE(r.err.find("--shard"), std::string::npos) << bad << ": " << r.err;
  }
}

TEST(DbFaults, ALockedDbFailsAfterABoundedWaitAndKeepsItsRows) {
  const std::string config = WriteFile("small.toml", kSmall);
  const std::string db = Fresh("locked.db");
  ASSERT_EQ(Ladder({"run", config, "--db", db, "-q"}).exit_code, 0);
  sqlite3* h = nullptr;
  ASSERT_EQ(sqlite3_open(db.c_str(), &h), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(h, "BEGIN EXCLUSIVE", nullptr, nullptr, nullptr), SQLITE_OK);
  const CliResult r = Ladder({"run", config, "--db", db, "-q"}, "LADDER_DB_TIMEOUT_MS=300");
  sqlite3_exec(h, "ROLLBACK", nullptr, nullptr, nullptr);
  sqlite3_close(h);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("locked by another process (waited 0.3 s)"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(QueryRows(db, "SELECT count(*) FROM experiments")[0], "1");
  EXPECT_EQ(StoredRuns(db), 30);
}

TEST(DbFaults, AFullDiskStopsTheSweepClearlyAndWhatWasStoredStaysIntact) {
  const std::string config = WriteFile("small.toml", kSmall);
  const std::string db = Fresh("full.db");
  ASSERT_EQ(Ladder({"run", config, "--db", db, "-q"}).exit_code, 0);
  const std::vector<std::string> before = QueryRows(db, kRunRows);
  // A file-size limit of 1 MB stands in for a full disk; recording every run of a long sweep
  // needs far more.
  const std::string script = "ulimit -f 1024; " + ShellQuote(LADDER_CLI) + " run " +
                             ShellQuote(WriteFile("long.toml", kLong)) + " --db " + ShellQuote(db) +
                             " -q --set 'run.record=\"all\"'";
  const CliResult r = Shell(script);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  // SQLite reports it as a full disk or as a failed write, depending on where the limit falls.
  EXPECT_TRUE(r.err.find("the disk is full") != std::string::npos ||
              r.err.find("the disk may be full") != std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("--resume: what was stored is intact"), std::string::npos) << r.err;
  EXPECT_EQ(QueryRows(db, "PRAGMA integrity_check"), std::vector<std::string>{"ok"});
  EXPECT_EQ(QueryRows(db, std::string(kRunRows).replace(std::string(kRunRows).find("FROM runs"), 9,
                                                        "FROM runs WHERE experiment_id = 1")),
            before);
}

TEST(DbFaults, AFolderThatIsNotWritableIsRefused) {
  const std::string config = WriteFile("small.toml", kSmall);
  const fs::path folder = Dir() / "read-only";
  fs::create_directories(folder);
  fs::permissions(folder, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                              fs::perms::group_exec | fs::perms::others_read |
                              fs::perms::others_exec);
  const std::string db = (folder / "x.db").string();
  std::string command =
      ShellQuote(LADDER_CLI) + " run " + ShellQuote(config) + " --db " + ShellQuote(db);
  if (geteuid() == 0) {
    // Permissions do not bind root: run as an unprivileged user.
    if (Shell("command -v setpriv").exit_code != 0) GTEST_SKIP() << "setpriv is missing";
    fs::permissions(Dir(), fs::perms::others_read | fs::perms::others_exec, fs::perm_options::add);
    command = "setpriv --reuid=65534 --regid=65534 --clear-groups " + command;
  }
  const CliResult r = Shell(command);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("check that the folder is writable"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(db));
}

}  // namespace
}  // namespace ladder
