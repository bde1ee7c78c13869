// The layers as a user meets them: the `ladder` executable links no OpenCV (the reports module
// is loaded by `report` and `render` alone), and without that module those two commands say so
// while every other command still works.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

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

}  // namespace
}  // namespace ladder
