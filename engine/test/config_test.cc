#include "config.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <thread>

#include "error.h"
#include "plugin_harness.h"
#include "record_filter.h"
#include "sweep.h"
#include "text.h"

namespace ladder {
namespace {

class ConfigTest : public ::testing::Test {
 protected:
  static constexpr const char* kGood = R"(name = "t"
[world]
plugin = "kinematic"
[controller]
plugin = "go_to_goal"
gain = 0.5
[instance]
L = 400
alpha_deg = 45
[run]
tolerance = 0.25
)";

  ExperimentConfig Parse(const std::string& text, const std::vector<std::string>& sets = {}) {
    return ParseConfig(text, "cfg.toml", sets, registry());
  }
  std::string ErrorOf(const std::string& text, const std::vector<std::string>& sets = {}) {
    try {
      Parse(text, sets);
    } catch (const InputError& e) {
      return e.what();
    }
    return "(no error)";
  }
  static const PluginRegistry& registry() {
    return testing::RegistryOf(std::string(LADDER_FIXTURE_ROOT) + "/plugins");
  }
};

constexpr const char* kTextConfig = R"(
[world]
plugin = "kinematic"
[instance]
L = 400
alpha_deg = 45
[controller]
plugin = "text_param"
)";

TEST_F(ConfigTest, StringParametersTakeTheirDefaultsAndQuotedTexts) {
  const ExperimentConfig d = Parse(kTextConfig);
  EXPECT_EQ(d.controller.values.texts, (std::vector<std::string>{"", "direct", "unnamed"}));
  EXPECT_EQ(d.controller.values.numbers, (std::vector<double>{1.0, 0.0, 0.0}));
  EXPECT_EQ(d.controller.params["route"], "direct");
  const ExperimentConfig c =
      Parse(std::string(kTextConfig) + "label = \"Ümlaut: 127.0.0.1:7400\"\n");
  EXPECT_EQ(c.controller.values.texts[2], "Ümlaut: 127.0.0.1:7400");
  EXPECT_EQ(c.ResolvedJson()["controller"]["label"], "Ümlaut: 127.0.0.1:7400");
}

TEST_F(ConfigTest, SetGivesAStringParameterABareOrQuotedText) {
  EXPECT_EQ(Parse(kTextConfig, {"controller.label=10.0.0.2:7400"}).controller.values.texts[2],
            "10.0.0.2:7400");
  EXPECT_EQ(Parse(kTextConfig, {"controller.route=\"stay\""}).controller.values.texts[1], "stay");
}

TEST_F(ConfigTest, RefusesANonStringValueForAStringParameterSayingHowToQuoteIt) {
  const std::string e = ErrorOf(std::string(kTextConfig) + "route = 7400\n");
  EXPECT_NE(e.find("cfg.toml:9:9"), std::string::npos) << e;
  EXPECT_NE(e.find("controller.route must be a string, not integer 7400"), std::string::npos) << e;
  EXPECT_NE(e.find("write it in quotes"), std::string::npos) << e;
  EXPECT_NE(e.find("route (string, default \"direct\")"), std::string::npos) << e;
  const std::string s = ErrorOf(kTextConfig, {"controller.route=7400"});
  EXPECT_NE(s.find("--set controller.route"), std::string::npos) << s;
}

// The points of a sweep come from the file; a --set that tries to change them is refused rather
// than silently ignored.
TEST_F(ConfigTest, RefusesASetOfTheSweepSection) {
  for (const char* set : {"sweep.x=[1, 2]", "sweep=1"}) {
    const std::string e = ErrorOf(kGood, {set});
    EXPECT_NE(e.find("the [sweep] section is read from the config file"), std::string::npos) << e;
    EXPECT_NE(e.find(set), std::string::npos) << e;
  }
}

TEST_F(ConfigTest, ReadsEverySectionAndFillsDefaults) {
  const ExperimentConfig c = Parse(kGood);
  EXPECT_EQ(c.name, "t");
  EXPECT_EQ(c.controller.plugin->name(), "go_to_goal");
  ASSERT_EQ(c.controller.values.numbers.size(), 3u);
  EXPECT_EQ(c.controller.values.numbers[0], 0.5);
  EXPECT_EQ(c.controller.values.numbers[1], 5.0);  // default of count
  EXPECT_EQ(c.controller.params["flag"], false);
  EXPECT_EQ(c.instance.L, 400);
  EXPECT_EQ(c.instance.ladder_length, 100);  // paper default
  EXPECT_EQ(c.instance.robot_radius, 10);
  EXPECT_EQ(c.instance.max_speed, 1);
  EXPECT_EQ(c.run.tolerance, 0.25);
  EXPECT_EQ(c.run.max_steps, 100000);
  EXPECT_EQ(c.run.dt, 1.0);
  EXPECT_FALSE(c.has_sweep);
}

TEST_F(ConfigTest, SetOverridesAnyKeyWithTypedValues) {
  const ExperimentConfig c = Parse(kGood, {"controller.gain=0.25", "controller.flag=true",
                                           "instance.L=800", "run.max_steps=7", "name=renamed"});
  EXPECT_EQ(c.controller.values.numbers[0], 0.25);
  EXPECT_EQ(c.controller.values.numbers[2], 1.0);
  EXPECT_EQ(c.instance.L, 800);
  EXPECT_EQ(c.run.max_steps, 7);
  EXPECT_EQ(c.name, "renamed");
}

TEST_F(ConfigTest, SetCanSwitchToExplicitPointsOnlyByReplacingTheWholeInstance) {
  const std::string e = ErrorOf(kGood, {"instance.a_start=[0,0]"});
  EXPECT_NE(e.find("mixes"), std::string::npos) << e;
}

TEST_F(ConfigTest, MalformedTomlGivesFileLineAndColumn) {
  const std::string e = ErrorOf("name = \"x\"\n[world\nplugin = 1\n");
  EXPECT_EQ(e.rfind("cfg.toml:2:", 0), 0u) << e;
  EXPECT_NE(e.find("malformed TOML"), std::string::npos) << e;
}

TEST_F(ConfigTest, UnknownKeysAreRefusedWithTheirLocationAndTheAllowedKeys) {
  std::string e = ErrorOf(std::string(kGood) + "colour = 3\n");
  EXPECT_NE(e.find("unknown key 'run.colour'"), std::string::npos) << e;
  EXPECT_NE(e.find("cfg.toml:12:"), std::string::npos) << e;
  EXPECT_NE(e.find("tolerance, max_steps, dt, record"), std::string::npos) << e;
  e = ErrorOf(std::string("extra = 1\n") + kGood);
  EXPECT_NE(e.find("unknown key 'extra'"), std::string::npos) << e;
}

TEST_F(ConfigTest, UnknownPluginListsTheKnownOnes) {
  const std::string e = ErrorOf(kGood, {"controller.plugin=nope"});
  EXPECT_NE(e.find("--set controller.plugin"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown controller plugin 'nope'"), std::string::npos) << e;
  EXPECT_NE(e.find("go_to_goal"), std::string::npos) << e;
}

TEST_F(ConfigTest, BadParametersSayTheAllowedRange) {
  std::string e = ErrorOf(kGood, {"controller.gain=2"});
  EXPECT_NE(e.find("out of range"), std::string::npos) << e;
  EXPECT_NE(e.find("[0, 1]"), std::string::npos) << e;
  e = ErrorOf(kGood, {"controller.gain=abc"});
  EXPECT_NE(e.find("must be a number, not string \"abc\""), std::string::npos) << e;
  e = ErrorOf(kGood, {"controller.count=2.5"});
  EXPECT_NE(e.find("must be an integer"), std::string::npos) << e;
  e = ErrorOf(kGood, {"controller.flag=1"});
  EXPECT_NE(e.find("must be true or false"), std::string::npos) << e;
  e = ErrorOf(kGood, {"controller.speed=1"});
  EXPECT_NE(e.find("unknown parameter 'speed'"), std::string::npos) << e;
  EXPECT_NE(e.find("gain (double"), std::string::npos) << e;
  e = ErrorOf(kGood, {"controller.gain=nan"});
  EXPECT_NE(e.find("not a finite number"), std::string::npos) << e;
  // Integral floats are accepted for ints, integers for doubles.
  EXPECT_EQ(ErrorOf(kGood, {"controller.count=7.0", "controller.gain=1"}), "(no error)");
}

TEST_F(ConfigTest, NonFiniteInstanceNumbersAreRefused) {
  const std::string e = ErrorOf(kGood, {"instance.L=inf"});
  EXPECT_NE(e.find("instance.L = inf is not a finite number"), std::string::npos) << e;
}

TEST_F(ConfigTest, SetWithoutEqualsSignIsRefused) {
  const std::string e = ErrorOf(kGood, {"controller.gain"});
  EXPECT_NE(e.find("has no '='"), std::string::npos) << e;
  EXPECT_NE(ErrorOf(kGood, {"=3"}).find("dotted names"), std::string::npos);
  EXPECT_NE(ErrorOf(kGood, {"controller.gain="}).find("no value"), std::string::npos);
  EXPECT_NE(ErrorOf(kGood, {"name.x=3"}).find("not a table"), std::string::npos);
}

TEST_F(ConfigTest, InstanceMustBeOneCompleteDescription) {
  const std::string no_alpha = R"([world]
plugin = "kinematic"
[controller]
plugin = "go_to_goal"
[instance]
L = 3
)";
  EXPECT_NE(ErrorOf(no_alpha).find("no alpha_deg"), std::string::npos);
  EXPECT_NE(
      ErrorOf(no_alpha, {"instance.L=[1,2,3]", "instance.alpha_deg=3"}).find("must be a number"),
      std::string::npos);
  const std::string points = R"([world]
plugin = "kinematic"
[controller]
plugin = "go_to_goal"
[instance]
a_start = [0, 0]
b_start = [100, 0]
a_goal = [0, 10]
)";
  EXPECT_NE(ErrorOf(points).find("no b_goal"), std::string::npos);
  const ExperimentConfig c = Parse(points, {"instance.b_goal=[100, 10]"});
  EXPECT_FALSE(c.instance.paper_family);
  EXPECT_EQ(c.instance.b_goal, Vec2(100, 10));
  EXPECT_NE(ErrorOf(points, {"instance.b_goal=[100]"}).find("[x, y]"), std::string::npos);
}

TEST_F(ConfigTest, MissingSectionsAreNamed) {
  EXPECT_NE(ErrorOf("[controller]\nplugin = \"go_to_goal\"\n").find("missing [world]"),
            std::string::npos);
  EXPECT_NE(ErrorOf("[world]\nplugin = \"kinematic\"\n[controller]\nplugin = \"go_to_goal\"\n")
                .find("missing [instance]"),
            std::string::npos);
  EXPECT_NE(
      ErrorOf("[world]\nk = 1\n[controller]\nplugin = \"go_to_goal\"\n").find("no 'plugin' key"),
      std::string::npos);
}

TEST_F(ConfigTest, NameDefaultsToTheFileStem) {
  const std::string text = std::string(kGood).substr(std::string(kGood).find('\n') + 1);
  EXPECT_EQ(ParseConfig(text, "dir/fig9.toml", {}, registry()).name, "fig9");
}

TEST_F(ConfigTest, MissingFileIsAnInputError) {
  EXPECT_THROW(LoadConfig("/nonexistent/x.toml", {}, registry()), InputError);
}

// Found by tests/fuzz (config_loader, set_parser): toml++'s value<double>() gives no value for an
// integer beyond 2^53, and std::bad_optional_access escaped instead of the number being read.
TEST_F(ConfigTest, IntegersBeyondTwoToThe53AreReadAsTheNearestDouble) {
  const std::string points =
      "[world]\nplugin = \"kinematic\"\n[controller]\nplugin = \"go_to_goal\"\n";
  EXPECT_EQ(Parse(points + "[instance]\nL = 9007199254740993\nalpha_deg = 1\n").instance.L,
            9007199254740992.0);
  EXPECT_EQ(Parse(kGood, {"instance.L=9223372036854775807"}).instance.L, 9223372036854775808.0);
  const std::string e = ErrorOf(kGood, {"controller.gain=9007199254740993"});
  EXPECT_NE(e.find("controller.gain = 9007199254740992 is out of range"), std::string::npos) << e;
}

// Found by tests/fuzz (set_parser): a bare --set value that is not UTF-8 was accepted, and the
// resolved config holding it could not be written as JSON (nlohmann's type_error 316).
TEST_F(ConfigTest, SetAndParamArgumentsMustBeUtf8) {
  const std::string e = ErrorOf(kGood, {"run.record=controller.plugin == \"\xff\""});
  EXPECT_NE(e.find("--set 'run.record=controller.plugin == \"\\xFF\"' is not valid UTF-8"),
            std::string::npos)
      << e;
  EXPECT_THROW(Parse(kTextConfig, {"controller.label=a\xc3\x28"}), InputError);     // truncated
  EXPECT_THROW(Parse(kTextConfig, {"controller.label=\xed\xa0\x80"}), InputError);  // surrogate
  EXPECT_THROW(Parse(kTextConfig, {"controller.label=\xc0\xaf"}), InputError);      // overlong
  EXPECT_THROW(ResolvePluginArguments("controller", LADDER_KIND_CONTROLLER, "text_param",
                                      {"label=\xf4\x90\x80\x80"}, registry()),  // > U+10FFFF
               InputError);
  const ExperimentConfig c = Parse(kTextConfig, {"controller.label=Ümlaut ☃ \xf0\x9f\x98\x80"});
  EXPECT_EQ(c.controller.values.texts[2], "Ümlaut ☃ \xf0\x9f\x98\x80");
  EXPECT_NO_THROW((void)c.ResolvedJson().dump());
}

// A NUL cuts a name short wherever it is used as C text (the DB path results/<name>.db, a plugin
// looked up by name) and cannot be shown as written; each is refused where it is, shown escaped.
TEST_F(ConfigTest, NulCharactersInNamesPluginNamesAndKeysAreRefused) {
  const std::string rest = std::string(kGood).substr(std::string(kGood).find('\n'));
  std::string e = ErrorOf("name = \"a\\u0000b\"" + rest);
  EXPECT_NE(e.find("cfg.toml:1:8: name = \"a\\u0000b\" contains a NUL character"),
            std::string::npos)
      << e;
  std::string text = kGood;
  text.replace(text.find("\"go_to_goal\""), 12, "\"go_to_goal\\u0000x\"");
  e = ErrorOf(text);
  EXPECT_NE(e.find("cfg.toml:5:10: controller.plugin = \"go_to_goal\\u0000x\" contains a NUL "
                   "character"),
            std::string::npos)
      << e;
  text = kGood;
  text.insert(text.find("gain = 0.5"), "\"gain\\u0000\" = 1\n");
  e = ErrorOf(text);
  EXPECT_NE(e.find("cfg.toml:6:1: the key \"gain\\u0000\" contains a NUL character"),
            std::string::npos)
      << e;
  text = std::string(kGood) + "[sweep]\n\"instance.\\u0000L\" = [1, 2]\n";
  e = ErrorOf(text);
  EXPECT_NE(e.find("the key \"instance.\\u0000L\" contains a NUL character"), std::string::npos)
      << e;
}

// `ladder run /dev/zero` read forever; a named pipe would wait for a writer.
TEST_F(ConfigTest, OnlyRegularFilesUpToTheSizeLimitAreRead) {
  auto error_of = [](const std::string& path) -> std::string {
    try {
      ReadConfigText(path);
    } catch (const InputError& e) {
      return e.what();
    }
    return "(no error)";
  };
  std::string e = error_of("/dev/zero");
  EXPECT_NE(e.find("'/dev/zero': it is a character device, not a regular file"), std::string::npos)
      << e;
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      ("ladder-config-test-" + std::to_string(static_cast<long>(::getpid())));
  std::filesystem::create_directories(dir);
  const std::string fifo = (dir / "pipe.toml").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  e = error_of(fifo);
  EXPECT_NE(e.find("it is a pipe, not a regular file"), std::string::npos) << e;
  const std::string big = (dir / "big.toml").string();
  {
    std::ofstream out(big, std::ios::binary);
    const std::string line = "# " + std::string(1021, 'x') + "\n";  // 1 KiB
    for (uint64_t i = 0; i < kMaxConfigFileBytes / line.size(); ++i) out << line;
  }
  EXPECT_EQ(ReadConfigText(big).size(), kMaxConfigFileBytes);  // at the limit: read
  std::ofstream(big, std::ios::app) << "\n";
  e = error_of(big);
  EXPECT_NE(e.find("is larger than the limit of 16 MiB for a config"), std::string::npos) << e;
  std::filesystem::remove_all(dir);
}

// tolerance = 1e308 squared is infinite: every run "arrived" at step 0.
TEST_F(ConfigTest, AToleranceWhoseSquareWouldOverflowIsRefused) {
  const std::string e = ErrorOf(kGood, {"run.tolerance=1e308"});
  EXPECT_NE(e.find("--set run.tolerance: run.tolerance = 1e+308 is out of range; [run] declares "
                   "tolerance (double, default 0.5, range [5e-324, 1e+100]) — "),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("so that its square cannot overflow"), std::string::npos) << e;
  EXPECT_EQ(Parse(kGood, {"run.tolerance=1e100"}).run.tolerance, 1e100);
}

TEST_F(ConfigTest, MaxRecordedStepsIsANonNegativeInteger) {
  EXPECT_EQ(Parse(kGood).run.max_recorded_steps, 1'000'000);
  EXPECT_EQ(Parse(kGood, {"run.max_recorded_steps=5"}).run.max_recorded_steps, 5);
  const std::string e = ErrorOf(kGood, {"run.max_recorded_steps=-1"});
  EXPECT_NE(e.find("run.max_recorded_steps = -1 is out of range; [run] declares max_recorded_steps "
                   "(int, default 1000000, range [0, 9223372036854775807])"),
            std::string::npos)
      << e;
  EXPECT_THROW(Parse(kGood, {"run.max_recorded_steps=1.5"}), InputError);
  RunSettings run;
  run.max_steps = 11;
  run.max_recorded_steps = 10;
  try {
    CheckRecordable(run);
    ADD_FAILURE() << "a recorded run over the cap was not refused";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what())
                  .find("run.max_steps = 11 steps, more than "
                        "run.max_recorded_steps = 10"),
              std::string::npos)
        << error.what();
  }
  run.max_recorded_steps = 11;
  EXPECT_NO_THROW(CheckRecordable(run));
}

// The engine's keys are declared as plugin parameters are; the structs' defaults are theirs.
TEST_F(ConfigTest, EngineKeysDeclareTheDefaultsOfTheSettings) {
  const RunSettings run;
  const InstanceSpec instance;
  std::map<std::string, const EngineKey*> by_key;
  for (const EngineKey& key : EngineKeys()) {
    EXPECT_TRUE(by_key.emplace(key.DottedName(), &key).second) << key.DottedName() << " twice";
    EXPECT_TRUE(std::string(key.table).empty() || std::string(key.table) == "instance" ||
                std::string(key.table) == "scene" || std::string(key.table) == "run")
        << key.table;
    EXPECT_TRUE(key.has_default() || std::string(key.absent).size() > 0) << key.DottedName();
    EXPECT_GT(std::string(key.param.spec.doc).size(), 0u) << key.DottedName();
  }
  auto number = [&](const std::string& key) { return by_key.at(key)->param.spec.default_value; };
  EXPECT_EQ(number("run.tolerance"), run.tolerance);
  EXPECT_EQ(number("run.max_steps"), static_cast<double>(run.max_steps));
  EXPECT_EQ(number("run.dt"), run.dt);
  EXPECT_EQ(std::string(by_key.at("run.record")->param.default_text), run.record);
  EXPECT_EQ(number("run.max_points"), static_cast<double>(run.max_points));
  EXPECT_EQ(number("run.max_wall_s"), run.max_wall_s);
  EXPECT_EQ(number("run.max_recorded_steps"), static_cast<double>(run.max_recorded_steps));
  EXPECT_EQ(number("instance.ladder_length"), instance.ladder_length);
  EXPECT_EQ(number("instance.robot_radius"), instance.robot_radius);
  EXPECT_EQ(number("instance.max_speed"), instance.max_speed);
  const SceneSpec scene;
  EXPECT_EQ(number("scene.max_speed"), scene.max_speed);
  EXPECT_EQ(number("scene.robot_radius"), scene.robot_radius);
  EXPECT_EQ(number("scene.contact_tolerance"), scene.contact_tolerance);
  EXPECT_FALSE(by_key.at("scene.max_accel")->has_default());  // unbounded: HUGE_VAL
  EXPECT_EQ(scene.max_accel, HUGE_VAL);
  for (const char* key : {"name", "description", "instance.L", "instance.alpha_deg",
                          "instance.a_start", "instance.b_goal"}) {
    EXPECT_FALSE(by_key.at(key)->has_default()) << key;
  }
  EXPECT_EQ(by_key.at("instance.a_start")->TypeName(), "point");
  EXPECT_EQ(by_key.at("run.max_steps")->TypeName(), "int");
  EXPECT_EQ(RangeText(by_key.at("run.max_steps")->param.spec), "[0, 1000000000000]");
  EXPECT_EQ(RangeText(by_key.at("run.dt")->param.spec), "[1e-100, 1e+100]");
  EXPECT_EQ(RangeText(by_key.at("run.max_points")->param.spec), "[1, 9223372036854775807]");
  EXPECT_EQ(RangeText(by_key.at("run.record")->param.spec), "");
  // A config that leaves [run] out resolves to the same settings as one that gives every default.
  const ExperimentConfig omitted = Parse(kGood, {"run.tolerance=0.5"});
  std::vector<std::string> every;
  for (const EngineKey& key : EngineKeys()) {
    if (std::string(key.table) != "run") continue;
    const ladder_param_spec& spec = key.param.spec;
    every.push_back(key.DottedName() + "=" +
                    (spec.type == LADDER_PARAM_STRING ? std::string(key.param.default_text)
                                                      : FormatNumber(spec.default_value)));
  }
  const ExperimentConfig given = Parse(kGood, every);
  EXPECT_EQ(given.ResolvedJson(), omitted.ResolvedJson());
  EXPECT_EQ(given.run.max_points, omitted.run.max_points);
  EXPECT_EQ(given.run.max_recorded_steps, omitted.run.max_recorded_steps);
}

// Range and type errors of engine keys come from the code that checks plugin parameters, in its
// words: the value, the declaration with its range, and the key's description.
TEST_F(ConfigTest, EngineKeysAreCheckedInTheWordsOfPluginParameters) {
  std::string e = ErrorOf(kGood, {"run.dt=0"});
  EXPECT_EQ(e.rfind("--set run.dt: run.dt = 0 is out of range; [run] declares dt (double, "
                    "default 1, range [1e-100, 1e+100]) — the control period",
                    0),
            0u)
      << e;
  e = ErrorOf(kGood, {"controller.gain=2"});
  EXPECT_NE(e.find("controller.gain = 2 is out of range; controller 'go_to_goal' declares gain "
                   "(double, default "),
            std::string::npos)
      << e;
  e = ErrorOf(std::string(kGood) + "max_steps = 1.5\n");
  EXPECT_EQ(e.rfind("cfg.toml:12:13: run.max_steps must be an integer, not number 1.5; [run] "
                    "declares max_steps (int, default 100000, range [0, 1000000000000])",
                    0),
            0u)
      << e;
  e = ErrorOf(kGood, {"instance.alpha_deg=200"});
  EXPECT_EQ(e.rfind("--set instance.alpha_deg: instance.alpha_deg = 200 is out of range; "
                    "[instance] declares alpha_deg (double, no default, range [0, 180])",
                    0),
            0u)
      << e;
  e = ErrorOf(kGood, {"instance.ladder_length=-100"});
  EXPECT_NE(e.find("instance.ladder_length = -100 is out of range; [instance] declares "
                   "ladder_length (double, default 100, range [1e-100, 1e+100])"),
            std::string::npos)
      << e;
  e = ErrorOf(kGood, {"run.record=5"});
  EXPECT_NE(e.find("run.record must be a string, not integer 5 (write it in quotes"),
            std::string::npos)
      << e;
  EXPECT_NE(ErrorOf(kGood, {"run.record=\"\""}).find("not empty"), std::string::npos);
  e = ErrorOf(kGood, {"run.max_points=0"});
  EXPECT_NE(e.find("run.max_points = 0 is out of range; [run] declares max_points (int, default "
                   "10000000, range [1, 9223372036854775807])"),
            std::string::npos)
      << e;
  // An integral float of 2^63 fits the range of an unbounded int but is no int64.
  e = ErrorOf(kGood, {"run.max_points=9223372036854775808.0"});
  EXPECT_NE(e.find("run.max_points = 9223372036854775808 is out of range"), std::string::npos) << e;
}

// An int key is kept exactly, beyond 2^53 too, and takes an integral float as a plugin's int does.
TEST_F(ConfigTest, EngineIntKeysAreExactAndTakeIntegralFloats) {
  EXPECT_EQ(Parse(kGood, {"run.max_points=9007199254740993"}).run.max_points, 9007199254740993);
  EXPECT_EQ(Parse(kGood, {"run.max_points=9223372036854775807"}).run.max_points,
            std::numeric_limits<int64_t>::max());
  const ExperimentConfig c = Parse(kGood, {"run.max_steps=2000.0"});
  EXPECT_EQ(c.run.max_steps, 2000);
  EXPECT_EQ(c.ResolvedJson()["run"]["max_steps"].dump(), "2000");
  EXPECT_EQ(Parse(kGood, {"run.max_wall_s=0"}).ResolvedJson()["run"].size(), 4u);
  EXPECT_EQ(Parse(kGood, {"run.tolerance=5e-324"}).run.tolerance, 5e-324);
}

// The params of [instance] and [run] come from the resolver, in declaration order, each key as
// its InParams says: the same JSON as when they were written out by hand.
TEST_F(ConfigTest, ResolvedParamsOfEngineKeysFollowTheirDeclarations) {
  const ExperimentConfig c = Parse(kGood);
  EXPECT_EQ(
      c.ResolvedJson()["instance"].dump(),
      R"({"ladder_length":100.0,"robot_radius":10.0,"max_speed":1.0,"L":400.0,"alpha_deg":45.0})");
  EXPECT_EQ(c.ResolvedJson()["run"].dump(),
            R"({"tolerance":0.25,"max_steps":100000,"dt":1.0,"record":"none"})");
  const ExperimentConfig w =
      Parse(kGood, {"run.max_wall_s=0.3", "run.max_points=5", "run.max_recorded_steps=7"});
  EXPECT_EQ(w.ResolvedJson()["run"].dump(),
            R"({"tolerance":0.25,"max_steps":100000,"dt":1.0,"record":"none","max_wall_s":0.3})");
  const std::string points = R"([world]
plugin = "kinematic"
[controller]
plugin = "go_to_goal"
[instance]
b_goal = [300, 100]
a_start = [0, 0]
b_start = [0, 100]
a_goal = [300, 0]
robot_radius = 5
)";
  EXPECT_EQ(Parse(points).ResolvedJson()["instance"].dump(),
            R"({"ladder_length":100.0,"robot_radius":5.0,"max_speed":1.0,"a_start":[0.0,0.0],)"
            R"("b_start":[0.0,100.0],"a_goal":[300.0,0.0],"b_goal":[300.0,100.0]})");
}

TEST_F(ConfigTest, UnknownKeysAndParametersSayWhichOneWasPerhapsMeant) {
  std::string e = ErrorOf(kGood, {"run.tolerence=1"});
  EXPECT_EQ(e.rfind("--set run.tolerence: unknown key 'run.tolerence'; the keys allowed in [run] "
                    "are: tolerance, max_steps, dt, record, max_points, max_wall_s, "
                    "max_recorded_steps; did you mean 'tolerance'?",
                    0),
            0u)
      << e;
  e = ErrorOf(kGood, {"instance.speed=1"});
  EXPECT_NE(e.find("unknown key 'instance.speed'"), std::string::npos) << e;
  EXPECT_NE(e.find("; did you mean 'max_speed'?"), std::string::npos) << e;
  e = ErrorOf(kGood, {"instance.l=100"});
  EXPECT_NE(e.find("did you mean 'L'?"), std::string::npos) << e;
  e = ErrorOf(kGood, {"controller.gian=1"});
  EXPECT_NE(e.find("unknown parameter 'gian' for controller 'go_to_goal'; its parameters are: "),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("; did you mean 'gain'?"), std::string::npos) << e;
  e = ErrorOf(std::string("instances = 1\n") + kGood);
  EXPECT_NE(
      e.find(
          "unknown key 'instances'; the keys allowed at the top level are: name, "
          "description, world, controller, controller_b, solver, instance, scene, run, sweep; did "
          "you mean "
          "'instance'?"),
      std::string::npos)
      << e;
  // Nothing near: no guess.
  e = ErrorOf(kGood, {"controller.q=1"});
  EXPECT_EQ(e.find("did you mean"), std::string::npos) << e;
  e = ErrorOf(kGood, {"run.colour=1"});
  EXPECT_EQ(e.find("did you mean"), std::string::npos) << e;
}

// An unknown key is located at the key in the file, for engine keys and plugin parameters alike.
TEST_F(ConfigTest, AnUnknownKeyIsLocatedAtTheKey) {
  EXPECT_EQ(ErrorOf(std::string(kGood) + "  colour = 3\n").rfind("cfg.toml:12:3: unknown key", 0),
            0u);
  const std::string plugin = R"([world]
plugin = "kinematic"
[controller]
plugin = "go_to_goal"
    speed = 1
[instance]
L = 400
alpha_deg = 45
)";
  EXPECT_EQ(ErrorOf(plugin).rfind("cfg.toml:5:5: unknown parameter 'speed'", 0), 0u)
      << ErrorOf(plugin);
}

// Everything a resolved config holds, as text, or the error resolving it gave. `resolve` may
// also give the row's params_json, which must be ResolvedJson() without run.record.
std::string Everything(const std::function<ExperimentConfig(std::string*)>& resolve) {
  try {
    std::string params_json = "(not given)";
    const ExperimentConfig c = resolve(&params_json);
    nlohmann::ordered_json stored = c.ResolvedJson();
    stored["run"].erase("record");
    EXPECT_EQ(c.ParamsJson(), stored.dump());
    if (params_json != "(not given)") {
      EXPECT_EQ(params_json, stored.dump());
    }
    // A filter reads the tables as it reads the whole resolved config.
    for (const char* text :
         {"instance.L == 200", "controller.plugin == \"go_to_goal\" && controller.gain > 0.3",
          "solver.plugin != \"x\" || run.tolerance <= 0.5", "instance in [1, 2]", "nope.x == 1",
          "run.record == \"none\""}) {
      const RecordFilter filter = RecordFilter::Parse(text);
      EXPECT_EQ(filter.Matches(c.ResolvedJson()), filter.Matches([&](std::string_view t) {
        return c.Table(t);
      })) << text;
    }
    std::string out = c.name + "|" + c.source_path + "|" + Join(c.overrides, ";") + "|" + c.text +
                      "|" + c.ResolvedJson().dump() + "|" + c.instance_location + "|" +
                      (c.has_sweep ? "sweep" : "-");
    auto plugin = [&](const PluginChoice& p) {
      out += "|" + std::to_string(reinterpret_cast<std::uintptr_t>(p.plugin)) + ":";
      for (double v : p.values.numbers) out += FormatNumber(v) + ",";
      for (const std::string& t : p.values.texts) out += t + ",";
    };
    plugin(c.world);
    plugin(c.controller);
    if (c.solver) plugin(*c.solver);
    const InstanceSpec& i = c.instance;
    for (double v : {i.ladder_length, i.robot_radius, i.max_speed, i.L, i.alpha_deg, i.a_start.x(),
                     i.a_start.y(), i.b_start.x(), i.b_start.y(), i.a_goal.x(), i.a_goal.y(),
                     i.b_goal.x(), i.b_goal.y()}) {
      out += "|" + FormatNumber(v);
    }
    out += i.paper_family ? "|family" : "|points";
    out += c.has_instance ? "|instance" : "|no instance";
    const SceneSpec& s = c.scene;
    out += "|" + s.location + "|" + s.file + "|" + s.file_sha256 + (s.given ? "|scene" : "|-");
    for (const Vec2& q : s.payload) out += "|" + FormatNumber(q.x()) + "," + FormatNumber(q.y());
    for (const std::vector<Vec2>* list : {&s.start_points, &s.goal_points}) {
      for (const Vec2& q : *list) out += ";" + FormatNumber(q.x()) + "," + FormatNumber(q.y());
    }
    for (const Pose& p : {s.start_pose, s.goal_pose}) {
      out += "|" + FormatNumber(p.position.x()) + "," + FormatNumber(p.position.y()) + "," +
             FormatNumber(p.theta);
    }
    for (double v : {s.max_speed, s.robot_radius, s.max_accel, s.contact_tolerance,
                     s.bounds_min.x(), s.bounds_max.y()}) {
      out += "|" + FormatNumber(v);
    }
    for (const std::vector<double>* list : {&s.max_speeds, &s.robot_radii, &s.max_accels}) {
      for (double v : *list) out += ";" + FormatNumber(v);
    }
    out += "|" + std::to_string(s.obstacles.size()) + (s.has_bounds ? "|bounds" : "|-");
    const RunSettings& r = c.run;
    out += "|" + FormatNumber(r.tolerance) + "|" + std::to_string(r.max_steps) + "|" +
           FormatNumber(r.dt) + "|" + r.record + "|" + std::to_string(r.max_points) + "|" +
           FormatNumber(r.max_wall_s) + "|" + std::to_string(r.max_recorded_steps);
    return out;
  } catch (const InputError& e) {
    return std::string("error: ") + e.what();
  }
}

// The resolver reads each section of a point apart and shares it between the points that set it
// alike; every point, good or bad, must come out exactly as ConfigDocument::Resolve makes it.
TEST_F(ConfigTest, PointResolverGivesEveryPointExactlyAsTheWholeDocumentDoes) {
  const std::string base = std::string(kGood) + "[solver]\nplugin = \"lower_bound\"\n";
  const std::vector<std::string> documents = {
      // Plugins swept as tables and by parameter; instance and run axes; a bad value in some
      // points (gain > 1, tolerance < 0, an explicit point beside the family).
      base +
          "[sweep]\ncontroller = [{plugin = \"go_to_goal\", gain = 0.25}, "
          "{plugin = \"text_param\", route = \"stay\"}, {plugin = \"go_to_goal\", gain = 2}]\n"
          "\"instance.L\" = [200, 300]\n\"run.tolerance\" = [0.5, -1]\n",
      base + "[sweep]\n\"controller.gain\" = [0, 0.5, 1, 1.5]\n\"instance.a_start\" = [[0, 1]]\n",
      // A [solver] made by an axis; [run] absent from the file.
      std::string("[world]\nplugin = \"kinematic\"\n[controller]\nplugin = \"go_to_goal\"\n") +
          "[instance]\nL = 9\nalpha_deg = 3\n[sweep]\n"
          "\"solver.plugin\" = [\"lower_bound\", \"no_such_solver\"]\n\"run.max_steps\" = [10, "
          "20]\n",
      // [controller] only from the sweep; a top-level axis (resolved as a whole point).
      std::string("[world]\nplugin = \"kinematic\"\n[instance]\nL = 9\nalpha_deg = 3\n") +
          "[sweep]\ncontroller = [{plugin = \"go_to_goal\"}, {plugin = \"nope\"}]\n"
          "name = [\"a\", \"b/c\"]\n",
      // A bad top level: every point says so.
      base + "colour = 3\n[sweep]\n\"instance.L\" = [1, 2]\n",
      "name = \"..\"\n" + std::string(kGood).substr(11) + "[sweep]\n\"instance.L\" = [1, 2]\n",
      // [scene]: a payload swept (one of them bad), obstacles swept beside [instance], a scene
      // made by an axis, and [instance] beside a swept payload (refused).
      std::string("[world]\nplugin = \"kinematic\"\n[controller]\nplugin = \"go_to_goal\"\n") +
          "[scene]\npolygon_sides = 3\npolygon_radius = 20\nstart = [0, 0, 0]\n"
          "goal = [100, 0, 90]\n[sweep]\n\"scene.polygon_sides\" = [2, 3, 1]\n"
          "\"scene.max_speed\" = [1, 2]\n",
      base +
          "[scene]\nobstacles = []\n[sweep]\n\"scene.obstacles\" = [[], "
          "[[[0, 0], [1, 0], [0, 1]]], [[[0, 0], [1, 1], [0, 1], [1, 0]]]]\n"
          "\"scene.bounds\" = [[[0, 0], [1, 1]], [[0, 0]]]\n",
      base +
          "[sweep]\nscene = [{obstacles = []}, {payload = [[0, 0], [1, 0]], start = [0, 0, "
          "0], goal = [5, 0, 0]}, {max_speeds = [1, 2]}]\n",
  };
  for (const std::string& text : documents) {
    SCOPED_TRACE(text);
    const ConfigDocument document(text, "cfg.toml", {"instance.max_speed=2"});
    const PointResolver resolver(document, registry());
    std::vector<std::vector<std::string>> points;
    try {
      const SweepPlan plan = SweepPlan::Parse(text, "cfg.toml");
      for (uint64_t i = 0; i < plan.size(); ++i) points.push_back(plan.Overrides(i));
    } catch (const InputError&) {
    }
    // And overrides no [sweep] makes: malformed, repeated, several of one section, out of order.
    points.emplace_back();
    points.push_back({"instance.L=oops", "controller.gain=0.5"});
    points.push_back({"controller.gain=0.5", "controller.gain=0.75", "instance.L=5"});
    points.push_back({"run.dt=0.5", "world.plugin=kinematic", "controller.count=7"});
    points.push_back({"instance.L 3"});
    points.push_back({"sweep.x=1"});
    points.push_back({" instance . L=3"});
    points.push_back({"instance={L = 1, alpha_deg = 2}"});
    for (int pass = 0; pass < 2; ++pass) {  // the second pass is served from the cache
      for (const std::vector<std::string>& point : points) {
        EXPECT_EQ(Everything([&](std::string* json) { return resolver.Resolve(point, json); }),
                  Everything([&](std::string*) { return document.Resolve(registry(), point); }))
            << Join(point, "; ");
      }
    }
  }
}

// Under ThreadSanitizer too (scripts/test): threads fill one resolver's cache at once.
TEST_F(ConfigTest, PointResolverServesManyThreadsAtOnce) {
  const std::string text = std::string(kGood) +
                           "[sweep]\n\"controller.gain\" = [0, 0.5, 1, 2]\n"
                           "\"instance.L\" = [100, 200, 300, 400, 500]\n";
  const SweepPlan plan = SweepPlan::Parse(text, "cfg.toml");
  const ConfigDocument document(text, "cfg.toml", {});
  std::vector<std::string> expected;
  for (uint64_t i = 0; i < plan.size(); ++i) {
    expected.push_back(
        Everything([&](std::string*) { return document.Resolve(registry(), plan.Overrides(i)); }));
  }
  const PointResolver resolver(document, registry());
  std::vector<std::vector<std::string>> got(4);
  std::vector<std::thread> threads;
  for (size_t t = 0; t < got.size(); ++t) {
    threads.emplace_back([&, t] {
      for (uint64_t i = 0; i < plan.size(); ++i) {
        const uint64_t point = (i + 5 * t) % plan.size();  // each thread from elsewhere
        got[t].push_back(Everything(
            [&](std::string* json) { return resolver.Resolve(plan.Overrides(point), json); }));
      }
    });
  }
  for (std::thread& thread : threads) thread.join();
  for (size_t t = 0; t < got.size(); ++t) {
    for (uint64_t i = 0; i < plan.size(); ++i) {
      EXPECT_EQ(got[t][i], expected[(i + 5 * t) % plan.size()]) << "thread " << t;
    }
  }
}

TEST_F(ConfigTest, PointResolverResolvesEachSectionOnceForThePointsThatShareIt) {
  const std::string text =
      std::string(kGood) +
      "[sweep]\n\"controller.gain\" = [0, 0.5, 1]\n"
      "\"instance.L\" = [100, 200, 300, 400]\n\"instance.alpha_deg\" = [1, 2]\n";
  const SweepPlan plan = SweepPlan::Parse(text, "cfg.toml");
  const PointResolver resolver(ConfigDocument(text, "cfg.toml", {}), registry());
  for (uint64_t i = 0; i < plan.size(); ++i) resolver.Resolve(plan.Overrides(i));
  const PointResolver::Counts counts = resolver.counts();
  // world, solver (none), scene (none), run and controller_b (none) once; 3 controllers; 4 x 2
  // instances.
  EXPECT_EQ(counts.sections_resolved, 1u + 1u + 1u + 1u + 1u + 3u + 8u);
  EXPECT_EQ(counts.sections_resolved + counts.sections_reused, 7 * plan.size());
  EXPECT_EQ(counts.whole_points, 0u);
}

}  // namespace
}  // namespace ladder
