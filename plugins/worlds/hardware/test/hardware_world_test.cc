// The hardware world through its built library, against ladder-robotd started by each test on
// loopback ports (and against fake robots for faults the emulator never makes).
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <string>
#include <thread>

#include "cli_runner.h"
#include "experiment.h"
#include "instance.h"
#include "plugin_harness.h"
#include "robotd_process.h"
#include "simulation.h"
#include "tcp.h"

namespace ladder {
namespace {

using namespace std::chrono_literals;

const std::string kPlugins = LADDER_PLUGIN_DIR;

const PluginRegistry& Registry() {
  return testing::RegistryOf(kPlugins);
}

std::string LogPath(const std::string& name) {
  return testing::ScratchDir(::testing::TempDir(), "ladder-hardware-world") + "/robotd-" + name +
         ".log";
}

ParamArguments HardwareArgs(const std::string& a, const std::string& b, bool lockstep,
                            double timeout_ms = 2000, double rate_hz = 50) {
  const PluginInfo& w = Registry().Require(LADDER_KIND_WORLD, "hardware");
  return testing::ParamArgs(
      w, {{"lockstep", lockstep ? 1.0 : 0.0}, {"timeout_ms", timeout_ms}, {"rate_hz", rate_hz}},
      {{"a_endpoint", a}, {"b_endpoint", b}});
}

RunMetrics RunAlg2(const ParamArguments& world, const Instance& instance,
                   std::vector<TrajectorySample>* trajectory = nullptr, int64_t max_steps = 5000) {
  const PluginInfo& w = Registry().Require(LADDER_KIND_WORLD, "hardware");
  const PluginInfo& c = Registry().Require(LADDER_KIND_CONTROLLER, "alg2");
  SimulationOptions options;
  options.max_steps = max_steps;
  return Simulate(w, world, c, testing::ParamVector(c), instance, options, trajectory);
}

Instance PaperInstance() {
  return PaperFamilyInstance(400, 45, 100, 10, 1, 1);
}

TEST(HardwareWorld, DeclaresTheEndpointsAsStringParameters) {
  const PluginInfo& w = Registry().Require(LADDER_KIND_WORLD, "hardware");
  const std::vector<std::string> texts = w.DefaultTexts();
  ASSERT_EQ(w.table->param_count, 5u);
  EXPECT_EQ(texts[0], "127.0.0.1:7400");
  EXPECT_EQ(texts[1], "127.0.0.1:7401");
  EXPECT_EQ(w.table->params[0].type, LADDER_PARAM_STRING);
}

// The emulator's physics is the spring-damper world's with its defaults, so in lockstep a run
// through the wire must make the same motion as the world plugin in process.
TEST(HardwareWorld, Alg2InLockstepMovesExactlyAsTheSpringDamperWorld) {
  testing::RobotdProcess robotd(LADDER_ROBOTD, {"--lockstep"}, LogPath("lockstep"));
  std::vector<TrajectorySample> wire, local;
  const RunMetrics m =
      RunAlg2(HardwareArgs(robotd.EndpointA(), robotd.EndpointB(), true), PaperInstance(), &wire);
  ASSERT_EQ(m.status, RunStatus::kReached) << m.error << "\n" << robotd.Log();
  const PluginInfo& sd = Registry().Require(LADDER_KIND_WORLD, "spring_damper");
  const PluginInfo& c = Registry().Require(LADDER_KIND_CONTROLLER, "alg2");
  const RunMetrics r = Simulate(sd, testing::ParamVector(sd), c, testing::ParamVector(c),
                                PaperInstance(), SimulationOptions{}, &local);
  ASSERT_EQ(r.status, RunStatus::kReached);
  EXPECT_EQ(m.steps, r.steps);
  ASSERT_EQ(wire.size(), local.size());
  for (size_t t = 0; t < wire.size(); ++t) {
    ASSERT_EQ(wire[t].a, local[t].a) << "step " << t;
    ASSERT_EQ(wire[t].b, local[t].b) << "step " << t;
    ASSERT_EQ(wire[t].end_a, local[t].end_a) << "step " << t;
  }
  EXPECT_NE(robotd.Log().find("robot A: configured"), std::string::npos);
}

// Several runs in a row (a sweep) each start from their own instance, also when two runs share
// the same start, and find the previous run's connections gone.
TEST(HardwareWorld, ConsecutiveRunsEachStartAfresh) {
  testing::RobotdProcess robotd(LADDER_ROBOTD, {"--lockstep"}, LogPath("consecutive"));
  const ParamArguments args = HardwareArgs(robotd.EndpointA(), robotd.EndpointB(), true);
  const RunMetrics first = RunAlg2(args, PaperInstance());
  const RunMetrics second = RunAlg2(args, PaperInstance());
  const RunMetrics other = RunAlg2(args, PaperFamilyInstance(200, 30, 100, 10, 1, 1));
  ASSERT_EQ(first.status, RunStatus::kReached) << first.error;
  ASSERT_EQ(second.status, RunStatus::kReached) << second.error;
  ASSERT_EQ(other.status, RunStatus::kReached) << other.error;
  EXPECT_EQ(first.steps, second.steps);
  EXPECT_EQ(first.path_length_a, second.path_length_a);
}

// The world names both robots as exclusive resources (ABI 1.3), and holds no lock of its own:
// keeping two runs off one robot pair is the sweep runner's work (below).
TEST(HardwareWorld, NamesBothRobotsAsItsExclusiveResources) {
  const PluginInfo& w = Registry().Require(LADDER_KIND_WORLD, "hardware");
  ASSERT_TRUE(w.HasExclusiveResources());
  const PluginObject world(w, HardwareArgs("127.0.0.1:7500", "127.0.0.1:7501", true));
  EXPECT_EQ(world.ExclusiveResources(),
            (std::vector<std::string>{"robot at 127.0.0.1:7500", "robot at 127.0.0.1:7501"}));
}

// A sweep on several threads never drives the same robots at once: the runs take turns, and the
// emulator never sees a second engine. (Not run under ThreadSanitizer, which cannot follow the
// oneTBB pipeline: hence its own suite name.)
TEST(HardwareSweep, RunsOnSeveralThreadsTakeTurnsOnTheRobots) {
  testing::RobotdProcess robotd(LADDER_ROBOTD, {"--lockstep"}, LogPath("threads"));
  const std::string config = R"(
[world]
plugin = "hardware"
lockstep = true
a_endpoint = ")" + robotd.EndpointA() +
                             R"("
b_endpoint = ")" + robotd.EndpointB() +
                             R"("
[controller]
plugin = "alg2"
[instance]
L = 400
alpha_deg = 45
[sweep]
"instance.alpha_deg" = [40, 45, 50, 55]
)";
  const SweepInput input{config, "threads.toml", {}, SweepPlan::Parse(config, "threads.toml")};
  ExperimentOptions options;
  options.db = testing::ScratchDir(::testing::TempDir(), "ladder-hardware-sweep") + "/r.db";
  options.threads = 3;
  const SweepSummary s = Experiment(input, Registry(), options).Run();
  EXPECT_EQ(s.points, 4u);
  EXPECT_EQ(s.reached, 4u) << robotd.Log();
  EXPECT_EQ(robotd.Log().find("already has an engine"), std::string::npos) << robotd.Log();
}

TEST(HardwareWorld, FreeRunningRobotsAlsoCarryTheLadderToTheGoal) {
  testing::RobotdProcess robotd(LADDER_ROBOTD, {"--rate-hz", "400"}, LogPath("free"));
  const RunMetrics m = RunAlg2(
      HardwareArgs(robotd.EndpointA(), robotd.EndpointB(), false, 2000, 400), PaperInstance());
  ASSERT_EQ(m.status, RunStatus::kReached) << m.error << "\n" << robotd.Log();
  EXPECT_NE(robotd.Log().find("free-running"), std::string::npos);
}

TEST(HardwareWorld, AnEmulatorKilledMidRunEndsTheRunWithAnErrorNamingTheRobot) {
  testing::RobotdProcess robotd(LADDER_ROBOTD, {"--lockstep", "--latency-ms", "2"},
                                LogPath("killed"));
  // Killed once the run is under way, however slow the machine is.
  std::thread killer([&] {
    for (int i = 0; i < 3000 && robotd.Log().find("configured") == std::string::npos; ++i) {
      std::this_thread::sleep_for(10ms);
    }
    std::this_thread::sleep_for(200ms);
    robotd.Kill(SIGKILL);
  });
  const RunMetrics m =
      RunAlg2(HardwareArgs(robotd.EndpointA(), robotd.EndpointB(), true, 500), PaperInstance());
  killer.join();
  EXPECT_EQ(m.status, RunStatus::kError);
  EXPECT_GT(m.steps, 10) << "the run must have been under way";
  EXPECT_NE(m.error.find("world 'hardware' failed at step"), std::string::npos) << m.error;
  EXPECT_TRUE(m.error.find("robot A (127.0.0.1:") != std::string::npos ||
              m.error.find("robot B (127.0.0.1:") != std::string::npos)
      << m.error;
  EXPECT_NE(m.error.find("stop sent to both robots"), std::string::npos) << m.error;
}

TEST(HardwareWorld, NobodyListeningIsAnErrorAtReset) {
  uint16_t port = 0;
  {
    link::Listener probe(0);
    port = probe.port();
  }
  const std::string a = "127.0.0.1:" + std::to_string(port);
  const RunMetrics m = RunAlg2(HardwareArgs(a, "127.0.0.1:1", true, 300), PaperInstance());
  EXPECT_EQ(m.status, RunStatus::kError);
  EXPECT_NE(m.error.find("failed to reset"), std::string::npos) << m.error;
  EXPECT_NE(m.error.find("robot A: cannot connect to " + a), std::string::npos) << m.error;
  EXPECT_EQ(m.steps, 0);
}

TEST(HardwareWorld, BadEndpointsAreRefusedWhenTheWorldIsCreated) {
  const RunMetrics bad =
      RunAlg2(HardwareArgs("localhost", "127.0.0.1:7401", true), PaperInstance());
  EXPECT_EQ(bad.status, RunStatus::kError);
  EXPECT_NE(bad.error.find("could not be created: a_endpoint"), std::string::npos) << bad.error;
  const RunMetrics same =
      RunAlg2(HardwareArgs("127.0.0.1:7400", "127.0.0.1:7400", true), PaperInstance());
  EXPECT_NE(same.error.find("each robot needs its own endpoint"), std::string::npos) << same.error;
}

// A robot that answers only garbage: the run fails at reset with what was wrong, and robot B (a
// real emulator) is told to stop.
TEST(HardwareWorld, ARobotSendingGarbageEndsTheRunSayingSo) {
  testing::RobotdProcess robotd(LADDER_ROBOTD, {"--lockstep"}, LogPath("garbage"));
  link::Listener fake(0);
  std::atomic<bool> done{false};
  std::thread robot([&] {
    std::optional<link::Connection> c;
    while (!done && !c) c = fake.Accept(50ms);
    if (!c) return;
    const std::string noise = "LR\x01\x06garbage that is not a frame at all";
    for (int i = 0; i < 20 && !done; ++i) {
      (void)::write(c->fd(), noise.data(), noise.size());
      std::this_thread::sleep_for(10ms);
    }
    while (!done) std::this_thread::sleep_for(10ms);
  });
  const RunMetrics m = RunAlg2(
      HardwareArgs("127.0.0.1:" + std::to_string(fake.port()), robotd.EndpointB(), true, 300),
      PaperInstance());
  done = true;
  robot.join();
  EXPECT_EQ(m.status, RunStatus::kError);
  EXPECT_NE(m.error.find("robot A (127.0.0.1:" + std::to_string(fake.port()) +
                         "): sent nothing valid for 300 ms"),
            std::string::npos)
      << m.error;
  EXPECT_NE(m.error.find("malformed frames"), std::string::npos) << m.error;
}

// An engine that falls silent: the emulator's watchdog brakes both robots, and a free-running
// robot's next state report says so, which ends the run.
TEST(HardwareWorld, ASilentEngineIsStoppedByTheWatchdogAndTheRunSaysSo) {
  testing::RobotdProcess robotd(LADDER_ROBOTD, {"--watchdog-ms", "150", "--rate-hz", "100"},
                                LogPath("watchdog"));
  testing::WorldUnderTest world(
      kPlugins + "/hardware.so", {{"lockstep", 0.0}, {"timeout_ms", 1000.0}, {"rate_hz", 100.0}},
      {{"a_endpoint", robotd.EndpointA()}, {"b_endpoint", robotd.EndpointB()}});
  const ladder_world_state start = world.Reset(PaperInstance());
  world.Step(Vec2(1, 0), Vec2(1, 0));
  std::this_thread::sleep_for(600ms);  // the engine says nothing
  std::string error;
  try {
    world.Step(Vec2(1, 0), Vec2(1, 0));
  } catch (const std::exception& e) {
    error = e.what();
  }
  EXPECT_NE(error.find("reports that its watchdog stopped it"), std::string::npos) << error;
  EXPECT_NE(error.find("stop sent to both robots"), std::string::npos) << error;
  const std::string log = robotd.Log();
  EXPECT_NE(log.find("robot A: watchdog: no command for 150 ms, braking"), std::string::npos)
      << log;
  EXPECT_NE(log.find("robot B: watchdog: no command for 150 ms, braking"), std::string::npos)
      << log;
  (void)start;
}

}  // namespace
}  // namespace ladder
