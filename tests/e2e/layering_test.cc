// The layers of docs/design.md: each module includes only from the modules it may use; the
// `ladder` executable links no OpenCV (the reports module is loaded by `report` and `render`
// alone), and without that module those two commands say so while every other command works.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "cli_runner.h"

namespace ladder {
namespace {

using testing::CliResult;

CliResult Ladder(const std::vector<std::string>& args, const std::string& env = "") {
  return testing::RunProgram(LADDER_CLI, args, env);
}

TEST(Layering, TheLadderExecutableLinksNoOpenCvAndFewLibraries) {
  const CliResult ldd = testing::RunProgram("ldd", {LADDER_CLI});
  ASSERT_EQ(ldd.exit_code, 0) << ldd.err;
  EXPECT_EQ(ldd.out.find("opencv"), std::string::npos) << ldd.out;
  EXPECT_EQ(ldd.out.find("libav"), std::string::npos) << ldd.out;  // the video codecs
  size_t libraries = 0;
  for (char c : ldd.out) libraries += c == '\n' ? 1 : 0;
  // The C++ runtime, TBB, SQLite, toml++ and their own needs: a few dozen at most (it was about
  // 245 with OpenCV's video I/O).
  EXPECT_LT(libraries, 40u) << ldd.out;
  // The module does link OpenCV: that is where drawing lives.
  const CliResult module = testing::RunProgram("ldd", {LADDER_REPORTS_MODULE_FILE});
  ASSERT_EQ(module.exit_code, 0) << module.err;
  EXPECT_NE(module.out.find("opencv"), std::string::npos) << module.out;
}

TEST(Layering, WithoutTheReportsModuleReportAndRenderSaySoAndEveryOtherCommandWorks) {
  const std::string dir = testing::ScratchDir(::testing::TempDir(), "ladder-layering");
  const std::string db = dir + "/r.db";
  std::filesystem::remove(db);
  const std::string config = testing::WriteTextFile(dir, "s.toml", R"(name = "s"
[world]
plugin = "ideal_spring"
[controller]
plugin = "alg2"
[instance]
alpha_deg = 10
[run]
record = 'instance.L == 200'
[sweep]
"instance.L" = [200, 300]
)");
  const std::string missing = "LADDER_REPORTS_MODULE=" + dir + "/no-such-module.so";
  CliResult r = Ladder({"run", config, "--db", db, "-q"}, missing);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = Ladder({"query", db, "SELECT count(*) AS n FROM runs"}, missing);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "n\n2\n");
  EXPECT_EQ(Ladder({"plugins"}, missing).exit_code, 0);
  EXPECT_EQ(Ladder({"--version"}, missing).exit_code, 0);
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"report", db, "-o", dir + "/report"},
        std::vector<std::string>{"render", db, "--run", "1", "-o", dir + "/run.png"}}) {
    r = Ladder(args, missing);
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_NE(r.err.find("ladder: error: 'ladder " + args[0] + "' needs the reports module '" +
                         dir + "/no-such-module.so', which does not exist"),
              std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("every other command works without it"), std::string::npos) << r.err;
    EXPECT_EQ(r.out, "");
  }
  EXPECT_FALSE(std::filesystem::exists(dir + "/report"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/run.png"));
  // A file that is not a module (a missing library it needs looks the same to dlopen).
  const std::string junk = testing::WriteTextFile(dir, "junk.so", "not a library");
  r = Ladder({"render", db, "--run", "1", "-o", dir + "/run.png"}, "LADDER_REPORTS_MODULE=" + junk);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("which cannot be loaded ("), std::string::npos) << r.err;
  // With the module, the same commands work.
  r = Ladder({"render", db, "--run", "1", "-o", dir + "/run.png"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir + "/run.png"));
}

// Which folders each module's own code (not its tests) may include from, as docs/design.md draws
// them. A header is found by its include path among the repository's files: the one beside the
// including file, else the only file that ends in that path.
struct IncludeRule {
  std::string module;                    // a folder (prefix of repository paths)
  std::vector<std::string> may_include;  // folders or single files; "<own>": the plugin's folder
};

const std::vector<IncludeRule>& IncludeRules() {
  static const std::vector<IncludeRule> rules = {
      {"engine/include/", {"engine/include/"}},
      {"engine/crc32/", {"engine/crc32/"}},
      {"engine/physics/", {"engine/physics/", "engine/include/"}},
      {"engine/src/", {"engine/src/", "engine/include/", "engine/crc32/"}},
      {"engine/cli/", {"engine/cli/", "engine/src/", "engine/include/", "reports/module/"}},
      // The Python module is a front end of the engine, as the CLI is.
      {"python/", {"python/", "engine/src/", "engine/include/"}},
      {"reports/module/", {"reports/module/", "reports/src/", "engine/src/", "engine/include/"}},
      {"reports/src/", {"reports/src/", "engine/src/", "engine/include/", "engine/crc32/"}},
      {"hw_drivers/", {"hw_drivers/src/", "engine/include/", "engine/physics/", "engine/crc32/"}},
      // The hardware world drives robots through the robot link's driver.
      {"plugins/worlds/hardware/", {"<own>", "engine/include/", "hw_drivers/src/"}},
      // ALG2 is ALG1's law plus a rotation term (docs/model.md section 5).
      {"plugins/controllers/alg2/",
       {"<own>", "engine/include/", "plugins/controllers/alg1/alg1_law.h"}},
      {"plugins/", {"<own>", "engine/include/", "engine/physics/"}},
  };
  return rules;
}

bool IsTestCode(const std::string& path) {
  return path.find("/test/") != std::string::npos || path.rfind("engine/testing/", 0) == 0 ||
         path.rfind("tests/", 0) == 0;
}

// The plugin folder of a path under plugins/ (plugins/KIND/NAME/).
std::string PluginFolder(const std::string& path) {
  size_t slash = 0;
  for (int i = 0; i < 3 && slash != std::string::npos; ++i) slash = path.find('/', slash + 1);
  return slash == std::string::npos ? path : path.substr(0, slash + 1);
}

TEST(Layering, EachModuleIncludesOnlyFromTheModulesItMayUse) {
  namespace fs = std::filesystem;
  const fs::path root = LADDER_SOURCE_DIR;
  std::vector<std::string> files;  // repository paths of the C and C++ sources and headers
  // Left out: the frozen ABI 1.3 SDK and the plugins built against it alone
  // (tests/e2e/fixtures/abi_1_3/README.md). Its ladder/plugin.h and the alg1_law.h copied beside
  // its ALG1 are no header the modules include, only namesakes that would make every include of
  // them ambiguous.
  const std::string frozen = "tests/e2e/fixtures/abi_1_3/";
  for (const char* top : {"engine", "plugins", "reports", "hw_drivers", "tests", "python"}) {
    for (const auto& entry : fs::recursive_directory_iterator(root / top)) {
      const std::string ext = entry.path().extension().string();
      const std::string path = fs::relative(entry.path(), root).generic_string();
      if (entry.is_regular_file() && (ext == ".h" || ext == ".cc" || ext == ".in") &&
          path.rfind(frozen, 0) != 0) {
        files.push_back(path);
      }
    }
  }
  ASSERT_GT(files.size(), 100u) << "the sources were not found under " << root;
  auto resolve = [&](const std::string& from, const std::string& included) -> std::string {
    if (included == "version.h") return "engine/src/version.h.in";          // generated from it
    if (included == "git_version.h") return "engine/src/git_version.h.in";  // likewise
    std::string beside = fs::path(from).parent_path().generic_string() + "/" + included;
    if (std::find(files.begin(), files.end(), beside) != files.end()) return beside;
    std::string found;
    for (const std::string& f : files) {
      if (f.size() > included.size() &&
          f.compare(f.size() - included.size(), included.size(), included) == 0 &&
          f[f.size() - included.size() - 1] == '/') {
        if (!found.empty()) return "ambiguous: " + found + " or " + f;
        found = f;
      }
    }
    return found.empty() ? "not found" : found;
  };
  const std::regex include_line(R"re(^\s*#\s*include\s+"([^"]+)")re");
  int checked = 0;
  for (const std::string& file : files) {
    if (IsTestCode(file)) continue;
    const IncludeRule* rule = nullptr;
    for (const IncludeRule& r : IncludeRules()) {
      if (file.rfind(r.module, 0) == 0) {
        rule = &r;
        break;
      }
    }
    ASSERT_NE(rule, nullptr) << file << " is in no module of the rule table";
    std::ifstream in(root / file);
    int line_number = 0;
    for (std::string line; std::getline(in, line);) {
      ++line_number;
      std::smatch m;
      if (!std::regex_search(line, m, include_line)) continue;
      const std::string header = resolve(file, m[1]);
      bool allowed = false;
      for (const std::string& may : rule->may_include) {
        const std::string folder = may == "<own>" ? PluginFolder(file) : may;
        allowed = allowed || header.rfind(folder, 0) == 0;
      }
      ++checked;
      EXPECT_TRUE(allowed) << file << ":" << line_number << " includes \"" << m[1].str() << "\" ("
                           << header << "), which module " << rule->module
                           << " may not use (docs/design.md)";
    }
  }
  EXPECT_GT(checked, 100);
}

}  // namespace
}  // namespace ladder
