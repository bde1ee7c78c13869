#include "record_filter.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "error.h"

namespace ladder {
namespace {

using nlohmann::ordered_json;

ordered_json Config() {
  return ordered_json::parse(R"({
    "world": {"plugin": "ideal_spring", "k": 10.0, "normalize_by_length": true},
    "controller": {"plugin": "alg2", "s": 3.0, "c": 0.5},
    "solver": {"plugin": "chen_optimal", "end_tolerance": 1e-9},
    "instance": {"ladder_length": 100.0, "robot_radius": 10.0, "max_speed": 1.0, "L": 200.0,
                 "alpha_deg": 45.0},
    "run": {"tolerance": 0.5, "max_steps": 100000, "dt": 1.0, "record": "..."}
  })");
}

// Config() with instance.L set to `l`.
ordered_json WithL(double l) {
  ordered_json config = Config();
  config["instance"]["L"] = l;
  return config;
}

bool Matches(const std::string& filter, const ordered_json& config = Config()) {
  return RecordFilter::Parse(filter).Matches(config);
}

std::string ErrorOf(const std::string& filter) {
  try {
    RecordFilter::Parse(filter);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(RecordFilter, NoneRecordsNothingAndAllRecordsEverything) {
  const RecordFilter none = RecordFilter::Parse("none");
  EXPECT_TRUE(none.records_nothing());
  EXPECT_FALSE(none.Matches(Config()));
  EXPECT_FALSE(none.Matches(ordered_json::object()));
  EXPECT_TRUE(none.Keys().empty());

  const RecordFilter all = RecordFilter::Parse("  all\n");
  EXPECT_FALSE(all.records_nothing());
  EXPECT_TRUE(all.Matches(Config()));
  EXPECT_TRUE(all.Matches(ordered_json::object()));
  EXPECT_TRUE(all.Keys().empty());

  const RecordFilter some = RecordFilter::Parse("instance.L == 1");
  EXPECT_FALSE(some.records_nothing());
  EXPECT_FALSE(some.Matches(Config()));
  EXPECT_FALSE(RecordFilter::Parse(" none ").Matches(Config()));

  // Only special as the whole text.
  EXPECT_THROW(RecordFilter::Parse("none || instance.L == 200"), InputError);
  EXPECT_THROW(RecordFilter::Parse("(all)"), InputError);
  EXPECT_THROW(RecordFilter::Parse("None"), InputError);
}

TEST(RecordFilter, EachOperatorOnNumbers) {
  struct Case {
    const char* filter;
    bool expected;
  };
  const Case cases[] = {
      {"instance.L == 200", true},       {"instance.L == 200.0", true},
      {"instance.L == 2e2", true},       {"instance.L == 201", false},
      {"instance.L != 200", false},      {"instance.L != 201", true},
      {"instance.L < 201", true},        {"instance.L < 200", false},
      {"instance.L < 199", false},       {"instance.L <= 200", true},
      {"instance.L <= 199.5", false},    {"instance.L > 199", true},
      {"instance.L > 200", false},       {"instance.L >= 200", true},
      {"instance.L >= 200.5", false},    {"run.max_steps == 100000", true},
      {"run.max_steps > 99999.5", true}, {"solver.end_tolerance == 1e-9", true},
      {"controller.c == 0.5", true},     {"controller.c > -1", true},
      {"controller.c < +1", true},       {"controller.c == 5E-1", true},
  };
  for (const Case& c : cases) {
    EXPECT_EQ(Matches(c.filter), c.expected) << c.filter;
  }
  EXPECT_TRUE(Matches("instance.L == -3", WithL(-3)));
  EXPECT_TRUE(Matches("instance.L < -2.5", WithL(-3)));
  EXPECT_TRUE(Matches("instance.L == 0", WithL(-0.0)));
}

TEST(RecordFilter, NumbersMatchWithinTolerance) {
  EXPECT_TRUE(Matches("instance.L == 45", WithL(1 + 44 * 1.0)));
  EXPECT_TRUE(Matches("instance.L == 0.3", WithL(0.1 * 3)));
  EXPECT_FALSE(Matches("instance.L != 0.3", WithL(0.1 * 3)));
  EXPECT_TRUE(Matches("instance.L in [0.1, 0.3]", WithL(0.1 * 3)));
  // The ordering operators agree with the tolerant equality.
  EXPECT_TRUE(Matches("instance.L <= 0.3", WithL(0.1 * 3)));
  EXPECT_TRUE(Matches("instance.L >= 0.3", WithL(0.1 * 3)));
  EXPECT_FALSE(Matches("instance.L > 0.3", WithL(0.1 * 3)));
  EXPECT_FALSE(Matches("instance.L < 0.3", WithL(0.1 * 3)));
  // Relative 1e-9 for large values, absolute 1e-9 below 1.
  EXPECT_TRUE(Matches("instance.L == 200", WithL(200 * (1 + 4e-10))));
  EXPECT_FALSE(Matches("instance.L == 200", WithL(200 * (1 + 4e-9))));
  EXPECT_TRUE(Matches("instance.L != 200", WithL(200 * (1 + 4e-9))));
  EXPECT_TRUE(Matches("instance.L == 0", WithL(5e-10)));
  EXPECT_FALSE(Matches("instance.L == 0", WithL(5e-9)));

  // Swept values from + i * step match the decimals one writes for them.
  for (int i = 0; i <= 200; ++i) {
    const double swept = -1.0 + i * 0.1;
    const int tenths = -10 + i;
    char written[32];
    std::snprintf(written, sizeof written, "%s%d.%d", tenths < 0 ? "-" : "", std::abs(tenths) / 10,
                  std::abs(tenths) % 10);
    const std::string literal = written;
    EXPECT_TRUE(Matches("instance.L == " + literal, WithL(swept))) << literal;
    EXPECT_FALSE(Matches("instance.L != " + literal, WithL(swept))) << literal;
    EXPECT_TRUE(Matches("instance.L <= " + literal + " && instance.L >= " + literal, WithL(swept)))
        << literal;
    EXPECT_FALSE(Matches("instance.L == " + literal, WithL(swept + 0.05))) << literal;
  }
}

TEST(RecordFilter, ExactlyOneOfLessEqualGreaterHolds) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> value(-1000, 1000);
  std::uniform_int_distribution<int> pick(0, 2);
  for (int i = 0; i < 300; ++i) {
    const double literal = std::round(value(rng) * 8) / 8;  // exactly written below
    double l = value(rng);
    if (pick(rng) == 0) l = literal * (1 + 1e-12);  // equal within tolerance
    const ordered_json config = WithL(l);
    const std::string lit = std::to_string(literal);
    const bool lt = Matches("instance.L < " + lit, config);
    const bool eq = Matches("instance.L == " + lit, config);
    const bool gt = Matches("instance.L > " + lit, config);
    EXPECT_EQ(lt + eq + gt, 1) << l << " vs " << lit;
    EXPECT_EQ(Matches("instance.L <= " + lit, config), lt || eq);
    EXPECT_EQ(Matches("instance.L >= " + lit, config), gt || eq);
    EXPECT_EQ(Matches("instance.L != " + lit, config), !eq);
  }
}

TEST(RecordFilter, InAndNotIn) {
  EXPECT_TRUE(Matches("instance.L in [100, 200, 300]"));
  EXPECT_TRUE(Matches("instance.L in [200]"));
  EXPECT_FALSE(Matches("instance.L in [100, 300]"));
  EXPECT_FALSE(Matches("instance.L not in [100, 200, 300]"));
  EXPECT_TRUE(Matches("instance.L not in [100, 300]"));
  EXPECT_TRUE(Matches("controller.plugin in [\"alg1\", \"alg2\"]"));
  EXPECT_FALSE(Matches("controller.plugin not in [\"alg1\", \"alg2\"]"));
  EXPECT_TRUE(Matches("controller.plugin not in [\"alg1\", \"alg3\"]"));
  EXPECT_TRUE(Matches("world.normalize_by_length in [true]"));
  EXPECT_TRUE(Matches("world.normalize_by_length not in [false]"));
  // Mixed lists compare each value by type; a list with no value of the key's type is false.
  EXPECT_TRUE(Matches("instance.L in [\"200\", 200]"));
  EXPECT_FALSE(Matches("instance.L in [\"200\", true]"));
  EXPECT_TRUE(Matches("instance.L not in [\"200\", 100]"));
  EXPECT_FALSE(Matches("instance.L not in [\"200\", true]"));
  // Every list value is compared, not only the first.
  for (int i = 1; i <= 10; ++i) {
    std::string list;
    for (int j = 1; j <= 10; ++j) list += (j > 1 ? ", " : "") + std::to_string(j * 100);
    const ordered_json config = WithL(i * 100);
    EXPECT_TRUE(Matches("instance.L in [" + list + "]", config)) << i;
    EXPECT_FALSE(Matches("instance.L not in [" + list + "]", config)) << i;
  }
}

TEST(RecordFilter, AndBindsTighterThanOr) {
  // a: true, b: true, c: false.
  const std::string a = "instance.L == 200";
  const std::string b = "controller.s == 3";
  const std::string c = "world.k == 11";
  ASSERT_TRUE(Matches(a));
  ASSERT_TRUE(Matches(b));
  ASSERT_FALSE(Matches(c));
  EXPECT_TRUE(Matches(a + " || " + b + " && " + c));  // a || (b && c)
  EXPECT_FALSE(Matches("(" + a + " || " + b + ") && " + c));
  EXPECT_TRUE(Matches(c + " && " + b + " || " + a));  // (c && b) || a
  EXPECT_FALSE(Matches(c + " && (" + b + " || " + a + ")"));
  // ! binds tighter than && and ||.
  EXPECT_FALSE(Matches("!" + a + " || " + c));  // (!a) || c
  EXPECT_TRUE(Matches("!(" + a + " && " + c + ")"));
  EXPECT_FALSE(Matches("!" + a + " && " + c + " || " + c));
}

TEST(RecordFilter, NotNegates) {
  EXPECT_FALSE(Matches("!instance.L == 200"));
  EXPECT_TRUE(Matches("!instance.L == 201"));
  EXPECT_TRUE(Matches("!!instance.L == 200"));
  EXPECT_TRUE(Matches("! ! instance.L == 200"));
  EXPECT_FALSE(Matches("!(instance.L == 200)"));
  EXPECT_TRUE(Matches("!(!(instance.L == 200))"));
}

TEST(RecordFilter, StringsAndBools) {
  EXPECT_TRUE(Matches("world.plugin == \"ideal_spring\""));
  EXPECT_FALSE(Matches("world.plugin == \"ideal\""));
  EXPECT_FALSE(Matches("world.plugin == \"Ideal_spring\""));
  EXPECT_TRUE(Matches("world.plugin != \"ideal\""));
  EXPECT_FALSE(Matches("world.plugin != \"ideal_spring\""));
  EXPECT_TRUE(Matches("world.normalize_by_length == true"));
  EXPECT_FALSE(Matches("world.normalize_by_length == false"));
  EXPECT_TRUE(Matches("world.normalize_by_length != false"));

  ordered_json config = Config();
  config["world"]["plugin"] = "quote\" and \\ backslash";
  EXPECT_TRUE(Matches(R"(world.plugin == "quote\" and \\ backslash")", config));
  EXPECT_FALSE(Matches(R"(world.plugin == "quote\" and \\\\ backslash")", config));
  config["world"]["plugin"] = "";
  EXPECT_TRUE(Matches(R"(world.plugin == "")", config));

  // Strings and bools cannot be ordered: refused when parsed.
  for (const char* op : {"<", "<=", ">", ">="}) {
    EXPECT_THROW(RecordFilter::Parse(std::string("world.plugin ") + op + " \"a\""), InputError);
    EXPECT_THROW(RecordFilter::Parse(std::string("world.normalize_by_length ") + op + " true"),
                 InputError);
  }
}

TEST(RecordFilter, TypeMismatchIsFalse) {
  EXPECT_FALSE(Matches("instance.L == \"200\""));
  EXPECT_FALSE(Matches("instance.L != \"200\""));
  EXPECT_FALSE(Matches("world.plugin == 1"));
  EXPECT_FALSE(Matches("world.plugin != 1"));
  EXPECT_FALSE(Matches("world.plugin < 1"));
  // A bool is not a number.
  EXPECT_FALSE(Matches("world.normalize_by_length == 1"));
  EXPECT_FALSE(Matches("world.normalize_by_length != 1"));
  EXPECT_FALSE(Matches("world.normalize_by_length >= 0"));
  EXPECT_FALSE(Matches("instance.L == true"));
  // A section or an array is not a value.
  EXPECT_FALSE(Matches("run.world == 1"));
  ordered_json config = Config();
  config["instance"] = {{"a_start", {1.0, 2.0}}};
  EXPECT_FALSE(Matches("instance.a_start == 1", config));
  EXPECT_FALSE(Matches("instance.a_start != 1", config));
}

TEST(RecordFilter, MissingKeyIsFalseForEveryOperator) {
  const std::vector<std::string> keys = {"instance.nope", "nosection.L", "world.plugin.deeper",
                                         "instance.L.x"};
  const std::vector<std::string> tails = {
      "== 1",       "!= 1",     "< 1",       "<= 1",       "> 1",
      ">= 1",       "== \"a\"", "!= \"a\"",  "== true",    "!= true",
      "== false",   "!= false", "in [1, 2]", "not in [1]", "not in [\"a\", true]",
      "in [\"a\"]",
  };
  std::vector<ordered_json> configs = {Config(), ordered_json::object()};
  configs.push_back(Config());
  configs.back().erase("instance");
  for (const std::string& key : keys) {
    for (const std::string& tail : tails) {
      const std::string filter = key + " " + tail;
      for (const ordered_json& config : configs) {
        EXPECT_FALSE(Matches(filter, config)) << filter;
        EXPECT_TRUE(Matches("!(" + filter + ")", config)) << filter;
      }
    }
  }
  ordered_json config = Config();
  config["instance"].erase("L");
  EXPECT_FALSE(Matches("instance.L != 200", config));
  EXPECT_FALSE(Matches("instance.L not in [200]", config));
  EXPECT_TRUE(Matches("instance.L == 200", Config()));
}

TEST(RecordFilter, WhitespaceIsFree) {
  const ordered_json config = Config();
  const std::vector<std::string> spellings = {
      "instance.L==200&&controller.plugin in[\"alg2\"]||!(world.k<1)",
      "  instance.L == 200 && controller.plugin in [ \"alg2\" ] || ! ( world.k < 1 )  ",
      "\tinstance.L\n==\n200\r\n&&controller.plugin\tin\t[\"alg2\"]\n||\n!\n(world.k<1)",
  };
  for (const std::string& s : spellings) {
    EXPECT_TRUE(Matches(s, config)) << s;
    EXPECT_EQ(RecordFilter::Parse(s).Keys(),
              (std::vector<std::string>{"instance.L", "controller.plugin", "world.k"}));
  }
  // Spaces inside a string are kept.
  ordered_json spaced = Config();
  spaced["world"]["plugin"] = " a b ";
  EXPECT_TRUE(Matches("world.plugin == \" a b \"", spaced));
  EXPECT_FALSE(Matches("world.plugin == \"a b\"", spaced));
}

TEST(RecordFilter, KeysInOrderOfFirstAppearanceWithoutRepeats) {
  const RecordFilter f = RecordFilter::Parse(
      "instance.L == 1 || (controller.s > 2 && !instance.L in [3]) || world.plugin == \"x\" && "
      "controller.s < 9 || instance.alpha_deg not in [1] || world.plugin != \"y\"");
  EXPECT_EQ(f.Keys(), (std::vector<std::string>{"instance.L", "controller.s", "world.plugin",
                                                "instance.alpha_deg"}));
  EXPECT_EQ(RecordFilter::Parse("a.b == 1").Keys(), std::vector<std::string>{"a.b"});
  EXPECT_EQ(RecordFilter::Parse("a.b.c_9 == 1 && a.b == 2").Keys(),
            (std::vector<std::string>{"a.b.c_9", "a.b"}));
}

TEST(RecordFilter, MalformedInputsNameColumnAndRecord) {
  struct Case {
    std::string filter;
    int column;
  };
  const std::vector<Case> cases = {
      {"", 1},
      {"   ", 1},
      {"L == 200", 1},
      {"instance.L == && x", 15},
      {"instance.L = 200", 12},
      {"instance.L == 200 &", 19},
      {"instance.L == 1 ||| x", 19},
      {"instance.L == \"abc", 15},
      {"instance.L in [1, 2", 20},
      {"instance.L == 200 junk", 19},
      {"instance.L in []", 16},
      {"instance.L in [1,]", 18},
      {"instance.L in 1", 15},
      {"instance.L not [1]", 16},
      {"instance.L == 1e999", 15},
      {"instance.L == inf", 15},
      {"instance.L == -inf", 15},
      {"instance.L == nan", 15},
      {"instance.L == 1.2.3", 15},
      {"instance.L == 1.", 15},
      {"instance.L == .5", 15},
      {"instance.L == 12abc", 15},
      {"instance.L # 3", 12},
      {"instance.L == \xc3\xa9", 15},
      {"instance. == 3", 10},
      {"instance..L == 3", 10},
      {"world.normalize_by_length < true", 29},
      {"world.plugin >= \"abc\"", 17},
      {"(instance.L == 1", 17},
      {"instance.L == 1)", 16},
      {"instance.L 200", 12},
      {"none && instance.L == 1", 1},
      {"world.plugin == \"a\\n\"", 19},
      {"instance.L == 1 && ", 20},
      {"  instance.L == ", 17},
      {"instance.L == x.y", 15},
      {"world.plugin == ideal_spring", 17},
      {"== 200", 1},
      {"200 == instance.L", 1},
      {"instance.L == 1 && ()", 21},
  };
  ASSERT_GE(cases.size(), 15u);
  for (const Case& c : cases) {
    const std::string message = ErrorOf(c.filter);
    EXPECT_NE(message.find("record"), std::string::npos) << c.filter << ": " << message;
    EXPECT_NE(message.find("at column " + std::to_string(c.column) + " of"), std::string::npos)
        << c.filter << ": " << message;
  }
}

TEST(RecordFilter, MessagesSayWhatIsWrongAndWhatWasExpected) {
  EXPECT_EQ(ErrorOf("instance.L == && x"),
            "[run] record: expected a value after '==' but found '&&' at column 15 of "
            "\"instance.L == && x\"; write e.g. instance.L == 200; a value is a number, a "
            "\"string\", true or false");
  EXPECT_NE(ErrorOf("instance.L in [1,]").find("write e.g. instance.L in [200, 400]"),
            std::string::npos);
  EXPECT_NE(ErrorOf("L == 200")
                .find("keys are dotted config keys such as instance.L or "
                      "controller.s"),
            std::string::npos);
  EXPECT_NE(ErrorOf("world.plugin == alg1").find("\"alg1\""), std::string::npos);
  EXPECT_NE(ErrorOf("instance.L in []").find("empty"), std::string::npos);
  EXPECT_NE(ErrorOf("instance.L == \"a").find("closing"), std::string::npos);
  // A newline in the text is shown as a space, so the message is one line.
  EXPECT_EQ(ErrorOf("instance.L ==\n").find('\n'), std::string::npos);
}

TEST(RecordFilter, NestingAndLengthAreLimited) {
  const std::string atom = "instance.L == 200";
  EXPECT_TRUE(Matches(std::string(64, '(') + atom + std::string(64, ')')));
  EXPECT_TRUE(Matches(std::string(64, '!') + atom));
  EXPECT_TRUE(Matches(std::string(32, '!') + std::string(32, '(') + atom + std::string(32, ')')));
  for (const std::string& deep :
       {std::string(65, '(') + atom + std::string(65, ')'), std::string(65, '!') + atom,
        std::string(33, '!') + std::string(32, '(') + atom + std::string(32, ')'),
        std::string(2000, '(') + atom + std::string(2000, ')'), std::string(4000, '!') + atom}) {
    const std::string message = ErrorOf(deep);
    EXPECT_NE(message.find("deeper than 64"), std::string::npos) << message.substr(0, 200);
    EXPECT_NE(message.find("record"), std::string::npos);
  }
  // Long flat chains are not nesting.
  std::string chain = "instance.L == 1";
  while (chain.size() + 2 * 21 <= 4096) chain += " || instance.L == 1";
  EXPECT_FALSE(Matches(chain));
  EXPECT_TRUE(Matches(chain + " || " + atom));
  std::string too_long = atom;
  while (too_long.size() <= 4096) too_long += " && " + atom;
  const std::string message = ErrorOf(too_long);
  EXPECT_NE(message.find("characters long"), std::string::npos) << message;
  EXPECT_NE(message.find("record"), std::string::npos);
  EXPECT_LT(message.size(), 400u);
}

// A random expression over atoms, with its rendering (parenthesized only where the precedence
// needs it) and its meaning computed from the atoms' own results.
struct Expr {
  enum Kind { kAtom, kNot, kAnd, kOr } kind = kAtom;
  int atom = 0;
  std::shared_ptr<Expr> left, right;
};

std::shared_ptr<Expr> RandomExpr(std::mt19937& rng, int depth, int atoms) {
  auto e = std::make_shared<Expr>();
  const int kind = depth == 0 ? 0 : std::uniform_int_distribution<int>(0, 3)(rng);
  e->kind = static_cast<Expr::Kind>(kind);
  if (e->kind == Expr::kAtom) {
    e->atom = std::uniform_int_distribution<int>(0, atoms - 1)(rng);
  } else {
    e->left = RandomExpr(rng, depth - 1, atoms);
    if (e->kind != Expr::kNot) e->right = RandomExpr(rng, depth - 1, atoms);
  }
  return e;
}

std::string Render(const Expr& e, const std::vector<std::string>& atoms) {
  switch (e.kind) {
    case Expr::kAtom:
      return atoms[e.atom];
    case Expr::kNot:
      return e.left->kind == Expr::kAtom || e.left->kind == Expr::kNot
                 ? "!" + Render(*e.left, atoms)
                 : "!(" + Render(*e.left, atoms) + ")";
    case Expr::kAnd: {
      auto side = [&](const Expr& s) {
        return s.kind == Expr::kOr ? "(" + Render(s, atoms) + ")" : Render(s, atoms);
      };
      return side(*e.left) + " && " + side(*e.right);
    }
    case Expr::kOr:
      // && binds tighter, so an && child needs no parentheses; an || on the right does not
      // either, since || is associative.
      return Render(*e.left, atoms) + " || " + Render(*e.right, atoms);
  }
  return "";
}

bool Meaning(const Expr& e, const std::vector<bool>& atom_values) {
  switch (e.kind) {
    case Expr::kAtom:
      return atom_values[e.atom];
    case Expr::kNot:
      return !Meaning(*e.left, atom_values);
    case Expr::kAnd:
      return Meaning(*e.left, atom_values) && Meaning(*e.right, atom_values);
    case Expr::kOr:
      return Meaning(*e.left, atom_values) || Meaning(*e.right, atom_values);
  }
  return false;
}

std::vector<ordered_json> Configs() {
  std::vector<ordered_json> configs;
  for (double l : {100.0, 200.0, 1 + 44 * 1.0, 0.1 * 3}) {
    for (const char* plugin : {"alg1", "alg2"}) {
      for (bool normalize : {true, false}) {
        ordered_json config = WithL(l);
        config["controller"]["plugin"] = plugin;
        config["world"]["normalize_by_length"] = normalize;
        configs.push_back(config);
      }
    }
  }
  configs.push_back(ordered_json::object());
  configs.push_back(Config());
  configs.back().erase("controller");
  return configs;
}

const std::vector<std::string> kAtoms = {
    "instance.L == 200",
    "instance.L < 150",
    "instance.L in [45, 0.3]",
    "instance.L not in [100]",
    "controller.plugin == \"alg1\"",
    "controller.plugin != \"alg2\"",
    "world.normalize_by_length == true",
    "instance.missing == 1",
    "instance.missing != 1",
    "controller.s >= 3",
};

TEST(RecordFilter, DeMorganAndCompositionHoldOnRandomCombinations) {
  const std::vector<ordered_json> configs = Configs();
  std::vector<std::vector<bool>> atom_values;  // [config][atom]
  atom_values.reserve(configs.size());
  for (const ordered_json& config : configs) {
    std::vector<bool> values;
    values.reserve(kAtoms.size());
    for (const std::string& atom : kAtoms) values.push_back(Matches(atom, config));
    atom_values.push_back(values);
  }
  // The atoms are not all constant, or the property would say little.
  for (size_t a = 0; a < kAtoms.size(); ++a) {
    if (kAtoms[a].find("missing") != std::string::npos) continue;
    bool seen_true = false, seen_false = false;
    for (const auto& values : atom_values) (values[a] ? seen_true : seen_false) = true;
    EXPECT_TRUE(seen_true && seen_false) << kAtoms[a];
  }

  std::mt19937 rng(20240531);
  const int n = static_cast<int>(kAtoms.size());
  for (int trial = 0; trial < 150; ++trial) {
    const auto x = RandomExpr(rng, trial % 4, n);
    const auto y = RandomExpr(rng, (trial / 4) % 4, n);
    const std::string xs = Render(*x, kAtoms);
    const std::string ys = Render(*y, kAtoms);
    const RecordFilter not_and = RecordFilter::Parse("!((" + xs + ") && (" + ys + "))");
    const RecordFilter or_not = RecordFilter::Parse("!(" + xs + ") || !(" + ys + ")");
    const RecordFilter not_or = RecordFilter::Parse("!(" + xs + " || " + ys + ")");
    const RecordFilter and_not = RecordFilter::Parse("!(" + xs + ") && !(" + ys + ")");
    const RecordFilter plain = RecordFilter::Parse(xs);
    for (size_t c = 0; c < configs.size(); ++c) {
      EXPECT_EQ(not_and.Matches(configs[c]), or_not.Matches(configs[c])) << xs << " / " << ys;
      EXPECT_EQ(not_or.Matches(configs[c]), and_not.Matches(configs[c])) << xs << " / " << ys;
      EXPECT_EQ(plain.Matches(configs[c]), Meaning(*x, atom_values[c])) << xs << " on " << c;
      EXPECT_EQ(not_and.Matches(configs[c]),
                !(Meaning(*x, atom_values[c]) && Meaning(*y, atom_values[c])))
          << xs << " / " << ys;
    }
  }
}

TEST(RecordFilter, CopiesEvaluateConcurrently) {
  const RecordFilter original = RecordFilter::Parse(
      "instance.L in [45, 200] && (controller.plugin == \"alg1\" || !world.normalize_by_length "
      "== true)");
  const std::vector<ordered_json> configs = Configs();
  std::vector<bool> expected;
  expected.reserve(configs.size());
  for (const ordered_json& config : configs) expected.push_back(original.Matches(config));
  ASSERT_NE(std::count(expected.begin(), expected.end(), true), 0);
  ASSERT_NE(std::count(expected.begin(), expected.end(), false), 0);

  RecordFilter copy = original;
  EXPECT_EQ(copy.Keys(), original.Keys());
  std::atomic<int> mismatches{0};
  constexpr int kThreads = 8;
  std::vector<std::thread> threads;
  threads.reserve(kThreads);
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      const RecordFilter& f = t % 2 ? original : copy;
      for (int round = 0; round < 200; ++round) {
        for (size_t c = 0; c < configs.size(); ++c) {
          if (f.Matches(configs[c]) != expected[c]) ++mismatches;
        }
      }
    });
  }
  for (std::thread& thread : threads) thread.join();
  EXPECT_EQ(mismatches.load(), 0);
  copy = RecordFilter::Parse("none");  // reassigning a copy leaves the original intact
  EXPECT_TRUE(copy.records_nothing());
  EXPECT_EQ(original.Matches(configs[0]), expected[0]);
}

}  // namespace
}  // namespace ladder
