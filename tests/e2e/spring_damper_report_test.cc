// The spring-damper world's report through the real CLI: the shipped configs/spring-damper.toml,
// on fewer alphas, run into a results DB and reported with reports/specs/spring-damper.toml. Every
// figure of the spec is written as a PNG, linked from index.html, and none of them is "no data".
#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "cli_runner.h"
#include "report_html.h"

namespace ladder {
namespace {

namespace fs = std::filesystem;
using testing::CliResult;
using testing::ImagesOf;

const std::string kSource = LADDER_SOURCE_DIR;

CliResult Ladder(const std::vector<std::string>& args) {
  return testing::RunProgram(LADDER_CLI, args);
}

fs::path Dir() {
  return testing::ScratchDir(::testing::TempDir(), "ladder-spring-damper-report");
}

// The figure ids of a spec, in order: every `id = "..."` line.
std::vector<std::string> FigureIds(const std::string& spec) {
  std::vector<std::string> ids;
  const std::regex id(R"re((^|\n)id = "([^"]+)")re");
  for (auto it = std::sregex_iterator(spec.begin(), spec.end(), id); it != std::sregex_iterator();
       ++it) {
    ids.push_back((*it)[2]);
  }
  return ids;
}

TEST(SpringDamperReport, EveryFigureOfTheSpecIsDrawnFromAReducedSweep) {
  // The shipped config with 3 alphas instead of 18: both algorithms, all three springs, both L,
  // and its [run] record filter (alpha = 1 and 46 are kept), 36 points.
  std::string config = testing::ReadWholeFile(kSource + "/configs/spring-damper.toml");
  const std::string alphas = R"("instance.alpha_deg" = { from = 1, to = 86, step = 5 })";
  const size_t at = config.find(alphas);
  ASSERT_NE(at, std::string::npos)
      << "configs/spring-damper.toml no longer sweeps " << alphas << "; update this test";
  config.replace(at, alphas.size(), R"("instance.alpha_deg" = [1, 46, 86])");
  const std::string small =
      testing::WriteTextFile(Dir().string(), "spring-damper-small.toml", config);
  const std::string db = (Dir() / "spring-damper.db").string();
  fs::remove(db);
  CliResult r = Ladder({"run", small, "--db", db, "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("wrote 36 runs (36 reached, 0 timeout, 0 error)"), std::string::npos)
      << r.out;

  const std::string spec_path = kSource + "/reports/specs/spring-damper.toml";
  const std::vector<std::string> ids = FigureIds(testing::ReadWholeFile(spec_path));
  ASSERT_GE(ids.size(), 5u) << "the spec has too few figures";
  EXPECT_EQ(std::set<std::string>(ids.begin(), ids.end()).size(), ids.size()) << "ids repeat";

  const fs::path out = Dir() / "report";
  fs::remove_all(out);
  r = Ladder({"report", db, "-o", out.string(), "--spec", spec_path});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find(std::to_string(ids.size()) + " figures (0 without data)"), std::string::npos)
      << r.out;
  // The paper's claims are about the ideal-spring sweep; this spec turns their table off.
  EXPECT_NE(r.out.find("claims: not checked (the spec sets claims = false)"), std::string::npos)
      << r.out;
  const std::string html = testing::ReadWholeFile((out / "index.html").string());
  EXPECT_EQ(html.find("No data: "), std::string::npos) << "a figure has no data";
  EXPECT_EQ(html.find("id=\"claims\""), std::string::npos) << "the claims table is shown";
  const std::vector<std::string> images = ImagesOf(html);
  EXPECT_EQ(images.size(), ids.size());
  for (const std::string& id : ids) {
    EXPECT_NE(html.find("<figure id=\"" + id + "\"><img src=\"" + id + ".png\""), std::string::npos)
        << id << " is not linked from index.html";
    const cv::Mat png = cv::imread((out / (id + ".png")).string());
    EXPECT_FALSE(png.empty()) << id << ".png is missing or not a PNG";
  }
}

}  // namespace
}  // namespace ladder
