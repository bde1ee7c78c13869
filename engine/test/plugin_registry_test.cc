#include "plugin_registry.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "cli_runner.h"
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

TEST(PluginRegistry, RefusesRequirementsWithoutSceneFunctionsOrUnknownToThisLadder) {
  const std::string no_scene = LoadError(kRoot + "/requires_no_scene/requires_no_scene.so");
  EXPECT_NE(no_scene.find("controller 'raw_table' states what it requires of a scene "
                          "(scene_requires) but has no scene functions"),
            std::string::npos)
      << no_scene;
  const std::string unknown = LoadError(kRoot + "/requires_unknown/requires_unknown.so");
  EXPECT_NE(unknown.find("controller 'raw_table' requires something of a scene this ladder does "
                         "not know (scene_requires 128; known bits: 1)"),
            std::string::npos)
      << unknown;
}

TEST(PluginRegistry, AWorldStatesWhatItRequiresOfAScene) {
  PluginRegistry r;
  r.Scan({kRoot + "/plugins"});
  const PluginInfo* accel = r.Find(LADDER_KIND_WORLD, "accel_world");
  ASSERT_NE(accel, nullptr);
  EXPECT_EQ(accel->SceneRequires(), LADDER_REQUIRES_MAX_ACCEL);
  const PluginInfo* plain = r.Find(LADDER_KIND_WORLD, "scene_world");
  ASSERT_NE(plain, nullptr);
  EXPECT_EQ(plain->SceneRequires(), 0u);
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

// Every copy is kept, in search-path order, and a run that uses the winner can name them all.
TEST(PluginRegistry, ShadowedCopiesAreKeptAndNamedWithTheOneThatWins) {
  PluginRegistry r;
  r.Scan({kRoot + "/shadow", kRoot + "/plugins"});
  const PluginInfo& winner = r.Require(LADDER_KIND_CONTROLLER, "go_to_goal");
  const std::vector<const PluginInfo*> copies = r.ShadowedBy(winner);
  ASSERT_EQ(copies.size(), 1u);
  EXPECT_NE(copies[0]->path.find("/plugins/go_to_goal.so"), std::string::npos) << copies[0]->path;
  const std::string w = r.ShadowWarning(winner);
  EXPECT_NE(w.find("controller 'go_to_goal' is on the search path 2 times: '" + winner.path +
                   "' is used, found first; '" + copies[0]->path + "' is not"),
            std::string::npos)
      << w;
  // A plugin with one copy has nothing to warn about.
  const PluginInfo* kinematic = r.Find(LADDER_KIND_WORLD, "kinematic");
  ASSERT_NE(kinematic, nullptr);
  EXPECT_TRUE(r.ShadowedBy(*kinematic).empty());
  EXPECT_EQ(r.ShadowWarning(*kinematic), "");
}

// The same folder twice (the build tree's plugin folder given with --plugin-path and found
// beside the executable), or reached through a link, is one library, not two copies.
TEST(PluginRegistry, TheSameFileReachedTwiceIsNotASecondCopy) {
  const std::string dir = testing::ScratchDir(::testing::TempDir(), "registry-same-file");
  const std::string link = dir + "/link";
  std::filesystem::create_directory_symlink(kRoot + "/plugins", link);
  PluginRegistry r;
  r.Scan({kRoot + "/plugins", link, kRoot + "/plugins/"});
  EXPECT_TRUE(r.shadowed().empty());
  const PluginInfo* p = r.Find(LADDER_KIND_CONTROLLER, "go_to_goal");
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(r.ShadowWarning(*p), "");
  EXPECT_EQ(r.Require(LADDER_KIND_CONTROLLER, "go_to_goal").path, p->path);
}

// The fixtures are compiled with the flags of this test, except the one built with -O0
// -UNDEBUG; tables older than ABI 1.2, or hand-written ones that leave build_flags 0, say
// nothing, which reads as unknown, never as optimised.
TEST(PluginBuild, EachTableSaysHowItsLibraryWasCompiledOrIsUnknown) {
#ifdef __OPTIMIZE__
  const bool optimised = true;
#else
  const bool optimised = false;
#endif
#ifdef NDEBUG
  const bool ndebug = true;
#else
  const bool ndebug = false;
#endif
  const PluginInfo built = LoadPluginLibrary(kRoot + "/plugins/go_to_goal.so");
  EXPECT_EQ(built.Build().optimised, optimised);
  EXPECT_EQ(built.Build().ndebug, ndebug);
  EXPECT_EQ(built.table->abi_minor, LADDER_ABI_MINOR);
  EXPECT_GE(built.table->struct_size, LADDER_PLUGIN_MIN_SIZE_V1_2);

  const PluginInfo slow = LoadPluginLibrary(kRoot + "/unoptimised/unoptimised.so");
  EXPECT_EQ(slow.Build().optimised, false);
  EXPECT_EQ(slow.Build().ndebug, false);
  EXPECT_EQ(slow.Build().Summary(), "not optimised");
  const std::string w = UnoptimisedWarning(slow);
  EXPECT_NE(w.find("controller 'unoptimised' ('" + slow.path + "') was built without optimisation"),
            std::string::npos)
      << w;
  EXPECT_NE(w.find("-DCMAKE_BUILD_TYPE=Release"), std::string::npos) << w;

  for (const std::string file : {"/abi_1_0/abi_1_0.so", "/no_build_info/no_build_info.so"}) {
    const PluginInfo old = LoadPluginLibrary(kRoot + file);
    EXPECT_FALSE(old.Build().optimised.has_value()) << file;
    EXPECT_FALSE(old.Build().ndebug.has_value()) << file;
    EXPECT_EQ(old.Build().Summary(), "unknown") << file;
    EXPECT_EQ(UnoptimisedWarning(old), "") << file;
  }
}

// A library anyone could change, or in a folder anyone could write, or owned by another user, is
// refused before dlopen() runs any of its code; LADDER_ALLOW_INSECURE_PLUGINS=1 lets it load.
class InsecurePlugins : public ::testing::Test {
 protected:
  void SetUp() override {
    unsetenv(kAllowInsecurePluginsEnv);
    dir_ = testing::ScratchDir(::testing::TempDir(), "registry-insecure") + "/" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::filesystem::create_directories(dir_);
    chmod(dir_.c_str(), 0755);
    file_ = dir_ + "/copy.so";
    std::filesystem::copy_file(kRoot + "/plugins/go_to_goal.so", file_);
    chmod(file_.c_str(), 0755);
  }
  void TearDown() override { unsetenv(kAllowInsecurePluginsEnv); }

  // The refusal through both doors: the search path (a warning) and a direct load.
  std::string Refusal() const {
    PluginRegistry r;
    r.Scan({dir_});
    EXPECT_TRUE(r.plugins().empty());
    const SkippedLibrary* s = SkippedFor(r, "copy.so");
    EXPECT_TRUE(s != nullptr && s->severity == SkippedLibrary::Severity::kWarning);
    std::string e = LoadError(file_);
    EXPECT_NE(e.find("'" + file_ + "' is not a usable ladder plugin: refused as unsafe: "),
              std::string::npos)
        << e;
    EXPECT_NE(e.find("or set LADDER_ALLOW_INSECURE_PLUGINS=1 to load it anyway"), std::string::npos)
        << e;
    return e;
  }
  void ExpectTheEscapeHatchLoadsIt() const {
    setenv(kAllowInsecurePluginsEnv, "1", 1);
    EXPECT_EQ(LoadError(file_), "");
    PluginRegistry r;
    r.Scan({dir_});
    EXPECT_NE(r.Find(LADDER_KIND_CONTROLLER, "go_to_goal"), nullptr);
  }

  std::string dir_;
  std::string file_;
};

TEST_F(InsecurePlugins, AFileAndFolderOfTheUserLoad) {
  EXPECT_EQ(InsecureLibraryReason(file_), std::nullopt);
  EXPECT_EQ(LoadError(file_), "");
}

TEST_F(InsecurePlugins, AWorldWritableLibraryIsRefused) {
  chmod(file_.c_str(), 0757);
  const std::string e = Refusal();
  EXPECT_NE(e.find("the library '" + file_ + "' is writable by every user (mode 0757)"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("chmod o-w '" + file_ + "'"), std::string::npos) << e;
  ExpectTheEscapeHatchLoadsIt();
}

TEST_F(InsecurePlugins, ALibraryInAWorldWritableFolderIsRefused) {
  chmod(dir_.c_str(), 01777);  // even with the sticky bit: anyone may add a library beside it
  const std::string e = Refusal();
  EXPECT_NE(e.find("the folder holding it '" + dir_ + "' is writable by every user (mode 1777)"),
            std::string::npos)
      << e;
  ExpectTheEscapeHatchLoadsIt();
}

// Through a link, the folder of the real file counts too.
TEST_F(InsecurePlugins, ALinkToALibraryInAWorldWritableFolderIsRefused) {
  const std::string open = dir_ + "/open";
  std::filesystem::create_directory(open);
  chmod(open.c_str(), 0777);
  std::filesystem::rename(file_, open + "/real.so");
  std::filesystem::create_symlink(open + "/real.so", file_);
  const std::string e = Refusal();
  EXPECT_NE(e.find("the folder holding it '" + open + "' is writable by every user"),
            std::string::npos)
      << e;
}

TEST_F(InsecurePlugins, ALibraryOwnedByAnotherUserIsRefused) {
  if (geteuid() != 0) GTEST_SKIP() << "only root can give a file to another user";
  ASSERT_EQ(chown(file_.c_str(), 65534, 65534), 0);
  const std::string e = Refusal();
  EXPECT_NE(e.find("the library '" + file_ + "' is owned by "), std::string::npos) << e;
  EXPECT_NE(e.find("(uid 65534), who is neither root nor you"), std::string::npos) << e;
  ExpectTheEscapeHatchLoadsIt();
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
