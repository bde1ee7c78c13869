#include "sweep.h"

#include <gtest/gtest.h>

#include <set>

#include "error.h"
#include "plugin_harness.h"
#include "results_store.h"

namespace ladder {
namespace {

const PluginRegistry& Fixtures() {
  return testing::RegistryOf(std::string(LADDER_FIXTURE_ROOT) + "/plugins");
}

const std::string kBase = R"([world]
plugin = "kinematic"
[controller]
plugin = "go_to_goal"
[instance]
L = 200
alpha_deg = 10
)";

SweepPlan Plan(const std::string& sweep, uint64_t max_points = SweepPlan::kDefaultMaxPoints) {
  return SweepPlan::Parse(kBase + "[sweep]\n" + sweep, "s.toml", max_points);
}

std::string ErrorOf(const std::string& sweep) {
  try {
    const SweepPlan plan = Plan(sweep);
    ValidateSweep(plan, kBase + "[sweep]\n" + sweep, "s.toml", {}, Fixtures());
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

std::vector<std::string> ValuesOf(const SweepPlan& plan, size_t axis) {
  return plan.axes().at(axis).values;
}

TEST(SweepPlan, ConfigWithoutSweepIsOnePointWithNoOverrides) {
  const SweepPlan plan = SweepPlan::Parse(kBase, "s.toml");
  EXPECT_EQ(plan.size(), 1u);
  EXPECT_TRUE(plan.Overrides(0).empty());
  EXPECT_EQ(plan.PointKey(0), "");
}

TEST(SweepPlan, RangesAreInclusiveAndFloatingPointSafe) {
  const std::vector<std::string> tenths =
      ValuesOf(Plan("\"controller.gain\" = { from = 0, to = 1, step = 0.1 }"), 0);
  ASSERT_EQ(tenths.size(), 11u);
  EXPECT_EQ(tenths[3], "0.30000000000000004");  // 3 * 0.1, computed, not accumulated
  EXPECT_EQ(tenths.back(), "1");                // the end is hit exactly
  const std::vector<std::string> down =
      ValuesOf(Plan("\"instance.L\" = { from = 10, to = 0, step = -2 }"), 0);
  EXPECT_EQ(down, (std::vector<std::string>{"10", "8", "6", "4", "2", "0"}));
  const std::vector<std::string> one =
      ValuesOf(Plan("\"instance.L\" = { from = 5, to = 5, step = 1 }"), 0);
  EXPECT_EQ(one, (std::vector<std::string>{"5"}));
  EXPECT_EQ(ValuesOf(Plan("\"instance.alpha_deg\" = { from = 1, to = 90, step = 1 }"), 0).size(),
            90u);
}

TEST(SweepPlan, BadRangesAndListsAreRefusedBeforeAnythingRuns) {
  EXPECT_NE(ErrorOf("\"instance.L\" = { from = 0, to = 10, step = 0 }").find("step is 0"),
            std::string::npos);
  EXPECT_NE(ErrorOf("\"instance.L\" = { from = 0, to = 10, step = -1 }").find("wrong sign"),
            std::string::npos);
  EXPECT_NE(ErrorOf("\"instance.L\" = { from = 10, to = 0, step = 1 }").find("empty"),
            std::string::npos);
  EXPECT_NE(ErrorOf("\"instance.L\" = { from = 0, to = 10 }").find("'step' is missing"),
            std::string::npos);
  EXPECT_NE(
      ErrorOf("\"instance.L\" = { from = 0, to = 10, step = 1, by = 2 }").find("unknown key 'by'"),
      std::string::npos);
  EXPECT_NE(ErrorOf("\"instance.L\" = { from = \"a\", to = 10, step = 1 }").find("not a number"),
            std::string::npos);
  EXPECT_NE(ErrorOf("\"instance.L\" = []").find("empty list"), std::string::npos);
  EXPECT_NE(ErrorOf("\"instance.L\" = [1, 2, 1.0]").find("twice"), std::string::npos);
  EXPECT_NE(ErrorOf("\"instance.L\" = 5").find("must be a list"), std::string::npos);
  EXPECT_NE(ErrorOf("\"instance.L\" = [1, 2]").find("(no error)"), std::string::npos);
}

TEST(SweepPlan, PointsAreTheCartesianProductWithTheLastAxisFastest) {
  const SweepPlan plan =
      Plan("\"instance.L\" = [200, 400, 800]\n\"instance.alpha_deg\" = [1, 2]\n");
  ASSERT_EQ(plan.size(), 6u);
  // Axes sorted by key: instance.L, then instance.alpha_deg.
  EXPECT_EQ(plan.axes()[0].key, "instance.L");
  EXPECT_EQ(plan.PointKey(0), "instance.L=200; instance.alpha_deg=1");
  EXPECT_EQ(plan.PointKey(1), "instance.L=200; instance.alpha_deg=2");
  EXPECT_EQ(plan.PointKey(5), "instance.L=800; instance.alpha_deg=2");
  std::set<std::string> keys;
  for (uint64_t i = 0; i < plan.size(); ++i) keys.insert(plan.PointKey(i));
  EXPECT_EQ(keys.size(), plan.size());
  // The same config always gives the same order.
  const SweepPlan again =
      Plan("\"instance.alpha_deg\" = [1, 2]\n\"instance.L\" = [200, 400, 800]\n");
  for (uint64_t i = 0; i < plan.size(); ++i) EXPECT_EQ(again.PointKey(i), plan.PointKey(i));
}

TEST(SweepPlan, NumbersHaveOneCanonicalTextWhateverTheirTomlType) {
  const SweepPlan plan = Plan("\"instance.L\" = [200.0, 400]\n");
  EXPECT_EQ(plan.axes()[0].values, (std::vector<std::string>{"200", "400"}));
}

TEST(SweepPlan, ListOfTablesReplacesTheWholeSectionPerPoint) {
  const std::string sweep =
      "controller = [{ plugin = \"go_to_goal\", gain = 0.5 }, { plugin = \"throws_in_compute\" "
      "}]\n";
  const SweepPlan plan = Plan(sweep);
  ASSERT_EQ(plan.size(), 2u);
  EXPECT_EQ(plan.PointKey(0), "controller={gain = 0.5, plugin = \"go_to_goal\"}");
  const ExperimentConfig c0 = ParseConfig(kBase, "s.toml", plan.Overrides(0), Fixtures());
  EXPECT_EQ(c0.controller.plugin->name(), "go_to_goal");
  EXPECT_EQ(c0.controller.values.numbers[0], 0.5);
  const ExperimentConfig c1 = ParseConfig(kBase, "s.toml", plan.Overrides(1), Fixtures());
  EXPECT_EQ(c1.controller.plugin->name(), "throws_in_compute");
}

// A stored point key gives back the plan's swept keys, in order, whatever their values hold:
// "; " and "=" in strings (with escaped quotes), arrays and inline tables.
TEST(SweepPlan, ThePointKeyGivesBackTheSweptKeysWhateverTheirValuesHold) {
  const SweepPlan plan = Plan(
      "\"scene.file\" = [\"a; b=c.toml\", 'd; e.toml', \"q\\\"; x=y.toml\"]\n"
      "controller = [{ plugin = \"go_to_goal\", note = \"x; y=z\" }, { plugin = \"go_to_goal\" }]\n"
      "\"scene.obstacles\" = [[], [[[0, 0], [1, 0], [0, 1]]]]\n"
      "\"instance.L\" = [200, 400]\n");
  ASSERT_EQ(plan.size(), 24u);
  std::vector<std::string> keys;  // the axes' keys, in the plan's order
  for (const auto& axis : plan.axes()) keys.push_back(axis.key);
  EXPECT_EQ(std::set<std::string>(keys.begin(), keys.end()),
            (std::set<std::string>{"scene.file", "controller", "scene.obstacles", "instance.L"}));
  for (uint64_t i = 0; i < plan.size(); ++i) {
    EXPECT_EQ(SweptKeysOfPointKey(plan.PointKey(i)), keys) << plan.PointKey(i);
  }
  EXPECT_TRUE(SweptKeysOfPointKey("").empty());
  EXPECT_EQ(SweptKeysOfPointKey("instance.L=200"), std::vector<std::string>{"instance.L"});
}

TEST(SweepPlan, TooManyPointsAreRefusedWithTheLimit) {
  try {
    Plan(
        "\"instance.L\" = { from = 0, to = 999, step = 1 }\n\"instance.alpha_deg\" = { from = 0, "
        "to = 99, step = 1 }\n",
        50000);
    FAIL() << "100000 points were accepted under a limit of 50000";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("50000"), std::string::npos) << e.what();
  }
  const std::string big = kBase + "[run]\nmax_points = 3\n[sweep]\n\"instance.L\" = [1, 2, 3, 4]\n";
  EXPECT_THROW(SweepPlan::Parse(big, "s.toml"), InputError);
  // The default limit is ten million.
  EXPECT_EQ(SweepPlan::kDefaultMaxPoints, 10'000'000u);
}

// [run] max_points is checked once, by the config reader's code for every engine key: the plan
// refuses a bad one in the words and at the place a resolved config does.
TEST(SweepPlan, MaxPointsIsCheckedAsTheConfigChecksIt) {
  const std::string zero = kBase + "[run]\nmax_points = 0\n[sweep]\n\"instance.L\" = [1, 2]\n";
  std::string plan_error;
  try {
    SweepPlan::Parse(zero, "s.toml");
  } catch (const InputError& e) {
    plan_error = e.what();
  }
  EXPECT_EQ(plan_error.rfind("s.toml:9:14: run.max_points = 0 is out of range; [run] declares "
                             "max_points (int, default 10000000, range [1, "
                             "9223372036854775807]) — ",
                             0),
            0u)
      << plan_error;
  std::string config_error;
  try {
    ConfigDocument(zero, "s.toml", {}).Resolve(Fixtures());
  } catch (const InputError& e) {
    config_error = e.what();
  }
  EXPECT_EQ(plan_error, config_error);
  EXPECT_THROW(SweepPlan::Parse(kBase + "[run]\nmax_points = \"3\"\n", "s.toml"), InputError);
  // An integral float is an int, as for a plugin's int parameter.
  const std::string two = kBase + "[run]\nmax_points = 2.0\n[sweep]\n\"instance.L\" = [1, 2, 3]\n";
  try {
    SweepPlan::Parse(two, "s.toml");
    ADD_FAILURE() << "3 points were accepted under max_points = 2.0";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("more than 2 points"), std::string::npos) << e.what();
  }
  // A [run] that is not a table is the config reader's to refuse.
  EXPECT_EQ(SweepPlan::Parse("run = 3\n" + kBase, "s.toml").size(), 1u);
}

// --set run.max_points sets a sweep's limit as it sets the key of a resolved config: the last one
// wins over the file, and a bad one is refused in the config's words, naming the --set.
TEST(SweepPlan, SetRunMaxPointsWinsOverTheFile) {
  const std::string big = kBase + "[run]\nmax_points = 3\n[sweep]\n\"instance.L\" = [1, 2, 3, 4]\n";
  const uint64_t kLimit = SweepPlan::kDefaultMaxPoints;
  EXPECT_THROW(SweepPlan::Parse(big, "s.toml", kLimit, {"controller.gain=2"}), InputError);
  EXPECT_EQ(SweepPlan::Parse(big, "s.toml", kLimit, {"run.max_points=4"}).size(), 4u);
  EXPECT_EQ(
      SweepPlan::Parse(big, "s.toml", kLimit, {"run.max_points=2", " run.max_points = 5"}).size(),
      4u);
  EXPECT_THROW(SweepPlan::Parse(big, "s.toml", kLimit, {"run.max_points=5", "run.max_points=2"}),
               InputError);
  const std::string small = kBase + "[sweep]\n\"instance.L\" = [1, 2, 3]\n";
  EXPECT_THROW(SweepPlan::Parse(small, "s.toml", kLimit, {"run.max_points=2"}), InputError);
  std::string plan_error, config_error;
  try {
    SweepPlan::Parse(small, "s.toml", kLimit, {"run.max_points=0"});
  } catch (const InputError& e) {
    plan_error = e.what();
  }
  try {
    ConfigDocument(small, "s.toml", {"run.max_points=0"}).Resolve(Fixtures());
  } catch (const InputError& e) {
    config_error = e.what();
  }
  EXPECT_EQ(plan_error.rfind("--set run.max_points", 0), 0u) << plan_error;
  EXPECT_EQ(plan_error, config_error);
}

// Found by tests/fuzz (sweep_grammar): a range's values were all made before the limit was
// checked, so { from = 0, to = 1e9, step = 1 } asked for some 32 GB under any max_points.
TEST(SweepPlan, ARangeOverTheLimitIsRefusedBeforeItsValuesAreMade) {
  try {
    Plan("\"instance.L\" = [1, 2]\n\"instance.alpha_deg\" = { from = 0, to = 1e9, step = 1 }\n",
         10);
    FAIL() << "a range of a billion values was accepted under a limit of 10";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("the sweep has more than 10 points"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(
      Plan("\"instance.L\" = [1, 2]\n\"instance.x\" = { from = 1, to = 5, step = 1 }\n", 10).size(),
      10u);
}

// Values listed twice were found by comparing every pair: a range of 200000 values took 25 s, and
// one of the ten million that the default limit allows would take more than a day.
TEST(SweepPlan, AxesOfManyValuesAreCheckedForRepeatsInLinearTime) {
  EXPECT_EQ(Plan("\"instance.L\" = { from = 1, to = 200000, step = 1 }\n").size(), 200000u);
  EXPECT_THROW(Plan("\"instance.L\" = { from = 1e17, to = 1.0000000000000002e17, step = 1 }\n"),
               InputError);  // from + i * step rounds to the same double
}

// Found by tests/fuzz (sweep_grammar): the canonical text of these values was not TOML, so a
// point's override (applied as --set) took it for a bare string, quotes and all.
TEST(SweepPlan, CanonicalValuesReadBackAsTheSameValues) {
  const SweepPlan strings = Plan("\"controller.label\" = [\"a\\rb\", \"c\\u0001\\u007f\"]\n");
  EXPECT_EQ(ValuesOf(strings, 0),
            (std::vector<std::string>{"\"a\\u000Db\"", "\"c\\u0001\\u007F\""}));
  const std::string text_param = R"([world]
plugin = "kinematic"
[controller]
plugin = "text_param"
[instance]
L = 200
alpha_deg = 10
)";
  EXPECT_EQ(ParseConfig(text_param, "s.toml", strings.Overrides(0), Fixtures())
                .controller.values.texts[2],
            "a\rb");
  EXPECT_EQ(ParseConfig(text_param, "s.toml", strings.Overrides(1), Fixtures())
                .controller.values.texts[2],
            "c\x01\x7f");
  const SweepPlan huge = Plan("\"instance.L\" = [12345678901234567000.0, 4611686018427387904.0]\n");
  EXPECT_EQ(ValuesOf(huge, 0),
            (std::vector<std::string>{"12345678901234567168.0", "4611686018427387904"}));
  EXPECT_EQ(ParseConfig(kBase, "s.toml", huge.Overrides(0), Fixtures()).instance.L,
            12345678901234567168.0);
  EXPECT_EQ(ParseConfig(kBase, "s.toml", huge.Overrides(1), Fixtures()).instance.L,
            4611686018427387904.0);
  // An integer beyond 2^53 in a range is read as the nearest double (it escaped as
  // std::bad_optional_access).
  EXPECT_EQ(ValuesOf(Plan("\"instance.L\" = { from = 9007199254740993, to = 9007199254740996, "
                          "step = 2 }\n"),
                     0),
            (std::vector<std::string>{"9007199254740992", "9007199254740994", "9007199254740996"}));
}

TEST(ValidateSweep, UnknownKeysAndBadValuesNameThePoint) {
  std::string e = ErrorOf("\"instance.speed\" = [1, 2]\n");
  EXPECT_NE(e.find("sweep point instance.speed=1"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key 'instance.speed'"), std::string::npos) << e;
  e = ErrorOf("\"controller.gain\" = [0.5, 7]\n");
  EXPECT_NE(e.find("sweep point controller.gain=7"), std::string::npos) << e;
  EXPECT_NE(e.find("out of range"), std::string::npos) << e;
  e = ErrorOf("\"instance.alpha_deg\" = [10, 200]\n");
  EXPECT_NE(e.find("instance.alpha_deg = 200 is out of range; [instance] declares alpha_deg "
                   "(double, no default, range [0, 180])"),
            std::string::npos)
      << e;
  e = ErrorOf("\"controller.plugin\" = [\"go_to_goal\", \"nope\"]\n");
  EXPECT_NE(e.find("unknown controller plugin 'nope'"), std::string::npos) << e;
}

TEST(ValidateSweep, LargeSweepsCheckEveryValueOfEveryAxis) {
  const std::string sweep =
      "\"instance.L\" = { from = 1, to = 400, step = 1 }\n\"controller.gain\" = [0.1, 0.2, 3]\n";
  const SweepPlan plan = Plan(sweep);
  ASSERT_EQ(plan.size(), 1200u);
  EXPECT_THROW(ValidateSweep(plan, kBase + "[sweep]\n" + sweep, "s.toml", {}, Fixtures(), 100),
               InputError);
}

TEST(SweepPlan, MinusZeroAndZeroAreOnePoint) {
  EXPECT_NE(ErrorOf("\"instance.alpha_deg\" = [0.0, -0.0]\n").find("lists the value 0 twice"),
            std::string::npos);
  const SweepPlan plan = Plan("\"instance.alpha_deg\" = [-0.0, 5]\n");
  EXPECT_EQ(plan.PointKey(0), "instance.alpha_deg=0");
  EXPECT_EQ(ValuesOf(Plan("controller = [{plugin = \"go_to_goal\", gain = -0.0}]\n"), 0),
            (std::vector<std::string>{"{gain = 0, plugin = \"go_to_goal\"}"}));
  EXPECT_EQ(ValuesOf(Plan("\"instance.L\" = { from = -1, to = 1, step = 1 }\n"), 0),
            (std::vector<std::string>{"-1", "0", "1"}));
}

// Each point used to parse the whole config text again, [sweep] included: checking a list of
// 1000 values took 3.3 s, of 3000 values 30 s. tests/bench/sweep_bench.cc times it.
TEST(ValidateSweep, ParsesTheConfigTextOnceWhateverTheNumberOfPoints) {
  std::string values;
  for (int i = 0; i < 3000; ++i) values += (i > 0 ? ", " : "") + std::to_string(200 + i);
  const std::string text = kBase + "[sweep]\n\"instance.L\" = [" + values + "]\n";
  const SweepPlan plan = SweepPlan::Parse(text, "s.toml");
  const uint64_t before = ConfigDocument::TextParses();
  const SweepCheck check = ValidateSweep(plan, text, "s.toml", {}, Fixtures());
  EXPECT_EQ(ConfigDocument::TextParses() - before, 1u);
  EXPECT_TRUE(check.every_point);
  EXPECT_EQ(check.checked, 3000u);
}

// Points are read from copies of one parsed document, which toml++ makes without source
// positions; messages about the file's own values must still say where they are.
TEST(ValidateSweep, MessagesAboutTheFileKeepTheirLineAndColumnInEveryPoint) {
  std::string e = ErrorOf("\"instance.L\" = [200, 300]\n[run]\ntolerance = -1\n");
  EXPECT_NE(e.find("sweep point instance.L=200: s.toml:11:13: run.tolerance = -1 is out of range"),
            std::string::npos)
      << e;
  const std::string points =
      "[world]\nplugin = \"kinematic\"\n[controller]\nplugin = \"go_to_goal\"\n[instance]\n"
      "a_start = [0, 100]\nb_start = [0, 0]\na_goal = [300, nan]\nb_goal = [300, 0]\n"
      "[sweep]\n\"controller.gain\" = [0.5, 1]\n";
  try {
    ValidateSweep(SweepPlan::Parse(points, "p.toml"), points, "p.toml", {}, Fixtures());
    ADD_FAILURE() << "a NaN coordinate was accepted";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what())
                  .find("sweep point controller.gain=0.5: p.toml:8:16: instance.a_goal = nan is "
                        "not a finite number"),
              std::string::npos)
        << error.what();
  }
  e = ErrorOf("\"controller.gain\" = [0.5, 1]\n\"instance.speed\" = [1]\n");
  EXPECT_NE(e.find("sweep point controller.gain=0.5; instance.speed=1: s.toml:10:20: unknown key"),
            std::string::npos)
      << e;
}

// Beyond the exhaustive limit only samples are checked: --dry-run must not call that "all valid".
TEST(ValidateSweep, SaysHowManyPointsItChecked) {
  const std::string sweep =
      "\"instance.L\" = { from = 1, to = 400, step = 1 }\n\"controller.gain\" = [0.1, 0.2, 0.3]\n";
  const SweepPlan plan = Plan(sweep);
  SweepCheck check =
      ValidateSweep(plan, kBase + "[sweep]\n" + sweep, "s.toml", {}, Fixtures(), 100);
  EXPECT_FALSE(check.every_point);
  EXPECT_EQ(check.checked, 1u + 399u + 2u);  // the first point, then each other value of each axis
  check = ValidateSweep(plan, kBase + "[sweep]\n" + sweep, "s.toml", {}, Fixtures());
  EXPECT_TRUE(check.every_point);
  EXPECT_EQ(check.checked, 1200u);
}

TEST(ValidateSweep, RefusesARecordedRunThatMayKeepMoreStepsThanTheCap) {
  const std::string run = "[run]\nmax_steps = 2000\nmax_recorded_steps = 1000\nrecord = ";
  const std::string sweep = "[sweep]\n\"instance.L\" = [200, 300]\n";
  auto error_of = [&](const std::string& filter) -> std::string {
    const std::string text = kBase + run + filter + "\n" + sweep;
    try {
      ValidateSweep(SweepPlan::Parse(text, "s.toml"), text, "s.toml", {}, Fixtures());
    } catch (const InputError& e) {
      return e.what();
    }
    return "(no error)";
  };
  const std::string e = error_of("'instance.L == 300'");
  EXPECT_NE(e.find("sweep point instance.L=300: [run] record selects a run that may take "
                   "run.max_steps = 2000 steps, more than run.max_recorded_steps = 1000"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("raise run.max_recorded_steps"), std::string::npos) << e;
  EXPECT_EQ(error_of("'instance.L == 250'"), "(no error)");  // records no run
  EXPECT_EQ(error_of("\"none\""), "(no error)");
}

// Every point of a plan, as text.
std::vector<std::string> PointsOf(const SweepPlan& plan) {
  std::vector<std::string> out;
  for (uint64_t i = 0; i < plan.size(); ++i) out.push_back(plan.PointKey(i));
  return out;
}

SweepPlan CommandLine(const std::vector<std::string>& sweeps, const std::string& sweep = "") {
  return SweepPlan::Parse(kBase + (sweep.empty() ? "" : "[sweep]\n" + sweep), "s.toml",
                          SweepPlan::kDefaultMaxPoints, {}, sweeps);
}

std::string CommandLineError(const std::vector<std::string>& sweeps) {
  try {
    CommandLine(sweeps);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

// A --sweep gives the points the same axis gives in [sweep], in the same order, whatever order
// the axes come in on the command line: ranges, lists of numbers, bare words, quoted strings and
// tables.
TEST(SweepPlan, CommandLineSweepsGiveThePointsOfTheSameAxesInTheFile) {
  EXPECT_EQ(PointsOf(CommandLine({"instance.alpha_deg=1:90:1"})),
            PointsOf(Plan("\"instance.alpha_deg\" = { from = 1, to = 90, step = 1 }\n")));
  EXPECT_EQ(PointsOf(CommandLine({"instance.L=200:1600:200", "controller.gain=0,0.5,1"})),
            PointsOf(Plan("\"controller.gain\" = [0, 0.5, 1]\n"
                          "\"instance.L\" = { from = 200, to = 1600, step = 200 }\n")));
  EXPECT_EQ(PointsOf(CommandLine({"controller.gain=0,0.5,1", "instance.L=200:1600:200"})),
            PointsOf(CommandLine({"instance.L=200:1600:200", "controller.gain=0,0.5,1"})));
  EXPECT_EQ(PointsOf(CommandLine({"world.plugin=kinematic, \"kinematic2\""})),
            PointsOf(Plan("\"world.plugin\" = [\"kinematic\", \"kinematic2\"]\n")));
  EXPECT_EQ(PointsOf(CommandLine({"controller={ plugin = \"go_to_goal\", gain = 0.5 },{ plugin "
                                  "= \"go_to_goal\" }"})),
            PointsOf(Plan("controller = [{ plugin = \"go_to_goal\", gain = 0.5 }, { plugin = "
                          "\"go_to_goal\" }]\n")));
  EXPECT_EQ(PointsOf(CommandLine({"instance.alpha_deg=-10:10:5"})),
            PointsOf(Plan("\"instance.alpha_deg\" = [-10, -5, 0, 5, 10]\n")));
  EXPECT_EQ(PointsOf(CommandLine({"instance.alpha_deg=90:10:-40"})),
            PointsOf(Plan("\"instance.alpha_deg\" = [90, 50, 10]\n")));
  // A one-value list is a sweep of one point (as [a] in the file).
  EXPECT_EQ(PointsOf(CommandLine({"instance.L=400"})), PointsOf(Plan("\"instance.L\" = [400]\n")));
}

// A --sweep of a key the file sweeps replaces that axis; the file's other axes stay.
TEST(SweepPlan, ACommandLineSweepReplacesTheFilesAxisOfItsKey) {
  const std::string file = "\"instance.L\" = [200, 400]\n\"instance.alpha_deg\" = [1, 2]\n";
  EXPECT_EQ(PointsOf(CommandLine({"instance.alpha_deg=10,20,30"}, file)),
            PointsOf(Plan("\"instance.L\" = [200, 400]\n\"instance.alpha_deg\" = [10, 20, 30]\n")));
  // The last of two --sweep of one key wins, as the last --set does.
  EXPECT_EQ(PointsOf(CommandLine({"instance.L=1,2", "instance.L=3:5:1"})),
            PointsOf(Plan("\"instance.L\" = [3, 4, 5]\n")));
}

TEST(SweepPlan, BadCommandLineSweepsAreRefusedWithTheArgumentAndAnExample) {
  EXPECT_EQ(CommandLineError({"instance.alpha_deg"}),
            "--sweep 'instance.alpha_deg': give KEY=VALUES, a range FROM:TO:STEP or a list "
            "A,B,...: e.g. --sweep instance.alpha_deg=1:90:1 or --sweep controller.c=0,0.5,1");
  EXPECT_EQ(CommandLineError({"=1,2"}).substr(0, 22), "--sweep '=1,2': give K");
  EXPECT_EQ(CommandLineError({"instance.L="}),
            "--sweep 'instance.L=': no values after '='; give a range FROM:TO:STEP or a list "
            "A,B,...");
  EXPECT_EQ(CommandLineError({"instance.L=1:9"}),
            "--sweep 'instance.L=1:9': a range is FROM:TO:STEP, three numbers, e.g. 1:90:1; this "
            "one has 2 parts");
  EXPECT_EQ(CommandLineError({"instance.L=1:x:1"}),
            "--sweep 'instance.L=1:x:1': the range's to 'x' is not a number; a range is "
            "FROM:TO:STEP, e.g. 1:90:1");
  EXPECT_EQ(CommandLineError({"instance.L=1:9:0"}),
            "--sweep 'instance.L=1:9:0': the range's step is 0; give a step != 0");
  EXPECT_EQ(CommandLineError({"instance.L=9:1:1"}),
            "--sweep 'instance.L=9:1:1': the range from 9 to 1 with step 1 is empty (the step "
            "has the wrong sign)");
  EXPECT_EQ(CommandLineError({"instance.L=1,,2"}),
            "--sweep 'instance.L=1,,2': an empty value in the list; separate values by single "
            "commas");
  EXPECT_EQ(CommandLineError({"instance.L=1,2,1"}),
            "--sweep 'instance.L=1,2,1' lists the value 1 twice");
  EXPECT_EQ(CommandLineError({"instance..L=1,2"}),
            "--sweep 'instance..L=1,2' is not a dotted config key");
  EXPECT_EQ(CommandLineError({"instance.L=0:1e12:1"}),
            "--sweep 'instance.L=0:1e12:1': the range has more than a billion values");
  // Quoted, a colon is text, not a range.
  EXPECT_EQ(PointsOf(CommandLine({"world.plugin=\"a:b\""})),
            std::vector<std::string>{"world.plugin=\"a:b\""});
}

}  // namespace
}  // namespace ladder
