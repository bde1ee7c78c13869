#include "plugin_registry.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "error.h"

namespace ladder {
namespace {

const std::string kRoot = LADDER_FIXTURE_ROOT;

std::string LoadError(const std::string& path) {
  try {
    LoadPluginLibrary(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const SkippedLibrary* SkippedFor(const PluginRegistry& r, const std::string& file) {
  for (const SkippedLibrary& s : r.skipped()) {
    if (s.path.find(file) != std::string::npos) return &s;
  }
  return nullptr;
}

TEST(PluginRegistry, FindsEveryFixturePluginWithItsKindAndSchema) {
  PluginRegistry r;
  r.Scan({kRoot + "/plugins"});
  const PluginInfo* c = r.Find(LADDER_KIND_CONTROLLER, "go_to_goal");
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->table->param_count, 3u);
  EXPECT_EQ(std::string(c->table->params[1].name), "count");
  EXPECT_EQ(c->table->params[1].type, LADDER_PARAM_INT);
  EXPECT_NE(r.Find(LADDER_KIND_WORLD, "kinematic"), nullptr);
  EXPECT_NE(r.Find(LADDER_KIND_SOLVER, "lower_bound"), nullptr);
  // A name is looked up per kind.
  EXPECT_EQ(r.Find(LADDER_KIND_WORLD, "go_to_goal"), nullptr);
}

TEST(PluginRegistry, RefusesALibraryOfAnotherAbiMajorNamingTheFileAndBothVersions) {
  const std::string file = kRoot + "/abi_mismatch/other_abi.so";
  const std::string e = LoadError(file);
  EXPECT_NE(e.find(file), std::string::npos) << e;
  EXPECT_NE(e.find("ABI 2.0"), std::string::npos) << e;
  EXPECT_NE(e.find("ABI 1." + std::to_string(LADDER_ABI_MINOR)), std::string::npos) << e;
  PluginRegistry r;
  r.Scan({kRoot + "/abi_mismatch"});
  EXPECT_TRUE(r.plugins().empty());
  const SkippedLibrary* s = SkippedFor(r, "other_abi.so");
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->severity, SkippedLibrary::Severity::kWarning);
}

TEST(PluginRegistry, RefusesATooSmallTable) {
  const std::string e = LoadError(kRoot + "/small_table/small_table.so");
  EXPECT_NE(e.find("24 bytes"), std::string::npos) << e;
}

TEST(PluginRegistry, StringParametersCarryTheirDefaultTexts) {
  PluginRegistry r;
  r.Scan({kRoot + "/plugins"});
  const PluginInfo* c = r.Find(LADDER_KIND_CONTROLLER, "text_param");
  ASSERT_NE(c, nullptr);
  ASSERT_EQ(c->table->param_count, 3u);
  EXPECT_TRUE(c->HasTextTable());
  EXPECT_EQ(c->table->params[1].type, LADDER_PARAM_STRING);
  EXPECT_STREQ(ParamTypeName(c->table->params[1].type), "string");
  EXPECT_EQ(c->DefaultText(0), nullptr);
  EXPECT_STREQ(c->DefaultText(1), "direct");
  EXPECT_STREQ(c->DefaultText(2), "unnamed");
  EXPECT_EQ(c->DefaultTexts(), (std::vector<std::string>{"", "direct", "unnamed"}));
  EXPECT_EQ(c->DefaultValues(), (std::vector<double>{1.0, 0.0, 0.0}));
}

// A plugin built against ABI 1.0 has a table that ends at solver_solve; it keeps working, and the
// host never reads the 1.1 fields past its end.
TEST(PluginRegistry, AcceptsAnAbi10TableWithoutStringParameters) {
  const PluginInfo info = LoadPluginLibrary(kRoot + "/abi_1_0/abi_1_0.so");
  EXPECT_EQ(info.table->struct_size, LADDER_PLUGIN_MIN_SIZE_V1_0);
  EXPECT_FALSE(info.HasTextTable());
  EXPECT_EQ(info.DefaultText(0), nullptr);
}

TEST(PluginRegistry, RefusesAStringParameterInAnAbi10Table) {
  const std::string e = LoadError(kRoot + "/string_on_1_0/string_on_1_0.so");
  EXPECT_NE(e.find("'endpoint' is a string"), std::string::npos) << e;
  EXPECT_NE(e.find("ABI 1.1"), std::string::npos) << e;
  EXPECT_NE(e.find("rebuild the plugin"), std::string::npos) << e;
}

TEST(PluginRegistry, SkipsLibrariesWithoutTheEntrySymbolAndNonElfFilesQuietly) {
  EXPECT_NE(LoadError(kRoot + "/no_entry/no_entry.so").find("ladder_plugin_entry"),
            std::string::npos);
  PluginRegistry r;
  r.Scan({kRoot + "/no_entry", kRoot + "/not_elf"});
  EXPECT_TRUE(r.plugins().empty());
  ASSERT_NE(SkippedFor(r, "no_entry.so"), nullptr);
  EXPECT_EQ(SkippedFor(r, "no_entry.so")->severity, SkippedLibrary::Severity::kDebug);
  ASSERT_NE(SkippedFor(r, "garbage.so"), nullptr);
  EXPECT_EQ(SkippedFor(r, "garbage.so")->severity, SkippedLibrary::Severity::kDebug);
}

TEST(PluginRegistry, SameNameTwiceInOneFolderIsAmbiguousAndRefused) {
  PluginRegistry r;
  r.Scan({kRoot + "/clash"});
  try {
    r.Require(LADDER_KIND_CONTROLLER, "same_name");
    FAIL() << "an ambiguous name was accepted";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("clash_one.so"), std::string::npos) << m;
    EXPECT_NE(m.find("clash_two.so"), std::string::npos) << m;
  }
}

TEST(PluginRegistry, FirstFolderOnThePathWins) {
  PluginRegistry r;
  r.Scan({kRoot + "/shadow", kRoot + "/plugins"});
  const PluginInfo& p = r.Require(LADDER_KIND_CONTROLLER, "go_to_goal");
  EXPECT_NE(p.path.find("/shadow/"), std::string::npos) << p.path;
  ASSERT_NE(SkippedFor(r, "plugins/go_to_goal.so"), nullptr);
}

TEST(PluginRegistry, UnknownNameListsTheKnownOnesAndTheSearchPath) {
  PluginRegistry r;
  r.Scan({kRoot + "/plugins"});
  try {
    r.Require(LADDER_KIND_CONTROLLER, "nope");
    FAIL();
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("unknown controller plugin 'nope'"), std::string::npos) << m;
    EXPECT_NE(m.find("go_to_goal"), std::string::npos) << m;
    EXPECT_NE(m.find(kRoot + "/plugins"), std::string::npos) << m;
  }
}

TEST(PluginRegistry, SearchPathIsFlagsThenEnvironmentThenBesideTheExecutable) {
  setenv("LADDER_PLUGIN_PATH", "/env/one:/env/two", 1);
  const std::vector<std::string> dirs = PluginRegistry::SearchPath({"/cli"});
  unsetenv("LADDER_PLUGIN_PATH");
  ASSERT_EQ(dirs.size(), 4u);
  EXPECT_EQ(dirs[0], "/cli");
  EXPECT_EQ(dirs[1], "/env/one");
  EXPECT_EQ(dirs[2], "/env/two");
  EXPECT_NE(dirs[3].find("lib/ladder/plugins"), std::string::npos);
}

// Tables are checked field by field; each broken copy of a good table must be refused.
TEST(ValidatePluginTable, RefusesEachKindOfMalformedTable) {
  const PluginInfo good = LoadPluginLibrary(kRoot + "/plugins/go_to_goal.so");
  ASSERT_FALSE(ValidatePluginTable(good.table).has_value());
  EXPECT_TRUE(ValidatePluginTable(nullptr).has_value());
  ladder_param_spec params[3];
  for (int i = 0; i < 3; ++i) params[i] = good.table->params[i];
  auto broken = [&](auto mutate) {
    ladder_plugin t = *good.table;
    ladder_param_spec p[3] = {params[0], params[1], params[2]};
    t.params = p;
    mutate(t, p);
    return ValidatePluginTable(&t).has_value();
  };
  EXPECT_TRUE(broken([](ladder_plugin& t, ladder_param_spec*) { t.kind = 9; }));
  EXPECT_TRUE(broken([](ladder_plugin& t, ladder_param_spec*) { t.name = "not-an-id"; }));
  EXPECT_TRUE(broken([](ladder_plugin& t, ladder_param_spec*) { t.version = nullptr; }));
  EXPECT_TRUE(broken([](ladder_plugin& t, ladder_param_spec*) { t.create = nullptr; }));
  EXPECT_TRUE(broken([](ladder_plugin& t, ladder_param_spec*) { t.controller_compute = nullptr; }));
  EXPECT_TRUE(broken([](ladder_plugin& t, ladder_param_spec*) {
    t.solver_solve = reinterpret_cast<decltype(t.solver_solve)>(t.controller_compute);
  }));
  EXPECT_TRUE(broken([](ladder_plugin&, ladder_param_spec* p) { p[0].default_value = 2.0; }));
  EXPECT_TRUE(broken([](ladder_plugin&, ladder_param_spec* p) { p[0].min_value = 5.0; }));
  EXPECT_TRUE(broken([](ladder_plugin&, ladder_param_spec* p) { p[1].default_value = 2.5; }));
  EXPECT_TRUE(broken([](ladder_plugin&, ladder_param_spec* p) { p[2].default_value = 0.5; }));
  EXPECT_TRUE(broken([](ladder_plugin&, ladder_param_spec* p) { p[2].name = p[0].name; }));
  EXPECT_TRUE(broken([](ladder_plugin&, ladder_param_spec* p) { p[0].type = 7; }));
  EXPECT_TRUE(broken([](ladder_plugin&, ladder_param_spec* p) { p[0].name = "plugin"; }));
  EXPECT_FALSE(broken([](ladder_plugin&, ladder_param_spec*) {}));
}

TEST(ValidatePluginTable, RefusesStringParametersWithoutTheirAbi11Fields) {
  const PluginInfo good = LoadPluginLibrary(kRoot + "/plugins/text_param.so");
  ASSERT_FALSE(ValidatePluginTable(good.table).has_value());
  auto problem = [&](auto mutate) {
    ladder_plugin t = *good.table;
    const char* texts[3] = {nullptr, "direct", "unnamed"};
    t.param_default_texts = texts;
    mutate(t, texts);
    return ValidatePluginTable(&t).value_or("");
  };
  EXPECT_EQ(problem([](ladder_plugin&, const char**) {}), "");
  EXPECT_NE(problem([](ladder_plugin& t, const char**) { t.param_default_texts = nullptr; }), "");
  EXPECT_NE(problem([](ladder_plugin& t, const char**) { t.create_with_texts = nullptr; }), "");
  EXPECT_NE(problem([](ladder_plugin&, const char** texts) {
              texts[1] = nullptr;
            }).find("'route' is a string but has no default text"),
            std::string::npos);
  EXPECT_NE(problem([](ladder_plugin& t, const char**) {
              t.struct_size = LADDER_PLUGIN_MIN_SIZE_V1_0;
            }).find("needs plugin ABI 1.1"),
            std::string::npos);
}

}  // namespace
}  // namespace ladder
