// Sweeps must not lose finished work, through the real CLI: a slow point does not keep the points
// that finished from the DB (they are there within about a second, and survive kill -9); SIGTERM
// and Ctrl-C stop a long run within two seconds, storing what is finished; a plugin that never
// returns gives way to a second signal; a plugin that calls exit() leaves the experiment
// `interrupted` with its rows, and the message names the point; run.max_wall_s ends a run as
// `timeout`.
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <optional>
#include <sstream>
#include <thread>

#include "cli_runner.h"
#include "sqlite_rows.h"

namespace ladder {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using testing::CliResult;
using testing::QueryRows;

// Bounds for what the sanitizers slow down (process start, plugin loading, exit); the promises
// themselves (a second, two seconds) are checked with these margins.
#ifdef LADDER_SANITIZED_BUILD
constexpr double kSlack = 3.0;
#else
constexpr double kSlack = 1.0;
#endif

fs::path Dir() {
  return testing::ScratchDir(::testing::TempDir(), "ladder-durability");
}

std::string Fresh(const std::string& name) {
  return testing::FreshDbPath(Dir().string(), name);
}

std::string WriteFile(const std::string& name, const std::string& text) {
  return testing::WriteTextFile(Dir().string(), name, text);
}

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

// Rows stored in `db`, or -1 while it has no runs table yet (the file may not even exist).
int StoredRuns(const std::string& db) {
  if (!fs::exists(db)) return -1;
  sqlite3* h = nullptr;
  int count = -1;
  if (sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(h, "SELECT count(*) FROM runs", -1, &s, nullptr) == SQLITE_OK &&
        sqlite3_step(s) == SQLITE_ROW) {
      count = sqlite3_column_int(s, 0);
    }
    sqlite3_finalize(s);
  }
  sqlite3_close(h);
  return count;
}

// Waits (polling every 20 ms) until `done` holds or `limit_s` has passed; whether it held.
bool WaitUntil(const std::function<bool()>& done, double limit_s) {
  const auto started = Clock::now();
  while (!done()) {
    if (Seconds(started) > limit_s) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

// `ladder ARGS` started in the background, stdout and stderr into files; killed with SIGKILL if
// still running when the test ends.
class Background {
 public:
  explicit Background(const std::vector<std::string>& args) {
    out_ = Fresh("background-out.txt");
    err_ = Fresh("background-err.txt");
    std::vector<std::string> argv = {LADDER_CLI};
    argv.insert(argv.end(), args.begin(), args.end());
    // The child must not write out what this process still has buffered.
    std::cout.flush();
    std::fflush(nullptr);
    pid_ = fork();
    if (pid_ == 0) {
      std::vector<char*> raw;
      raw.reserve(argv.size() + 1);
      for (std::string& a : argv) raw.push_back(a.data());
      raw.push_back(nullptr);
      if (!freopen("/dev/null", "r", stdin) || !freopen(out_.c_str(), "w", stdout) ||
          !freopen(err_.c_str(), "w", stderr)) {
        _exit(99);
      }
      execv(raw[0], raw.data());
      _exit(98);
    }
    started_ = Clock::now();
  }
  ~Background() {
    if (!exit_code_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  Background(const Background&) = delete;
  Background& operator=(const Background&) = delete;

  void Signal(int signal) const { kill(pid_, signal); }
  /// The exit code (128 + signal when killed), once it has ended, within `limit_s`.
  std::optional<int> Wait(double limit_s) {
    WaitUntil([&] { return Poll(); }, limit_s);
    return exit_code_;
  }
  bool Running() { return !Poll(); }
  double SecondsSinceStart() const { return Seconds(started_); }
  std::string Err() const { return testing::ReadWholeFile(err_); }
  std::string Out() const { return testing::ReadWholeFile(out_); }

 private:
  bool Poll() {
    if (exit_code_) return true;
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) != pid_) return false;
    exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return true;
  }
  pid_t pid_ = -1;
  std::string out_, err_;
  Clock::time_point started_;
  std::optional<int> exit_code_;
};

// Item 1's sweep: ALG1 on the paper's 720 instances of L = 200..1600 and alpha = 1..90, then one
// instance with max_speed = 1e-6 that needs 2e8 steps (max_steps = 1e9), far longer than the rest.
std::string FastThenSlow(bool with_slow) {
  std::ostringstream s;
  s << "name = \"fast-then-slow\"\n[world]\nplugin = \"ideal_spring\"\n[controller]\nplugin = "
       "\"alg1\"\n[instance]\nL = 200\nalpha_deg = 1\n[run]\nmax_steps = 1000000000\n[sweep]\n"
       "instance = [\n";
  for (int L = 200; L <= 1600; L += 200) {
    for (int alpha = 1; alpha <= 90; ++alpha) {
      s << "  { L = " << L << ", alpha_deg = " << alpha << " },\n";
    }
  }
  if (with_slow) s << "  { L = 200, alpha_deg = 1, max_speed = 1e-6 },\n";
  s << "]\n";
  return s.str();
}

TEST(Durability, FinishedPointsAreStoredWithinASecondWhileASlowPointRunsAndSurviveKillNine) {
  const std::string db = Fresh("fast-then-slow.db");
  Background sweep(
      {"run", WriteFile("slow.toml", FastThenSlow(true)), "--db", db, "--threads", "2", "-q"});
  // Promised: a finished point is stored within about a second. So from the first row on, the
  // count of stored rows grows at least once a second (plus slack) until the 720 fast points are
  // all there; before, no row was stored until the slow point ended.
  int last_count = 0;
  double last_change_s = 0.0, longest_wait_s = 0.0;
  const bool stored = WaitUntil(
      [&] {
        const int count = StoredRuns(db);
        const double now_s = sweep.SecondsSinceStart();
        if (count > last_count) {
          if (last_count > 0) longest_wait_s = std::max(longest_wait_s, now_s - last_change_s);
          last_count = count;
          last_change_s = now_s;
        }
        return count >= 720 || !sweep.Running();
      },
      300);
  ASSERT_TRUE(stored);
  ASSERT_TRUE(sweep.Running()) << "the slow point ended; it should take far longer: "
                               << sweep.Err();
  EXPECT_EQ(StoredRuns(db), 720);
  EXPECT_LE(longest_wait_s, 1.0 + 0.5 * kSlack) << "between two commits";
  std::cout << "the 720 fast points stored " << last_change_s
            << " s after the start; longest wait between commits " << longest_wait_s << " s\n";

  sweep.Signal(SIGKILL);
  ASSERT_EQ(sweep.Wait(30), 128 + SIGKILL);
  EXPECT_EQ(QueryRows(db, "PRAGMA integrity_check"), std::vector<std::string>{"ok"});
  EXPECT_EQ(QueryRows(db, "SELECT status FROM experiments"), std::vector<std::string>{"running"});
  // Exactly the fast points, each once, every one reached.
  EXPECT_EQ(QueryRows(db,
                      "SELECT count(DISTINCT point_index), min(point_index), "
                      "max(point_index), sum(status = 'reached') FROM runs"),
            std::vector<std::string>{"720|0|719|720"});
}

// Fixture plugins: the kinematic world and the stubborn controller (slow, hanging or exit()ing on
// demand); `first` and `last` are stubborn controllers around 40 fast go_to_goal points.
std::string StubbornSweep(const std::string& first, const std::string& last = "") {
  std::ostringstream s;
  s << "name = \"stubborn\"\n[world]\nplugin = \"kinematic\"\n[controller]\nplugin = "
       "\"go_to_goal\"\n[instance]\nL = 200\nalpha_deg = 10\n[sweep]\ncontroller = [\n";
  if (!first.empty()) s << "  { plugin = \"stubborn\", " << first << " },\n";
  for (int i = 0; i < 40; ++i)
    s << "  { plugin = \"go_to_goal\", gain = " << 0.5 + i / 80.0 << " },\n";
  if (!last.empty()) s << "  { plugin = \"stubborn\", " << last << " },\n";
  s << "]\n";
  return s.str();
}

std::vector<std::string> FixtureRun(const std::string& config, const std::string& db,
                                    const std::vector<std::string>& more = {}) {
  std::vector<std::string> args = {
      "--plugin-path", std::string(LADDER_FIXTURE_ROOT) + "/plugins", "run", config, "--db", db};
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

// A run of 2000 steps that sleeps 20 ms in each robot's every step: 80 s.
constexpr const char* kLongRun = "sleep_ms = 20";

TEST(Durability, SigtermAndCtrlCStopALongRunWithinTwoSecondsAndStoreWhatIsFinished) {
  for (const int signal : {SIGTERM, SIGINT}) {
    SCOPED_TRACE(signal == SIGTERM ? "SIGTERM" : "SIGINT");
    const std::string db = Fresh("long-run.db");
    // The slow point comes first: the 40 after it finish while it runs, and must not wait for it.
    const std::string config =
        WriteFile("long-run.toml", StubbornSweep(kLongRun) + "[run]\nmax_steps = 1000000\n");
    Background sweep(FixtureRun(config, db, {"--threads", "2", "--set", "instance.max_speed=0.1"}));
    ASSERT_TRUE(
        WaitUntil([&] { return StoredRuns(db) >= 40 || !sweep.Running(); }, 5.0 + 2.0 * kSlack))
        << "the 40 fast points were not stored while the slow first point ran";
    ASSERT_TRUE(sweep.Running()) << sweep.Err();
    const auto signalled = Clock::now();
    sweep.Signal(signal);
    const std::optional<int> code = sweep.Wait(60);
    const double stop_s = Seconds(signalled);
    ASSERT_TRUE(code.has_value()) << "still running 60 s after the signal";
    EXPECT_EQ(*code, 128 + signal) << sweep.Err();
    EXPECT_LE(stop_s, 2.0 * kSlack) << "promised: within 2 s";
    std::cout << "stopped " << stop_s << " s after the signal\n";
    EXPECT_NE(sweep.Err().find("the 40 runs finished so far are stored and the experiment is "
                               "marked interrupted (continue it with --resume)"),
              std::string::npos)
        << sweep.Err();
    EXPECT_NE(sweep.Out().find("wrote 40 runs"), std::string::npos) << sweep.Out();
    EXPECT_EQ(QueryRows(db, "SELECT status FROM experiments"),
              std::vector<std::string>{"interrupted"});
    // The run in flight is not stored: --resume runs it again.
    EXPECT_EQ(QueryRows(db,
                        "SELECT count(DISTINCT point_index), min(point_index), "
                        "max(point_index) FROM runs"),
              std::vector<std::string>{"40|1|40"});
  }
}

TEST(Durability, ASecondSignalStoresWhatIsFinishedAndExitsWhileAPluginNeverReturns) {
  const std::string db = Fresh("hang.db");
  const std::string config = WriteFile("hang.toml", StubbornSweep("hang_at = 5"));
  Background sweep(FixtureRun(config, db, {"--threads", "2"}));
  ASSERT_TRUE(
      WaitUntil([&] { return StoredRuns(db) >= 40 || !sweep.Running(); }, 5.0 + 2.0 * kSlack));
  ASSERT_TRUE(sweep.Running()) << sweep.Err();
  sweep.Signal(SIGTERM);
  // The plugin never returns, so the first signal cannot end the run; after a second, stderr
  // says what to do.
  ASSERT_TRUE(WaitUntil(
      [&] {
        return sweep.Err().find("send the signal again") != std::string::npos || !sweep.Running();
      },
      30));
  ASSERT_TRUE(sweep.Running()) << sweep.Err();
  EXPECT_NE(sweep.Err().find(
                "waiting for the run of point 0 (controller={hang_at = 5, plugin = \"stubborn\"})"),
            std::string::npos)
      << sweep.Err();
  const auto signalled = Clock::now();
  sweep.Signal(SIGINT);
  const std::optional<int> code = sweep.Wait(30);
  const double stop_s = Seconds(signalled);
  ASSERT_TRUE(code.has_value()) << "a second signal did not end the process: " << sweep.Err();
  EXPECT_EQ(*code, 128 + SIGTERM) << "the first signal gives the exit code: " << sweep.Err();
  EXPECT_LE(stop_s, 2.0 * kSlack);
  EXPECT_NE(sweep.Err().find("ladder: stopped at once by a second signal: the 40 runs finished so "
                             "far are stored and the experiment is marked interrupted; the run of "
                             "point 0 (controller={hang_at = 5, plugin = \"stubborn\"}) was "
                             "abandoned (continue it with --resume)"),
            std::string::npos)
      << sweep.Err();
  EXPECT_EQ(QueryRows(db, "SELECT status FROM experiments"),
            std::vector<std::string>{"interrupted"});
  EXPECT_EQ(QueryRows(db, "SELECT count(*), min(point_index) FROM runs"),
            std::vector<std::string>{"40|1"});
  EXPECT_EQ(QueryRows(db, "PRAGMA integrity_check"), std::vector<std::string>{"ok"});
}

TEST(Durability, APluginThatCallsExitLeavesTheExperimentInterruptedAndTheMessageNamesThePoint) {
  const std::string db = Fresh("exit.db");
  // exit(0): the worst case, which used to end the process with 0, no summary and the
  // experiment `running`.
  const std::string config = WriteFile("exit.toml", StubbornSweep("", "exit_at = 3"));
  const CliResult r = testing::RunProgram(LADDER_CLI, FixtureRun(config, db, {"--threads", "1"}));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("ladder: error: a plugin ended the process (it called exit()) while running "
                       "point 40 (controller={exit_at = 3, plugin = \"stubborn\"}); the 40 runs "
                       "finished so far are stored and the experiment is marked interrupted"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("then continue with --resume"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(QueryRows(db, "SELECT status FROM experiments"),
            std::vector<std::string>{"interrupted"});
  EXPECT_EQ(QueryRows(db, "SELECT count(*), min(point_index), max(point_index) FROM runs"),
            std::vector<std::string>{"40|0|39"});
}

TEST(Durability, MaxWallSEndsARunAsTimeoutWithAMessage) {
  // 200 steps of 2 x 5 ms: about 2 s, stopped at 0.3 s; the fast points are not affected.
  const std::string config =
      WriteFile("wall.toml", StubbornSweep("sleep_ms = 5") + "[run]\nmax_wall_s = 0.3\n");
  const std::string db = Fresh("wall.db");
  const CliResult r = testing::RunProgram(LADDER_CLI, FixtureRun(config, db, {"--json"}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(QueryRows(db, "SELECT status, count(*) FROM runs GROUP BY status ORDER BY status"),
            (std::vector<std::string>{"reached|40", "timeout|1"}));
  EXPECT_EQ(QueryRows(db,
                      "SELECT point_index, steps > 0 AND steps < 200, wall_us >= 300000, error "
                      "LIKE 'the run took longer than run.max_wall_s = 0.3 s and was stopped "
                      "after % steps; raise run.max_wall_s, or set it to 0 for no limit' "
                      "FROM runs WHERE status = 'timeout'"),
            std::vector<std::string>{"0|1|1|1"});
  EXPECT_EQ(QueryRows(db,
                      "SELECT count(*) FROM runs WHERE params_json LIKE "
                      "'%\"max_wall_s\":0.3%'"),
            std::vector<std::string>{"41"});

  // One printed run: the same status and message, exit code 0 as for any timeout.
  const std::string one = WriteFile(
      "wall-one.toml",
      "[world]\nplugin = \"kinematic\"\n[controller]\nplugin = \"stubborn\"\nsleep_ms = 5\n"
      "[instance]\nL = 200\nalpha_deg = 10\n[run]\nmax_wall_s = 0.3\n");
  const CliResult single = testing::RunProgram(
      LADDER_CLI,
      {"--plugin-path", std::string(LADDER_FIXTURE_ROOT) + "/plugins", "run", one, "-q"});
  EXPECT_EQ(single.exit_code, 0) << single.err;
  EXPECT_NE(single.out.find("status         timeout"), std::string::npos) << single.out;
  EXPECT_NE(single.out.find("the run took longer than run.max_wall_s = 0.3 s"), std::string::npos)
      << single.out;
}

}  // namespace
}  // namespace ladder
