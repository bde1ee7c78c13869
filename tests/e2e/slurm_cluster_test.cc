// configs/slurm/paper-array.sbatch on a real one-node Slurm cluster started by the test on this
// machine: Debian's munged, slurmctld and slurmd, configured in a scratch folder (their own munge
// key and socket, ports, state and spool folders), so nothing of the machine's own setup is used
// or changed. The array's shards, merged by a job that waits for them (afterok, as
// docs/results-db.md shows), equal the single-process run row for row; a failed task is seen as
// failed and its merge never starts. Skipped, with the reason, without root or without the
// packages (scripts/deps installs them). When a test ends, whatever its outcome, its jobs are
// cancelled and its daemons stopped; if the test process is killed, they are killed after it.
#include <arpa/inet.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli_runner.h"
#include "sqlite_rows.h"

namespace ladder {
namespace {

namespace fs = std::filesystem;
using std::chrono::seconds;
using testing::CliResult;
using testing::QueryRows;
using testing::ShellQuote;

const char* const kScript = LADDER_SOURCE_DIR "/configs/slurm/paper-array.sbatch";
// A shipped sweep of 2160 points, some recorded (trajectories and optimal motions): under a
// second on one thread, a few seconds under the sanitizers. Given as the script's documentation
// says: relative to the project folder.
const char* const kConfig = "configs/alg3.toml";

// Every run of a DB except its id, experiment, wall-clock time and host, in point order (as
// Shards.TheSlurmArrayScriptRunsShardsThatMergeIntoTheSingleRun compares them).
const char* const kRunRows =
    "SELECT point_index, point_key, controller, world, solver, L, alpha_deg, beta_deg, "
    "params_json, status, steps, reached, optimal_time, ratio, max_sigma, mean_sigma, "
    "path_length_a, path_length_b, error FROM runs ORDER BY point_index";
const char* const kTrajectoryRows =
    "SELECT r.point_index, t.t, t.ax, t.ay, t.bx, t.by, t.eax, t.eay, t.ebx, t.eby, t.sigma_a, "
    "t.sigma_b FROM trajectories t JOIN runs r ON r.id = t.run_id ORDER BY r.point_index, t.t";
const char* const kOptimalRows =
    "SELECT r.point_index, o.t, o.ax, o.ay, o.bx, o.by FROM optimal_trajectories o "
    "JOIN runs r ON r.id = o.run_id ORDER BY r.point_index, o.t";

// Expects the rows of `sql` in `db` to be those in `expected_db`, in order; on a difference, says
// where it is rather than printing thousands of rows.
void ExpectSameRows(const std::string& expected_db, const std::string& db, const char* sql) {
  const std::vector<std::string> expected = QueryRows(expected_db, sql);
  const std::vector<std::string> got = QueryRows(db, sql);
  EXPECT_EQ(got.size(), expected.size()) << "rows of " << sql;
  const auto [e, g] = std::mismatch(expected.begin(), expected.end(), got.begin(), got.end());
  if (e != expected.end() || g != got.end()) {
    ADD_FAILURE() << "first difference at row " << (e - expected.begin()) << " of " << sql
                  << "\n  expected: " << (e != expected.end() ? *e : "(no row)")
                  << "\n  got:      " << (g != got.end() ? *g : "(no row)");
  }
}

CliResult Shell(const std::string& script) {
  return testing::RunProgram("/bin/sh", {"-c", script});
}

// A Slurm client command, bounded in time: a controller that does not answer fails the command
// rather than hanging the test.
CliResult Client(const std::string& program, const std::vector<std::string>& args) {
  std::vector<std::string> bounded = {"30", program};
  bounded.insert(bounded.end(), args.begin(), args.end());
  return testing::RunProgram("timeout", bounded);
}

// Polls `done` every 0.2 s until it is true or `limit` has passed; says which.
bool WaitFor(const std::function<bool()>& done, seconds limit) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (!done()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  return true;
}

// Why a cluster cannot be started here, or "" if it can.
std::string WhyNoCluster() {
  if (geteuid() != 0) return "a one-node Slurm cluster needs root (slurmd runs jobs as their user)";
  for (const char* program :
       {"munged", "slurmctld", "slurmd", "sbatch", "squeue", "sinfo", "scontrol", "scancel"}) {
    if (Shell(std::string("command -v ") + program + " >/dev/null").exit_code != 0) {
      return std::string(program) +
             " is not on the PATH (scripts/deps installs munge, slurmctld, slurmd and "
             "slurm-client)";
    }
  }
  if (Shell("command -v timeout >/dev/null").exit_code != 0) return "timeout(1) is missing";
  return "";
}

// A free TCP port on this machine (the kernel's choice, released at once for the daemon to take).
int FreePort() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return -1;
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t size = sizeof address;
  int port = -1;
  if (bind(fd, reinterpret_cast<sockaddr*>(&address), size) == 0 &&
      getsockname(fd, reinterpret_cast<sockaddr*>(&address), &size) == 0) {
    port = ntohs(address.sin_port);
  }
  close(fd);
  return port;
}

// Kills (SIGKILL) every process but this one whose environment has `variable`, e.g.
// "SLURM_CONF=<scratch>/slurm.conf": what a cluster of this test left, the job steps slurmd
// started (slurmstepd detaches from it, and outlives it) and their jobs. Returns how many.
int KillProcessesWith(const std::string& variable) {
  int killed = 0;
  std::error_code ec;
  for (const fs::directory_entry& entry : fs::directory_iterator("/proc", ec)) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const pid_t pid = std::stoi(name);
    if (pid == getpid()) continue;
    const std::string environment = testing::ReadWholeFile(entry.path().string() + "/environ");
    std::istringstream entries(environment);
    for (std::string e; std::getline(entries, e, '\0');) {
      if (e == variable) {
        killed += kill(pid, SIGKILL) == 0 ? 1 : 0;
        break;
      }
    }
  }
  return killed;
}

// Starts a watchdog for when this process is killed (at ctest's timeout, say) and no destructor
// runs: the daemons die with it (Daemon), but job steps already started would stay. The watchdog
// is outside this process's tree (ctest kills that tree), waits until this process has ended,
// however it ended, and then kills what still has `variable` in its environment.
void StartWatchdog(const std::string& variable) {
  int fds[2];
  // The write end stays open in this process only (close-on-exec), until it ends.
  if (pipe2(fds, O_CLOEXEC) != 0) return;
  const pid_t child = fork();
  if (child == 0) {
    if (fork() != 0) _exit(0);  // the grandchild, a child of init from now on
    setsid();
    close(fds[1]);
    const int null = open("/dev/null", O_RDWR);
    for (int fd : {STDIN_FILENO, STDOUT_FILENO, STDERR_FILENO}) dup2(null, fd);
    char byte = 0;
    while (read(fds[0], &byte, 1) < 0 && errno == EINTR) {
    }
    KillProcessesWith(variable);
    _exit(0);
  }
  close(fds[0]);
  if (child > 0) waitpid(child, nullptr, 0);
}

// A daemon run in the foreground as a child of this process, its output in `log`. It gets SIGKILL
// if this process dies first (a test killed at ctest's timeout leaves no daemon running); Stop(),
// or the destructor, ends it with SIGTERM, then SIGKILL after 10 s.
class Daemon {
 public:
  Daemon(std::string name, const std::vector<std::string>& argv, std::string log)
      : name_(std::move(name)), log_(std::move(log)) {
    std::vector<char*> args;
    args.reserve(argv.size() + 1);
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    const int out = open(log_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    const int in = open("/dev/null", O_RDONLY | O_CLOEXEC);
    const pid_t parent = getpid();
    pid_ = fork();
    if (pid_ == 0) {
      // Only async-signal-safe calls from here to exec.
      prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (getppid() != parent) _exit(127);
      dup2(in, STDIN_FILENO);
      dup2(out, STDOUT_FILENO);
      dup2(out, STDERR_FILENO);
      execvp(args[0], args.data());
      _exit(127);
    }
    close(out);
    close(in);
  }
  Daemon(const Daemon&) = delete;
  Daemon& operator=(const Daemon&) = delete;
  ~Daemon() { Stop(); }

  const std::string& name() const { return name_; }
  const std::string& log() const { return log_; }

  // Whether it is still running; if it ended, `ended` says how.
  bool Running() {
    if (pid_ <= 0) return false;
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == 0) return true;
    ended_ = WIFEXITED(status) ? "exited with " + std::to_string(WEXITSTATUS(status))
                               : "killed by signal " + std::to_string(WTERMSIG(status));
    pid_ = -1;
    return false;
  }
  const std::string& ended() const { return ended_; }

  void Stop() {
    if (!Running()) return;
    kill(pid_, SIGTERM);
    if (!WaitFor([this] { return !Running(); }, seconds(10))) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
      pid_ = -1;
    }
  }

 private:
  std::string name_, log_;
  pid_t pid_ = -1;
  std::string ended_;
};

// The state and exit code of each task (or job) of a Slurm job, from `scontrol show job -o`,
// keyed by array task id ("" for a job that is not an array; "0-2" for tasks not started yet).
struct TaskState {
  std::string state, exit_code, reason;
};
std::map<std::string, TaskState> JobStates(const std::string& job) {
  std::map<std::string, TaskState> states;
  const CliResult r = Client("scontrol", {"show", "job", "-o", job});
  std::istringstream lines(r.out);
  for (std::string line; std::getline(lines, line);) {
    std::map<std::string, std::string> field;
    std::istringstream words(line);
    for (std::string word; words >> word;) {
      if (const auto eq = word.find('='); eq != std::string::npos) {
        field[word.substr(0, eq)] = word.substr(eq + 1);
      }
    }
    if (field.count("JobState") == 0) continue;
    states[field["ArrayTaskId"]] = {field["JobState"], field["ExitCode"], field["Reason"]};
  }
  return states;
}

// A one-node cluster in a scratch folder: munged, slurmctld and slurmd with their own key,
// socket, ports and folders. Its clients (sbatch, squeue, ...) find it through SLURM_CONF, set in
// this process's environment, which the jobs inherit too. The destructor cancels the jobs still
// known and stops the daemons.
class Cluster {
 public:
  explicit Cluster(const fs::path& dir) : dir_(dir) {}
  Cluster(const Cluster&) = delete;
  Cluster& operator=(const Cluster&) = delete;

  ~Cluster() {
    if (!jobs_.empty() && controller_ && controller_->Running()) {
      std::vector<std::string> args = {"--quiet"};
      args.insert(args.end(), jobs_.begin(), jobs_.end());
      Client("scancel", args);
      WaitFor([this] { return Idle(); }, seconds(20));
    }
    if (::testing::Test::HasFailure()) PrintLogs();
    // The node first, then the controller, then the authentication both use.
    for (Daemon* d : {node_.get(), controller_.get(), munge_.get()}) {
      if (d != nullptr) d->Stop();
    }
    if (!conf_.empty()) {
      if (const int left = KillProcessesWith("SLURM_CONF=" + conf_); left > 0) {
        std::cout << "killed " << left << " processes the cluster left (job steps)\n";
      }
    }
  }

  // Starts the three daemons and waits (at most 30 s) for the node to be idle. Fails the test
  // and returns false if any of them does not come up.
  bool Start() {
    // munged wants the folders on its socket's path searchable by everyone.
    const fs::perms searchable = fs::perms::owner_all | fs::perms::group_read |
                                 fs::perms::group_exec | fs::perms::others_read |
                                 fs::perms::others_exec;
    fs::permissions(dir_, searchable);
    for (const char* sub : {"munge", "state", "spool"}) fs::create_directories(dir_ / sub);
    fs::permissions(dir_ / "munge", searchable);
    const std::string key = (dir_ / "munge" / "munge.key").string();
    const std::string socket = (dir_ / "munge" / "munge.socket").string();
    if (Shell("dd if=/dev/urandom of=" + ShellQuote(key) + " bs=1024 count=1 2>/dev/null && " +
              "chmod 0400 " + ShellQuote(key))
            .exit_code != 0) {
      ADD_FAILURE() << "cannot write a munge key in " << dir_;
      return false;
    }
    // --force: run even where munged finds the scratch folder's path less safe than it would like
    // (a TMPDIR writable by a group, say); the key is this test's own.
    munge_ = std::make_unique<Daemon>(
        "munged",
        std::vector<std::string>{"munged", "--foreground", "--force", "--socket=" + socket,
                                 "--key-file=" + key,
                                 "--pid-file=" + (dir_ / "munge" / "munged.pid").string(),
                                 "--log-file=" + (dir_ / "munge" / "munged.log").string(),
                                 "--seed-file=" + (dir_ / "munge" / "munged.seed").string()},
        (dir_ / "munged.out").string());
    if (!WaitFor([&] { return fs::exists(socket) || !munge_->Running(); }, seconds(10)) ||
        !munge_->Running()) {
      ADD_FAILURE() << "munged did not start" << (munge_->Running() ? "" : ": " + munge_->ended());
      return false;
    }

    char name[256] = {};
    gethostname(name, sizeof name - 1);
    // slurmctld only runs on the host named SlurmctldHost, by its short name; addresses are
    // given, so that nothing depends on resolving the name.
    host_ = std::string(name).substr(0, std::string(name).find('.'));
    const int controller_port = FreePort();
    int node_port = FreePort();
    while (node_port == controller_port) node_port = FreePort();
    const int cpus = static_cast<int>(std::max(1U, std::thread::hardware_concurrency()));
    std::ostringstream conf;
    conf << "ClusterName=ladder-test\n"
         << "SlurmctldHost=" << host_ << "(127.0.0.1)\n"
         << "SlurmctldPort=" << controller_port << "\n"
         << "SlurmdPort=" << node_port << "\n"
         << "SlurmUser=root\n"
         << "SlurmdUser=root\n"
         << "AuthType=auth/munge\n"
         << "CredType=cred/munge\n"
         << "AuthInfo=socket=" << socket << "\n"
         << "StateSaveLocation=" << (dir_ / "state").string() << "\n"
         << "SlurmdSpoolDir=" << (dir_ / "spool").string() << "\n"
         << "SlurmctldPidFile=" << (dir_ / "slurmctld.pid").string() << "\n"
         << "SlurmdPidFile=" << (dir_ / "slurmd.pid").string()
         << "\n"
         // No cgroups, no accounting database: what a machine without systemd has.
         << "ProctrackType=proctrack/linuxproc\n"
         << "TaskPlugin=task/none\n"
         << "JobAcctGatherType=jobacct_gather/none\n"
         << "AccountingStorageType=accounting_storage/none\n"
         << "JobCompType=jobcomp/none\n"
         << "MpiDefault=none\n"
         << "SwitchType=switch/none\n"
         // Several tasks share the node's CPUs, one each.
         << "SelectType=select/cons_tres\n"
         << "SelectTypeParameters=CR_CPU\n"
         // The node as configured here, whatever its sockets and cores are.
         << "SlurmdParameters=config_overrides\n"
         << "ReturnToService=2\n"
         // Finished jobs stay known (scontrol show job) for 10 minutes.
         << "MinJobAge=600\n"
         << "NodeName=" << host_ << " NodeAddr=127.0.0.1 CPUs=" << cpus
         << " RealMemory=1000 State=UNKNOWN\n"
         << "PartitionName=test Nodes=" << host_ << " Default=YES MaxTime=INFINITE State=UP\n";
    const std::string conf_file = testing::WriteTextFile(dir_.string(), "slurm.conf", conf.str());
    conf_ = conf_file;
    StartWatchdog("SLURM_CONF=" + conf_);
    setenv("SLURM_CONF", conf_file.c_str(), 1);
    controller_ = std::make_unique<Daemon>("slurmctld", std::vector<std::string>{"slurmctld", "-D"},
                                           (dir_ / "slurmctld.out").string());
    node_ =
        std::make_unique<Daemon>("slurmd", std::vector<std::string>{"slurmd", "-D", "-N", host_},
                                 (dir_ / "slurmd.out").string());
    std::string state;
    const bool idle = WaitFor(
        [&] {
          if (!controller_->Running() || !node_->Running()) return true;
          state = Client("sinfo", {"-h", "-N", "-n", host_, "-o", "%T"}).out;
          return state == "idle\n";
        },
        seconds(30));
    if (const std::string stopped = Stopped(); !stopped.empty()) {
      ADD_FAILURE() << stopped << " while the cluster started";
      return false;
    }
    if (!idle) {
      ADD_FAILURE() << "the node is not idle after 30 s (sinfo says '" << state << "')";
      return false;
    }
    return true;
  }

  // Submits `sbatch ARGS`; returns the job id, or "" (and fails the test).
  std::string Submit(const std::vector<std::string>& args) {
    std::vector<std::string> all = {"--parsable"};
    all.insert(all.end(), args.begin(), args.end());
    const CliResult r = Client("sbatch", all);
    std::string id = r.out.substr(0, r.out.find_first_of(";\n"));
    if (r.exit_code != 0 || id.empty()) {
      ADD_FAILURE() << "sbatch failed (" << r.exit_code << "): " << r.err;
      return "";
    }
    jobs_.push_back(id);
    return id;
  }

  // Whether none of the jobs submitted is pending, running or completing.
  bool Idle() {
    std::string ids;
    for (const std::string& j : jobs_) ids += (ids.empty() ? "" : ",") + j;
    const CliResult r = Client("squeue", {"-h", "-j", ids});
    return r.exit_code == 0 && r.out.empty();
  }

  // Waits until `job` is no longer pending, running or completing: at most `limit`, while the
  // daemons run. Fails the test if it is not done by then.
  bool WaitUntilDone(const std::string& job, seconds limit) {
    const bool done = WaitFor(
        [&] {
          if (!controller_->Running() || !node_->Running()) return true;
          const CliResult r = Client("squeue", {"-h", "-j", job});
          return r.exit_code == 0 && r.out.empty();
        },
        limit);
    if (const std::string stopped = Stopped(); !stopped.empty()) {
      ADD_FAILURE() << stopped << " while job " << job << " ran";
      return false;
    }
    if (!done) {
      ADD_FAILURE() << "job " << job << " is not done after " << limit.count()
                    << " s: " << Client("squeue", {"-j", job}).out;
      return false;
    }
    return true;
  }

  // Which of slurmctld and slurmd has ended, and how; "" if both run.
  std::string Stopped() {
    std::string stopped;
    for (Daemon* d : {controller_.get(), node_.get()}) {
      if (!d->Running()) stopped += (stopped.empty() ? "" : ", ") + d->name() + " " + d->ended();
    }
    return stopped;
  }

  void PrintLogs() const {
    for (const Daemon* d : {munge_.get(), controller_.get(), node_.get()}) {
      if (d == nullptr) continue;
      std::cout << "---- " << d->name() << " (" << (d->ended().empty() ? "running" : d->ended())
                << "), the last lines of " << d->log() << ":\n"
                << Shell("tail -n 30 " + ShellQuote(d->log())).out;
    }
  }

 private:
  fs::path dir_;
  std::string host_, conf_;
  std::unique_ptr<Daemon> munge_, controller_, node_;
  std::vector<std::string> jobs_;
};

// A fresh folder for one test's cluster and files, inside this process's scratch folder: the
// tests of one process (the binary run without ctest) do not share state, sockets or jobs. Kept
// short: the munge socket's path must fit in a socket address.
fs::path FreshDir() {
  static int made = 0;
  const fs::path scratch = testing::ScratchDir(::testing::TempDir(), "ladder-slurm");
  // munged wants the folders on its socket's path searchable by everyone.
  fs::permissions(scratch, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                               fs::perms::others_read | fs::perms::others_exec);
  fs::path dir = scratch / std::to_string(++made);
  fs::create_directories(dir);
  return dir;
}

std::string LadderCommand(const std::vector<std::string>& args) {
  std::string command = ShellQuote(LADDER_CLI);
  for (const std::string& a : args) command += " " + a;
  return command;
}

// `sbatch` arguments for the array script: tasks `array` (--array) of CONFIG `config` from the
// project folder, into `shards` (OUT_DIR, with the task logs), the environment this one plus the
// script's settings and `more`. The script's own #SBATCH settings are kept but for what this
// node has: 1 CPU and 100 MB a task.
std::vector<std::string> ArrayJob(const std::string& array, const std::string& config,
                                  const fs::path& shards, const std::string& more = "") {
  return {"--array=" + array,
          "--cpus-per-task=1",
          "--mem=100M",
          std::string("--chdir=") + LADDER_SOURCE_DIR,
          "--output=" + (shards / "slurm-%A_%a.out").string(),
          std::string("--export=ALL,LADDER=") + LADDER_CLI + ",CONFIG=" + config +
              ",OUT_DIR=" + shards.string() + more,
          kScript};
}

int StoredRuns(const std::string& db) {
  return std::stoi(QueryRows(db, "SELECT count(*) FROM runs")[0]);
}

// Skipped, with the reason, where a cluster cannot be started.
class OneNodeCluster : public ::testing::Test {
 protected:
  void SetUp() override {
    if (const std::string why = WhyNoCluster(); !why.empty()) GTEST_SKIP() << why;
  }
};

// The documented use: an array of 3 shards of a sweep from the project folder, and the
// merge submitted after it with --dependency=afterok; the merged DB equals `ladder run` of the
// whole sweep in one process. Then task 1 resubmitted alone with SHARDS=3 resumes its DB and runs
// nothing again.
TEST_F(OneNodeCluster, TheArrayScriptsShardsMergedAfterThemEqualTheSingleProcessRun) {
  const fs::path dir = FreshDir();
  Cluster cluster(dir);
  ASSERT_TRUE(cluster.Start());
  const fs::path shards = dir / "shards";
  fs::create_directories(shards);  // Slurm writes the task logs there before the script runs
  const std::string array = cluster.Submit(ArrayJob("0-2", kConfig, shards));
  ASSERT_FALSE(array.empty());
  const std::string merged = testing::FreshDbPath(dir.string(), "merged.db");
  const std::string merge = cluster.Submit(
      {"--dependency=afterok:" + array, "--mem=100M", "--output=" + (dir / "merge-%j.out").string(),
       "--wrap=" + LadderCommand({"merge", ShellQuote(merged),
                                  ShellQuote(shards.string()) + "/paper-*-of-3.db"})});
  ASSERT_FALSE(merge.empty());

  // The single-process run, while the cluster works.
  const std::string single = testing::FreshDbPath(dir.string(), "single.db");
  const CliResult s = testing::RunProgram(
      LADDER_CLI, {"run", (fs::path(LADDER_SOURCE_DIR) / kConfig).string(), "--db", single, "-q"});
  ASSERT_EQ(s.exit_code, 0) << s.err;

  ASSERT_TRUE(cluster.WaitUntilDone(array, seconds(120)));
  const std::map<std::string, TaskState> tasks = JobStates(array);
  ASSERT_EQ(tasks.size(), 3U);
  for (const auto& [task, state] : tasks) {
    EXPECT_EQ(state.state, "COMPLETED") << "task " << task;
    EXPECT_EQ(state.exit_code, "0:0")
        << "task " << task << ": "
        << testing::ReadWholeFile((shards / ("slurm-" + array + "_" + task + ".out")).string());
  }
  ASSERT_TRUE(cluster.WaitUntilDone(merge, seconds(30)));
  const TaskState merge_state = JobStates(merge)[""];
  ASSERT_EQ(merge_state.state, "COMPLETED")
      << testing::ReadWholeFile((dir / ("merge-" + merge + ".out")).string());

  EXPECT_EQ(StoredRuns(single), 2160);
  for (const char* recorded : {"trajectories", "optimal_trajectories"}) {
    EXPECT_GT(std::stoi(QueryRows(single, std::string("SELECT count(*) FROM ") + recorded)[0]), 0);
  }
  for (const char* rows : {kRunRows, kTrajectoryRows, kOptimalRows}) {
    ExpectSameRows(single, merged, rows);
  }
  EXPECT_EQ(QueryRows(merged, "PRAGMA integrity_check"), std::vector<std::string>{"ok"});
  EXPECT_EQ(QueryRows(merged, "SELECT status FROM experiments"), std::vector<std::string>{"done"});

  // Task 1 resubmitted alone, the shard count given: it finds its DB and has nothing left to do.
  const std::string shard1 = (shards / "paper-1-of-3.db").string();
  const int before = StoredRuns(shard1);
  EXPECT_EQ(before, 2160 / 3);
  const std::string again = cluster.Submit(ArrayJob("1", kConfig, shards, ",SHARDS=3"));
  ASSERT_FALSE(again.empty());
  ASSERT_TRUE(cluster.WaitUntilDone(again, seconds(60)));
  const TaskState resumed = JobStates(again)["1"];
  EXPECT_EQ(resumed.state, "COMPLETED");
  EXPECT_EQ(resumed.exit_code, "0:0")
      << testing::ReadWholeFile((shards / ("slurm-" + again + "_1.out")).string());
  EXPECT_EQ(StoredRuns(shard1), before);
  EXPECT_FALSE(fs::exists(shards / "paper-0-of-1.db")) << "the resubmitted task was not shard 1/3";
}

// A task that fails (here: a config that does not exist) ends FAILED with a non-zero exit code and
// its error in its log, and the merge waiting on the array with afterok never starts.
TEST_F(OneNodeCluster, AFailedTaskIsAFailureAndItsMergeNeverStarts) {
  const fs::path dir = FreshDir();
  Cluster cluster(dir);
  ASSERT_TRUE(cluster.Start());
  const fs::path shards = dir / "shards";
  fs::create_directories(shards);
  const std::string array = cluster.Submit(ArrayJob("0-1", "configs/no-such-config.toml", shards));
  ASSERT_FALSE(array.empty());
  const std::string marker = (dir / "merge-ran").string();
  const std::string merge = cluster.Submit({"--dependency=afterok:" + array, "--mem=100M",
                                            "--output=" + (dir / "merge-%j.out").string(),
                                            "--wrap=touch " + ShellQuote(marker)});
  ASSERT_FALSE(merge.empty());
  ASSERT_TRUE(cluster.WaitUntilDone(array, seconds(60)));
  const std::map<std::string, TaskState> tasks = JobStates(array);
  ASSERT_EQ(tasks.size(), 2U);
  for (const auto& [task, state] : tasks) {
    EXPECT_EQ(state.state, "FAILED") << "task " << task;
    EXPECT_NE(state.exit_code, "0:0") << "task " << task;
    const std::string log =
        testing::ReadWholeFile((shards / ("slurm-" + array + "_" + task + ".out")).string());
    EXPECT_NE(log.find("no-such-config.toml"), std::string::npos) << "task " << task << ": " << log;
  }
  TaskState waiting;
  EXPECT_TRUE(WaitFor(
      [&] {
        waiting = JobStates(merge)[""];
        return waiting.reason == "DependencyNeverSatisfied";
      },
      seconds(30)))
      << "the merge is " << waiting.state << " (" << waiting.reason << ")";
  EXPECT_EQ(waiting.state, "PENDING");
  EXPECT_FALSE(fs::exists(marker));
}

}  // namespace
}  // namespace ladder
