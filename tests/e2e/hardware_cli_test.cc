// The hardware path from the real CLI: configs/hardware-emulated.toml run against ladder-robotd
// started by the test on loopback ports; the emulator killed mid-run; a sweep going on after a
// robot fault; bad endpoints refused before anything runs.
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <thread>

#include "cli_runner.h"
#include "robotd_process.h"
#include "sqlite_rows.h"

namespace ladder {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using testing::CliResult;

const std::string kConfig = std::string(LADDER_SOURCE_DIR) + "/configs/hardware-emulated.toml";

CliResult Ladder(const std::vector<std::string>& args) {
  return testing::RunProgram(LADDER_CLI, args);
}

fs::path Dir() {
  return testing::ScratchDir(::testing::TempDir(), "ladder-hardware-cli");
}

std::vector<std::string> Endpoints(const testing::RobotdProcess& robotd) {
  return {"--set", "world.a_endpoint=" + robotd.EndpointA(), "--set",
          "world.b_endpoint=" + robotd.EndpointB()};
}

std::vector<std::string> Args(std::vector<std::string> head, const std::vector<std::string>& tail) {
  head.insert(head.end(), tail.begin(), tail.end());
  return head;
}

// The shipped config through the emulator reaches the goal, with the steps of the spring-damper
// world run in process (the emulator's physics, default parameters) and a near-optimal ratio.
TEST(HardwareCli, ThePapersInstanceRunsEndToEndThroughTheEmulator) {
  testing::RobotdProcess robotd(LADDER_ROBOTD, {"--lockstep"}, (Dir() / "robotd.log").string());
  const std::string db = (Dir() / "hw.db").string();
  fs::remove(db);
  const CliResult r = Ladder(Args({"run", kConfig, "--db", db, "--quiet"}, Endpoints(robotd)));
  ASSERT_EQ(r.exit_code, 0) << r.err << robotd.Log();
  const std::vector<std::string> rows =
      testing::QueryRows(db, "SELECT world, controller, status, steps, ratio < 1.2 FROM runs");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].substr(0, rows[0].find('|', rows[0].find('|') + 1)), "hardware|alg2")
      << rows[0];
  EXPECT_NE(rows[0].find("|reached|"), std::string::npos) << rows[0];
  EXPECT_EQ(rows[0].substr(rows[0].rfind('|') + 1), "1") << rows[0];
  const std::vector<std::string> endpoints =
      testing::QueryRows(db, "SELECT json_extract(params_json, '$.world.a_endpoint') FROM runs");
  EXPECT_EQ(endpoints, std::vector<std::string>{robotd.EndpointA()});
  EXPECT_GT(testing::QueryRows(db, "SELECT count(*) FROM trajectories")[0], "1");

  // The same controller on the spring-damper world in process.
  const std::string local = (Dir() / "local.db").string();
  fs::remove(local);
  const std::string sd_config = testing::WriteTextFile(Dir().string(), "sd.toml", R"(
[world]
plugin = "spring_damper"
[controller]
plugin = "alg2"
s = 3.0
c = 0.5
[instance]
L = 400.0
alpha_deg = 45.0
)");
  ASSERT_EQ(Ladder({"run", sd_config, "--db", local, "--quiet"}).exit_code, 0);
  const std::string wire_steps = testing::QueryRows(db, "SELECT steps FROM runs")[0];
  const std::string local_steps = testing::QueryRows(local, "SELECT steps FROM runs")[0];
  EXPECT_LE(std::abs(std::stoi(wire_steps) - std::stoi(local_steps)), 1)
      << wire_steps << " vs " << local_steps;
}

TEST(HardwareCli, AnEmulatorKilledMidRunGivesACleanErrorRowAndTheDbStaysIntact) {
  testing::RobotdProcess robotd(LADDER_ROBOTD, {"--lockstep", "--latency-ms", "2"},
                                (Dir() / "robotd-killed.log").string());
  const std::string db = (Dir() / "killed.db").string();
  fs::remove(db);
  // Killed once the run is under way (both robots configured, some steps done), however slow
  // the machine is.
  std::thread killer([&] {
    for (int i = 0; i < 3000 && robotd.Log().find("robot B: configured") == std::string::npos &&
                    robotd.Log().find("robot A: configured") == std::string::npos;
         ++i) {
      std::this_thread::sleep_for(10ms);
    }
    std::this_thread::sleep_for(300ms);
    robotd.Kill(SIGKILL);
  });
  const CliResult r = Ladder(
      Args({"run", kConfig, "--db", db, "--set", "world.timeout_ms=500"}, Endpoints(robotd)));
  killer.join();
  EXPECT_EQ(r.exit_code, 0) << r.err;  // an error run is a result, not a failure of the tool
  const std::vector<std::string> rows =
      testing::QueryRows(db, "SELECT status, steps, error FROM runs");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].substr(0, 6), "error|") << rows[0];
  EXPECT_NE(rows[0].find("world 'hardware' failed at step"), std::string::npos) << rows[0];
  EXPECT_NE(rows[0].find("stop sent to both robots"), std::string::npos) << rows[0];
  EXPECT_TRUE(rows[0].find("robot A (") != std::string::npos ||
              rows[0].find("robot B (") != std::string::npos)
      << rows[0];
  EXPECT_EQ(testing::QueryRows(db, "PRAGMA integrity_check")[0], "ok");
}

// A sweep whose second point points at robots that are not there: that run ends in error, the
// others are done, and the tool still succeeds.
TEST(HardwareCli, ASweepGoesOnAfterARobotFault) {
  testing::RobotdProcess robotd(LADDER_ROBOTD, {"--lockstep"},
                                (Dir() / "robotd-sweep.log").string());
  const std::string config = testing::WriteTextFile(
      Dir().string(), "sweep.toml",
      "[world]\nplugin = \"hardware\"\nlockstep = true\ntimeout_ms = 300.0\n"
      "[controller]\nplugin = \"alg2\"\n[instance]\nL = 200.0\nalpha_deg = 30.0\n[sweep]\n"
      "world = [\n"
      "  { plugin = \"hardware\", lockstep = true, a_endpoint = \"" +
          robotd.EndpointA() + "\", b_endpoint = \"" + robotd.EndpointB() +
          "\" },\n"
          "  { plugin = \"hardware\", lockstep = true, timeout_ms = 300.0, a_endpoint = "
          "\"127.0.0.1:1\", b_endpoint = \"127.0.0.1:2\" },\n]\n"
          "\"instance.alpha_deg\" = [30, 60]\n");
  const std::string db = (Dir() / "sweep.db").string();
  fs::remove(db);
  const CliResult r = Ladder({"run", config, "--db", db, "--threads", "2", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<std::string> rows = testing::QueryRows(
      db,
      "SELECT json_extract(params_json, '$.world.a_endpoint'), alpha_deg, status, "
      "coalesce(substr(error, 1, 80), '') FROM runs ORDER BY point_index");
  // Axes in key order, the last fastest: (30, emulator), (30, nobody), (60, emulator), ...
  ASSERT_EQ(rows.size(), 4u);
  const std::string a = robotd.EndpointA();
  EXPECT_EQ(rows[0], a + "|30.0|reached|") << rows[0];
  EXPECT_EQ(rows[2], a + "|60.0|reached|") << rows[2];
  for (int i : {1, 3}) {
    EXPECT_EQ(rows[i].substr(0, 11), "127.0.0.1:1") << rows[i];
    EXPECT_NE(rows[i].find("|error|world 'hardware' failed to reset: robot A: cannot connect to "
                           "127.0.0.1:1"),
              std::string::npos)
        << rows[i];
  }
}

TEST(HardwareCli, BadEndpointValuesAreRefusedBeforeAnythingRuns) {
  const std::string db = (Dir() / "bad.db").string();
  fs::remove(db);
  const CliResult number = Ladder({"run", kConfig, "--db", db, "--set", "world.a_endpoint=7400"});
  EXPECT_EQ(number.exit_code, 2);
  EXPECT_NE(number.err.find("--set world.a_endpoint: world.a_endpoint must be a string, not "
                            "integer 7400 (write it in quotes"),
            std::string::npos)
      << number.err;
  EXPECT_FALSE(fs::exists(db));
  const CliResult plugins = Ladder({"plugins"});
  EXPECT_NE(plugins.out.find("a_endpoint : string = \"127.0.0.1:7400\""), std::string::npos)
      << plugins.out;
}

}  // namespace
}  // namespace ladder
