// The report module without the CLI: the default spec is the paper's and renders on any DB of
// the schema, missing data included; a DB without experiments and bad image sizes are refused.
#include "report.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "cli_runner.h"
#include "error.h"
#include "results_store.h"

namespace ladder::reports {
namespace {

namespace fs = std::filesystem;

fs::path Dir() {
  return testing::ScratchDir(::testing::TempDir(), "ladder-report-unit");
}

// A results DB of the real schema with one experiment and no runs.
std::string EmptyExperimentDb(const std::string& name) {
  std::string path = (Dir() / name).string();
  for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(path + suffix);
  ResultsStore store(path);
  ExperimentRecord e;
  e.name = "empty";
  e.config = "name = \"empty\"\n";
  e.config_sha256 = std::string(64, 'a');
  e.engine_version = "test";
  e.host = "test";
  store.FinishExperiment(store.BeginExperiment(e, {}), "done");
  return path;
}

TEST(ReportSpec, ThePaperSpecRendersOnADbWithoutRunsAsNoData) {
  ASSERT_TRUE(fs::is_regular_file(DefaultSpecPath())) << DefaultSpecPath();
  ReportOptions options;
  options.db = EmptyExperimentDb("empty.db");
  options.out_dir = (Dir() / "empty-report").string();
  const ReportSummary s = WriteReport(options);
  EXPECT_EQ(s.figures, 18);
  EXPECT_EQ(s.no_data, 18);
  EXPECT_EQ(s.claims_no_data, 10);
  EXPECT_EQ(s.experiment_id, 1);
  EXPECT_TRUE(fs::is_regular_file(s.index_html));
  EXPECT_TRUE(fs::is_regular_file(fs::path(options.out_dir) / "fig09-L200.png"));
}

TEST(ReportSpec, ADbWithoutExperimentsIsRefused) {
  const std::string path = (Dir() / "no-experiment.db").string();
  for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(path + suffix);
  { ResultsStore store(path); }
  ReportOptions options;
  options.db = path;
  options.out_dir = (Dir() / "never").string();
  try {
    WriteReport(options);
    FAIL() << "a DB without experiments was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("holds no experiment"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(options.out_dir));
}

TEST(ReportSpec, ImageSizesOutOfRangeAreRefusedWithTheirPlace) {
  const std::string spec = testing::WriteTextFile(
      Dir().string(), "tiny.toml",
      "dpi = 150\n[[figure]]\nid = \"a\"\ntype = \"lines\"\nquery = \"SELECT 1 AS x, 1 AS y\"\n"
      "dpi = 5\n");
  ReportOptions options;
  options.db = EmptyExperimentDb("sizes.db");
  options.out_dir = (Dir() / "sizes").string();
  options.spec = spec;
  try {
    WriteReport(options);
    FAIL() << "dpi = 5 was accepted";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("tiny.toml:2: figure 'a'"), std::string::npos) << m;
    EXPECT_NE(m.find("out of range"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace ladder::reports
