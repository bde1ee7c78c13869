// `ladder keys`: what it lists is what the config reader accepts and refuses. Every listed key at
// its listed default is accepted, and a value just outside a listed range is refused, quoting that
// range, by the real `ladder run`.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_runner.h"

namespace ladder {
namespace {

using testing::CliResult;
using Json = nlohmann::json;

CliResult Ladder(const std::vector<std::string>& args) {
  return testing::RunProgram(LADDER_CLI, args, "");
}

// A config of the paper's family that leaves every engine key but L and alpha_deg out.
std::string Config() {
  return testing::WriteTextFile(testing::ScratchDir(::testing::TempDir(), "ladder-keys"), "k.toml",
                                "name = \"k\"\n[world]\nplugin = \"ideal_spring\"\n"
                                "[controller]\nplugin = \"alg2\"\n[instance]\nL = 200\n"
                                "alpha_deg = 30\n");
}

// A scene config (docs/scenes.md): a triangle carried by three robots, with an obstacle.
std::string SceneConfig() {
  return testing::WriteTextFile(testing::ScratchDir(::testing::TempDir(), "ladder-keys"), "s.toml",
                                "name = \"s\"\n[world]\nplugin = \"ideal_spring\"\n"
                                "[controller]\nplugin = \"goal_seeker\"\n[scene]\n"
                                "payload = [[0, 0], [100, 0], [50, 80]]\n"
                                "start = [0, 0, 0]\ngoal = [400, 0, 30]\n"
                                "obstacles = [[[150, 200], [250, 200], [200, 300]]]\n");
}

// A config of the paper's ladder for a scene template (docs/scenes.md, "The scene library"): its
// [instance] gives the ladder and the robots, --set scene.template the template.
std::string TemplateConfig() {
  return testing::WriteTextFile(testing::ScratchDir(::testing::TempDir(), "ladder-keys"), "t.toml",
                                "name = \"t\"\n[world]\nplugin = \"ideal_spring\"\n"
                                "[controller]\nplugin = \"goal_seeker\"\n[instance]\n"
                                "ladder_length = 100\n[scene]\n");
}

// The --set of a template key's template ("scene.template=maze"), or "" for an engine key.
std::string TemplateSet(const Json& key) {
  return key["template"].is_null()
             ? ""
             : "scene.template=\"" + key["template"].get<std::string>() + "\"";
}

Json Keys() {
  const CliResult r = Ladder({"keys", "--json"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  return Json::parse(r.out);
}

// A value as --set reads it: JSON's text of a number or a quoted string is TOML's too.
std::string SetArgument(const Json& key, const Json& value) {
  return key["key"].get<std::string>() + "=" + value.dump();
}

TEST(KeysCli, JsonListsEveryEngineKeyWithItsDeclaration) {
  const Json keys = Keys();
  ASSERT_TRUE(keys.is_array());
  std::vector<std::string> names;
  for (const Json& k : keys) {
    for (const char* field :
         {"key", "table", "name", "type", "default", "doc", "absent", "in_params", "template"}) {
      EXPECT_TRUE(k.contains(field)) << k.dump() << " has no " << field;
    }
    const std::string type = k["type"];
    if (type == "double" || type == "int") {
      EXPECT_TRUE(k.contains("min") && k.contains("max") && k.contains("range")) << k.dump();
    }
    EXPECT_EQ(k["default"].is_null(), !k["absent"].is_null()) << k.dump();
    names.push_back(k["key"]);
  }
  for (const char* expected : {"name",
                               "description",
                               "instance.ladder_length",
                               "instance.robot_radius",
                               "instance.max_speed",
                               "instance.L",
                               "instance.alpha_deg",
                               "instance.a_start",
                               "instance.b_start",
                               "instance.a_goal",
                               "instance.b_goal",
                               "run.tolerance",
                               "run.max_steps",
                               "run.dt",
                               "run.record",
                               "run.max_points",
                               "run.max_wall_s",
                               "run.max_recorded_steps",
                               "scene.file",
                               "scene.payload",
                               "scene.polygon_sides",
                               "scene.polygon_radius",
                               "scene.start",
                               "scene.goal",
                               "scene.start_points",
                               "scene.goal_points",
                               "scene.max_speed",
                               "scene.robot_radius",
                               "scene.max_accel",
                               "scene.max_speeds",
                               "scene.robot_radii",
                               "scene.max_accels",
                               "scene.obstacles",
                               "scene.bounds",
                               "scene.contact_tolerance",
                               "scene.template",
                               "scene.width_a",
                               "scene.door_width",
                               "scene.corridor_width",
                               "scene.seed",
                               "scene.cell_size"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), expected), names.end()) << expected;
  }
  // The engine's 38, and the 23 keys of the scene templates.
  EXPECT_EQ(names.size(), 61u);
  int of_templates = 0;
  for (const Json& k : keys) of_templates += k["template"].is_null() ? 0 : 1;
  EXPECT_EQ(of_templates, 23);
  const auto at = std::find(names.begin(), names.end(), "run.max_steps");
  ASSERT_NE(at, names.end());
  const Json& steps = keys[static_cast<size_t>(at - names.begin())];
  EXPECT_EQ(steps["key"], "run.max_steps");
  EXPECT_EQ(steps["type"], "int");
  EXPECT_EQ(steps["default"].dump(), "100000");
  EXPECT_EQ(steps["range"], "[0, 1000000000000]");
}

// The table: one line per key, in the order of the JSON, under a header.
TEST(KeysCli, TheTableListsTheSameKeys) {
  const Json keys = Keys();
  const CliResult r = Ladder({"keys"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::vector<std::string> lines;
  size_t begin = 0;
  while (begin < r.out.size()) {
    const size_t end = r.out.find('\n', begin);
    lines.push_back(r.out.substr(begin, end - begin));
    begin = end + 1;
  }
  ASSERT_EQ(lines.size(), keys.size() + 1) << r.out;
  EXPECT_EQ(lines[0].rfind("KEY ", 0), 0u) << lines[0];
  for (size_t i = 0; i < keys.size(); ++i) {
    EXPECT_EQ(lines[i + 1].rfind(keys[i]["key"].get<std::string>() + " ", 0), 0u) << lines[i + 1];
  }
}

// docs/user-guide.md's tables of [instance] and [run] say what `ladder keys` says: for every key of
// one value, its type, default and range (a string's default quoted, without a range).
TEST(KeysCli, TheUserGuideTablesAreTheList) {
  const std::string guide =
      testing::ReadWholeFile(std::string(LADDER_SOURCE_DIR) + "/docs/user-guide.md");
  ASSERT_FALSE(guide.empty());
  int rows = 0;
  for (const Json& key : Keys()) {
    const std::string table = key["table"];
    const std::string type = key["type"];
    if (table.empty() || type == "point") continue;
    std::string default_text = key["default"].is_null() ? "none" : key["default"].dump();
    if (key["default"].is_number_float() &&
        key["default"].get<double>() == std::floor(key["default"].get<double>())) {
      default_text = std::to_string(key["default"].get<int64_t>());  // 100, not 100.0
    }
    if (type == "string") default_text = "`" + default_text + "`";
    const std::string range = key.contains("range") ? key["range"].get<std::string>() + " " : "";
    const std::string row = "| `" + key["name"].get<std::string>() + "` | " + type + " | " +
                            default_text + " | " + range + "| ";
    EXPECT_NE(guide.find(row), std::string::npos) << "docs/user-guide.md has no row " << row;
    ++rows;
  }
  EXPECT_EQ(rows, 55);
}

// [scene]'s keys of the robots (max_speed, ...) are set on a scene config: on the paper's
// instance they would say nothing, and are refused.
TEST(KeysCli, EveryKeyAtItsListedDefaultIsAccepted) {
  for (const bool scene : {false, true}) {
    const std::string config = scene ? SceneConfig() : Config();
    std::vector<std::string> all = {"run", config, "--dry-run"};
    for (const Json& key : Keys()) {
      if (key["default"].is_null() || (key["table"] == "scene") != scene) continue;
      if (!key["template"].is_null()) continue;  // below
      const std::string set = SetArgument(key, key["default"]);
      const CliResult one = Ladder({"run", config, "--dry-run", "--set", set});
      EXPECT_EQ(one.exit_code, 0) << set << ": " << one.err;
      all.emplace_back("--set");
      all.push_back(set);
    }
    EXPECT_GT(all.size(), 3u);
    const CliResult together = Ladder(all);
    EXPECT_EQ(together.exit_code, 0) << together.err;
  }
  // A template's keys, each with its template.
  const std::string config = TemplateConfig();
  int checked = 0;
  for (const Json& key : Keys()) {
    if (key["template"].is_null()) continue;
    const std::string set = SetArgument(key, key["default"]);
    const CliResult one =
        Ladder({"run", config, "--dry-run", "--set", TemplateSet(key), "--set", set});
    EXPECT_EQ(one.exit_code, 0) << set << ": " << one.err;
    ++checked;
  }
  EXPECT_EQ(checked, 23);
}

// Just below a finite minimum and just above a finite maximum (an int's bound beyond int64 cannot
// be passed in a config, and is left out).
std::vector<Json> OutsideValues(const Json& key) {
  std::vector<Json> out;
  const bool is_int = key["type"] == "int";
  if (const Json& min = key["min"]; !min.is_null()) {
    const double m = min.get<double>();
    if (is_int) {
      if (m > -9e18) out.emplace_back(min.get<int64_t>() - 1);
    } else {
      out.emplace_back(m > 0 ? 0.0 : m == 0 ? -1.0 : m * 2);
    }
  }
  if (const Json& max = key["max"]; !max.is_null()) {
    const double m = max.get<double>();
    if (is_int) {
      if (m < 9e18) out.emplace_back(max.get<int64_t>() + 1);
    } else {
      out.emplace_back(m > 0 ? m * 10 : m == 0 ? 1.0 : m / 2);
    }
  }
  return out;
}

TEST(KeysCli, AValueOutsideAListedRangeIsRefusedQuotingTheRange) {
  const std::string paper = Config();
  const std::string templated = TemplateConfig();
  int checked = 0;
  for (const Json& key : Keys()) {
    if (!key.contains("range")) continue;
    const std::string name = key["key"];
    const std::string declares =
        "declares " + key["name"].get<std::string>() + " (" + key["type"].get<std::string>();
    for (const Json& value : OutsideValues(key)) {
      const std::string set = SetArgument(key, value);
      std::vector<std::string> args = {"run", key["template"].is_null() ? paper : templated,
                                       "--dry-run", "--set", set};
      if (!key["template"].is_null()) {
        args.emplace_back("--set");
        args.push_back(TemplateSet(key));
      }
      const CliResult r = Ladder(args);
      EXPECT_EQ(r.exit_code, 2) << set << ": " << r.err;
      EXPECT_EQ(r.out, "") << set;
      EXPECT_EQ(r.err.rfind("ladder: error: --set " + name + ": " + name + " = ", 0), 0u)
          << set << ": " << r.err;
      EXPECT_NE(r.err.find(" is out of range; "), std::string::npos) << set << ": " << r.err;
      EXPECT_NE(r.err.find(declares), std::string::npos) << set << ": " << r.err;
      EXPECT_NE(r.err.find("range " + key["range"].get<std::string>() + ")"), std::string::npos)
          << set << ": " << r.err;
      ++checked;
    }
  }
  // Every number key of [instance] and [run] has at least one finite bound.
  EXPECT_GE(checked, 15);
}

}  // namespace
}  // namespace ladder
