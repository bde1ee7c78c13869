// The guided controller in whole runs of the real `ladder` CLI (configs/scenes/guided): the ladder
// round a corridor corner, where goal_seeker collides, and three unequal robots carrying a
// triangle through the gap of a wall, and the scene library's corner. They need a host that fills
// the pose query (ABI 1.7); on one that fills none, each test skips, saying so.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_runner.h"

namespace ladder {
namespace {

using testing::CliResult;

const std::string kSource = LADDER_SOURCE_DIR;
const std::string kCorner = kSource + "/configs/scenes/guided/corridor-corner.toml";
const std::string kTriangle = kSource + "/configs/scenes/guided/triangle-wall.toml";

CliResult Ladder(const std::vector<std::string>& args) {
  return testing::RunProgram(LADDER_CLI, args, "");
}

nlohmann::json RunLadder(const std::string& config, const std::vector<std::string>& extra = {}) {
  std::vector<std::string> args{"run", config, "--json"};
  args.insert(args.end(), extra.begin(), extra.end());
  const CliResult r = Ladder(args);
  if (r.out.empty()) {
    ADD_FAILURE() << "no JSON from ladder run " << config << ": " << r.err;
    return nlohmann::json::object();
  }
  return nlohmann::json::parse(r.out);
}

bool HostAnswersNoPoseQuery(const nlohmann::json& j) {
  return j.value("status", "") == "error" && j["error"].is_string() &&
         j["error"].get<std::string>().find("answers no pose queries") != std::string::npos;
}

#define SKIP_WITHOUT_POSE_QUERY(j)                                                            \
  if (HostAnswersNoPoseQuery(j)) {                                                            \
    GTEST_SKIP() << "this ladder's host fills no pose query (ABI 1.7) yet: " << (j)["error"]; \
  }

TEST(GuidedCli, LadderRoundTheCornerReachesWhereGoalSeekerCollides) {
  const nlohmann::json g = RunLadder(kCorner);
  SKIP_WITHOUT_POSE_QUERY(g);
  EXPECT_EQ(g["status"], "reached") << g.dump();
  EXPECT_TRUE(g["collision_part"].is_null()) << g.dump();
  ASSERT_TRUE(g["clearance"].is_number()) << g.dump();
  EXPECT_GT(g["clearance"].get<double>(), 0.0);
  EXPECT_LT(g["steps"].get<int>(), 5000);
  const nlohmann::json s = RunLadder(kCorner, {"--set", "controller.plugin=goal_seeker"});
  EXPECT_EQ(s["status"], "collision") << s.dump();
}

// The scene library's corner (configs/scenes/corridor-corner.toml, [scene] template =
// "corridor-corner", widths 100/100) with robots of radius 5: the same outcome.
TEST(GuidedCli, TheSceneLibrarysCornerTemplateToo) {
  const std::string config = kSource + "/configs/scenes/corridor-corner.toml";
  const nlohmann::json g =
      RunLadder(config, {"--set", "instance.robot_radius=5", "--set", "controller.plugin=guided"});
  SKIP_WITHOUT_POSE_QUERY(g);
  EXPECT_EQ(g["status"], "reached") << g.dump();
  EXPECT_GT(g["clearance"].get<double>(), 0.0);
  const nlohmann::json s = RunLadder(config, {"--set", "instance.robot_radius=5"});
  EXPECT_EQ(s["controller"], "goal_seeker");
  EXPECT_EQ(s["status"], "collision") << s.dump();
}

TEST(GuidedCli, TriangleOfUnequalRobotsPassesTheWall) {
  const nlohmann::json g = RunLadder(kTriangle);
  SKIP_WITHOUT_POSE_QUERY(g);
  EXPECT_EQ(g["status"], "reached") << g.dump();
  EXPECT_TRUE(g["collision_part"].is_null()) << g.dump();
  EXPECT_GT(g["clearance"].get<double>(), 0.0);
  const nlohmann::json s = RunLadder(kTriangle, {"--set", "controller.plugin=goal_seeker"});
  EXPECT_EQ(s["status"], "collision") << s.dump();
}

TEST(GuidedCli, TheSameRunTwiceGivesIdenticalRows) {
  nlohmann::json a = RunLadder(kCorner);
  SKIP_WITHOUT_POSE_QUERY(a);
  nlohmann::json b = RunLadder(kCorner);
  a.erase("wall_us");
  b.erase("wall_us");
  EXPECT_EQ(a.dump(), b.dump());
}

// In the empty plane (no obstacles, no bounds) the guidance is the straight motion, with or without
// the host's pose query: a pure translation takes the lower-bound time, as goal_seeker's does, and
// a translation with a turn arrives too.
TEST(GuidedCli, InTheEmptyPlaneMatchesGoalSeekerOnATranslation) {
  const std::string dir = testing::ScratchDir(::testing::TempDir(), "ladder-guided-empty");
  const std::string config = dir + "/empty.toml";
  std::ofstream(config) << "name = \"empty\"\n[world]\nplugin = \"ideal_spring\"\n"
                        << "[controller]\nplugin = \"guided\"\n"
                        << "[scene]\npayload = [[-50, 0], [50, 0]]\nstart = [0, 0, 0]\n"
                        << "goal = [400, 0, 0]\nmax_speed = 1\nrobot_radius = 5\n";
  const nlohmann::json g = RunLadder(config);
  ASSERT_EQ(g["status"], "reached") << g.dump();
  const nlohmann::json s = RunLadder(config, {"--set", "controller.plugin=goal_seeker"});
  ASSERT_EQ(s["status"], "reached") << s.dump();
  EXPECT_NEAR(g["steps"].get<double>(), s["steps"].get<double>(), 1.0);
  const nlohmann::json turn = RunLadder(config, {"--set", "scene.goal=[300, 200, 120]"});
  EXPECT_EQ(turn["status"], "reached") << turn.dump();
}

}  // namespace
}  // namespace ladder
