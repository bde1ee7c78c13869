// The report module without the CLI: the default spec is the paper's and renders on any DB of
// the schema, missing data included; a DB without experiments and bad image sizes are refused;
// on a small paper-like DB its figures do not mislead (every line its own colour, each heat map
// on its own scale, ties in the tie colour).
#include "report.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "cli_runner.h"
#include "error.h"
#include "instance.h"
#include "plot.h"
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

// A paper-like experiment: ALG1 at the nine s of Fig. 9 and ALG2 (s = 3) at five c, L = 200 and
// 400, alpha = 1, 10, 30, 60, 90, optimal time L. ALG1's N / T* spans 1 to 2.3, ALG2's 1 to 1.2
// (2 % of ALG1's range); s = 3 and c = 0.5 are the unique best below 90 degrees, where every
// run takes N = L (a tie).
// `slower` > 1 adds a second experiment, "paper-like-slower": the same runs, each taking `slower`
// times as many steps.
std::string PaperLikeDb(const std::string& name, double slower = 0.0) {
  std::string path = (Dir() / name).string();
  for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(path + suffix);
  ResultsStore store(path);
  ExperimentRecord e;
  e.name = "paper-like";
  e.config = "# synthetic";
  e.config_sha256 = std::string(64, 'b');
  e.engine_version = "test";
  std::vector<RunRecord> runs;
  const auto add = [&](const std::string& controller, double s, double c, double L, double alpha,
                       int64_t steps) {
    nlohmann::json ctl = {{"plugin", controller}, {"s", s}};
    if (controller == "alg2") ctl["c"] = c;
    RunRecord r;
    r.point_index = runs.size();
    r.point_key = "point " + std::to_string(runs.size());
    r.controller = controller;
    r.world = "ideal_spring";
    r.solver = "chen_optimal";
    r.L = L;
    r.alpha_deg = alpha;
    r.beta_deg = 180.0 - alpha;
    r.params_json = nlohmann::json{{"controller", ctl}}.dump();
    r.status = "reached";
    r.steps = steps;
    r.reached = true;
    r.optimal_time = L;
    r.ratio = static_cast<double>(steps) / L;
    r.max_sigma = 1.0;
    r.mean_sigma = 0.5;
    runs.push_back(r);
  };
  for (double L : {200.0, 400.0}) {
    for (double alpha : {1.0, 10.0, 30.0, 60.0, 90.0}) {
      const double slow = (90.0 - alpha) / 89.0;  // 1 at alpha = 1, 0 at 90
      for (int k = 0; k <= 8; ++k) {
        const double s = 0.5 * k;
        add("alg1", s, 0.0, L, alpha,
            alpha == 90.0 ? static_cast<int64_t>(L)
                          : std::lround(L * (1.0 + 1.3 * slow) + 4.0 * std::fabs(s - 3.0)));
      }
      for (double c : {0.1, 0.25, 0.5, 1.0, 2.0}) {
        add("alg2", 3.0, c, L, alpha,
            alpha == 90.0 ? static_cast<int64_t>(L)
                          : std::lround(L * (1.0 + 0.2 * slow) + 4.0 * std::fabs(c - 0.5)));
      }
    }
  }
  // A done experiment holds exactly its points (the DB opener checks it).
  e.points = runs.size();
  const int64_t id = store.BeginExperiment(e, {});
  store.InsertRuns(id, runs);
  store.FinishExperiment(id, "done");
  if (slower > 1.0) {
    for (RunRecord& r : runs) {
      r.steps = std::lround(static_cast<double>(r.steps) * slower);
      r.ratio = static_cast<double>(r.steps) / r.L;
    }
    e.name = "paper-like-slower";
    const int64_t second = store.BeginExperiment(e, {});
    store.InsertRuns(second, runs);
    store.FinishExperiment(second, "done");
  }
  return path;
}

// Pixels of `image` within `tolerance` (each channel) of `color`.
int CountColor(const cv::Mat& image, Color color, int tolerance = 2) {
  int n = 0;
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) {
      const cv::Vec3b& p = image.at<cv::Vec3b>(y, x);
      if (std::abs(p[2] - color.r) <= tolerance && std::abs(p[1] - color.g) <= tolerance &&
          std::abs(p[0] - color.b) <= tolerance) {
        ++n;
      }
    }
  }
  return n;
}

// The mean pixel position (x, y) of a colour in an image, or (-1, -1) when it is absent.
std::pair<double, double> ColorCentre(const cv::Mat& image, Color color) {
  double sx = 0, sy = 0;
  int n = 0;
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) {
      const cv::Vec3b& p = image.at<cv::Vec3b>(y, x);
      if (std::abs(p[2] - color.r) <= 2 && std::abs(p[1] - color.g) <= 2 &&
          std::abs(p[0] - color.b) <= 2) {
        sx += x;
        sy += y;
        ++n;
      }
    }
  }
  return {n > 0 ? sx / n : -1.0, n > 0 ? sy / n : -1.0};
}

class PaperLikeReport : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ReportOptions options;
    options.db = PaperLikeDb("paper-like.db");
    options.out_dir = (Dir() / "paper-like").string();
    summary_ = new ReportSummary(WriteReport(options));
  }
  static void TearDownTestSuite() {
    delete summary_;
    summary_ = nullptr;
  }
  static cv::Mat Image(const std::string& id) {
    return cv::imread((fs::path(summary_->index_html).parent_path() / (id + ".png")).string());
  }
  static ReportSummary* summary_;
};
ReportSummary* PaperLikeReport::summary_ = nullptr;

// Fig. 9 draws nine values of s: each in a colour of its own, none repeated (s = 0 and s = 3.5
// were both blue, told apart only by a dash).
TEST_F(PaperLikeReport, EveryLineOfFig9HasItsOwnColour) {
  const cv::Mat image = Image("fig09-L200");
  ASSERT_FALSE(image.empty());
  const std::vector<Color> colours = DistinctColors(9);
  for (size_t i = 0; i < colours.size(); ++i) {
    EXPECT_GT(CountColor(image, colours[i]), 40) << "the colour of line " << i << " is missing";
  }
}

// Each heat map's colour scale spans its own data: its largest ratio is drawn at the top of
// viridis and its smallest at the bottom, on whole cells (thousands of pixels; the colour bar
// holds a few hundred of each end). Before, both shared ALG1's range and ALG2's whole map was
// drawn in the bottom 9 % of the scale.
TEST_F(PaperLikeReport, EachHeatMapSpansItsOwnData) {
  for (const char* id : {"heat-alg1", "heat-alg2"}) {
    const cv::Mat image = Image(id);
    ASSERT_FALSE(image.empty()) << id;
    EXPECT_GT(CountColor(image, Viridis(1.0)), 5000) << id << ": its largest value is not on top";
    EXPECT_GT(CountColor(image, Viridis(0.0)), 5000) << id << ": its smallest is not at the bottom";
  }
}

// At alpha = 90 every s (and every c) takes N = L: those cells are ties, drawn in the tie colour,
// not as the smallest s; the unique best values are drawn in categorical colours, not viridis.
TEST_F(PaperLikeReport, BestSAndBestCMapsDrawTiesInTheTieColour) {
  for (const char* id : {"best-s", "best-c"}) {
    const cv::Mat image = Image(id);
    ASSERT_FALSE(image.empty()) << id;
    EXPECT_GT(CountColor(image, kTieColor), 5000) << id << ": no tie cells";
    EXPECT_GT(CountColor(image, DistinctColors(1)[0]), 5000) << id << ": no cells of the best";
    EXPECT_LT(CountColor(image, Viridis(0.0), 10), 100) << id << ": still viridis";
  }
}

// Theorem 1's motions (the bound L/v attained, the nearer robot with time to spare) are one of
// many optimal motions; a translation, a motion slower than the bound and a bad speed are not.
// Every figure's data is beside it as CSV (its query's rows), the page links it and shows the
// query, and a table of contents links every figure.
TEST_F(PaperLikeReport, EachFigureHasItsDataAsCsvItsSqlAndAnEntryInTheContents) {
  const fs::path dir = fs::path(summary_->index_html).parent_path();
  const std::string html = testing::ReadWholeFile(summary_->index_html);
  EXPECT_NE(html.find("<nav id=\"contents\">"), std::string::npos);
  int figures = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".png") continue;
    ++figures;
    const std::string id = entry.path().stem().string();
    const fs::path csv = dir / (id + ".csv");
    ASSERT_TRUE(fs::is_regular_file(csv)) << csv;
    EXPECT_NE(html.find("<li><a href=\"#" + id + "\">"), std::string::npos) << id;
    EXPECT_NE(html.find("<a href=\"" + id + ".csv\">data ("), std::string::npos) << id;
  }
  EXPECT_EQ(figures, summary_->figures);
  size_t details = 0;
  for (size_t at = html.find("<details><summary>SQL</summary>"); at != std::string::npos;
       at = html.find("<details><summary>SQL</summary>", at + 1)) {
    ++details;
  }
  EXPECT_EQ(details, static_cast<size_t>(summary_->figures));
  // Fig. 9 at L = 200: a line per s over alpha, each row of the CSV one point of it, as stored.
  const std::string fig9 = testing::ReadWholeFile((dir / "fig09-L200.csv").string());
  EXPECT_EQ(fig9.substr(0, fig9.find('\n')), "series,x,y");
  EXPECT_NE(html.find("data (" + std::to_string(std::count(fig9.begin(), fig9.end(), '\n') - 1) +
                      " rows, CSV)"),
            std::string::npos);
}

// Two experiments compared: the paper-like one and the same runs at twice the steps.
class ComparedReport : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ReportOptions options;
    options.db = PaperLikeDb("compared.db", 2.0);
    options.out_dir = (Dir() / "compared").string();
    options.experiment_ids = {1, 2};
    summary_ = new ReportSummary(WriteReport(options));
    for (int64_t id : {1, 2}) {
      options.experiment_ids = {id};
      options.out_dir = (Dir() / ("compared-alone-" + std::to_string(id))).string();
      alone_[id - 1] = new ReportSummary(WriteReport(options));
    }
  }
  static void TearDownTestSuite() {
    for (ReportSummary*& s : {std::ref(summary_), std::ref(alone_[0]), std::ref(alone_[1])}) {
      delete s;
      s = nullptr;
    }
  }
  static fs::path Out() { return fs::path(summary_->index_html).parent_path(); }
  static cv::Mat Image(const std::string& file) { return cv::imread((Out() / file).string()); }
  static ReportSummary* summary_;
  static ReportSummary* alone_[2];
};
ReportSummary* ComparedReport::summary_ = nullptr;
ReportSummary* ComparedReport::alone_[2] = {nullptr, nullptr};

// A lines figure draws both experiments in one image; each s keeps its colour in both (the
// second experiment's lines dashed), and the data file holds both experiments' rows, each led by
// its experiment's id.
TEST_F(ComparedReport, LinesOfBothExperimentsShareOneFigureAndEachSeriesItsColour) {
  EXPECT_EQ(summary_->experiment_ids, (std::vector<int64_t>{1, 2}));
  const cv::Mat image = Image("fig09-L200.png");
  ASSERT_FALSE(image.empty());
  const std::vector<Color> colours = DistinctColors(9);
  for (size_t i = 0; i < colours.size(); ++i) {
    EXPECT_GT(CountColor(image, colours[i]), 40) << "the colour of line " << i << " is missing";
  }
  EXPECT_FALSE(fs::exists(Out() / "fig09-L200-e1.png"));
  const std::string csv = testing::ReadWholeFile((Out() / "fig09-L200.csv").string());
  const std::string one = testing::ReadWholeFile(
      (fs::path(alone_[0]->index_html).parent_path() / "fig09-L200.csv").string());
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "experiment,series,x,y");
  const auto lines = [](const std::string& text) {
    return std::count(text.begin(), text.end(), '\n');
  };
  EXPECT_EQ(lines(csv) - 1, 2 * (lines(one) - 1));
  EXPECT_NE(csv.find("\n1,"), std::string::npos);
  EXPECT_NE(csv.find("\n2,"), std::string::npos);
}

// Heat maps and trajectories are drawn once per experiment, side by side, and the heat maps share
// one colour scale: the slower experiment holds the top of it and the faster the bottom, so the
// two can be compared cell by cell (each on its own scale, both would span all of viridis).
TEST_F(ComparedReport, HeatMapsArePanelsPerExperimentOnOneColourScale) {
  for (const char* id : {"heat-alg1", "heat-alg2"}) {
    const cv::Mat first = Image(std::string(id) + "-e1.png");
    const cv::Mat second = Image(std::string(id) + "-e2.png");
    ASSERT_FALSE(first.empty()) << id;
    ASSERT_FALSE(second.empty()) << id;
    EXPECT_FALSE(fs::exists(Out() / (std::string(id) + ".png"))) << id;
    EXPECT_GT(CountColor(first, Viridis(0.0)), 5000) << id << ": the faster is not at the bottom";
    EXPECT_LT(CountColor(first, Viridis(1.0)), 1000) << id << ": the faster reaches the top";
    EXPECT_GT(CountColor(second, Viridis(1.0)), 5000) << id << ": the slower is not on top";
    EXPECT_LT(CountColor(second, Viridis(0.0)), 1000) << id << ": the slower reaches the bottom";
  }
  const std::string html = testing::ReadWholeFile(summary_->index_html);
  EXPECT_NE(html.find("<img src=\"heat-alg1-e1.png\""), std::string::npos);
  EXPECT_NE(html.find("<img src=\"heat-alg1-e2.png\""), std::string::npos);
  // Every image of the page is one the report counted, none of them missing from the folder.
  int images = 0;
  for (size_t at = html.find("<img src=\""); at != std::string::npos;
       at = html.find("<img src=\"", at + 1)) {
    const size_t from = at + 10;
    EXPECT_TRUE(fs::is_regular_file(Out() / html.substr(from, html.find('"', from) - from)));
    ++images;
  }
  EXPECT_EQ(images, summary_->figures);
}

// The claims are checked for each experiment, in a column of its own, and the verdicts add up to
// those of the two experiments reported alone.
TEST_F(ComparedReport, ClaimsAreCheckedForEachExperimentInAColumnOfItsOwn) {
  EXPECT_EQ(summary_->claims_hold, alone_[0]->claims_hold + alone_[1]->claims_hold);
  EXPECT_EQ(summary_->claims_fail, alone_[0]->claims_fail + alone_[1]->claims_fail);
  EXPECT_EQ(summary_->claims_no_data, alone_[0]->claims_no_data + alone_[1]->claims_no_data);
  const std::string html = testing::ReadWholeFile(summary_->index_html);
  EXPECT_NE(html.find("<th>experiment 1</th><th>experiment 2</th>"), std::string::npos);
  EXPECT_NE(html.find("2 experiments compared"), std::string::npos);
  EXPECT_NE(html.find("run once for each experiment, with :experiment = 1, then 2"),
            std::string::npos);
}

// A query that names only :experiments runs once, over the list; each experiment's id is given
// once, and an unknown one is refused before anything is written.
TEST(CompareExperiments, AnExperimentsQueryRunsOnceAndRepeatedOrUnknownIdsAreRefused) {
  const std::string spec = testing::WriteTextFile(
      Dir().string(), "experiments.toml",
      "claims = false\n[[figure]]\nid = \"runs\"\ntype = \"lines\"\nquery = \"\"\"\n"
      "SELECT experiment_id AS x, count(*) AS y FROM runs WHERE experiment_id IN (:experiments)\n"
      "GROUP BY experiment_id ORDER BY x\"\"\"\n");
  ReportOptions options;
  options.db = PaperLikeDb("experiments.db", 1.5);
  options.out_dir = (Dir() / "experiments").string();
  options.spec = spec;
  options.experiment_ids = {2, 1};
  const ReportSummary s = WriteReport(options);
  EXPECT_EQ(s.figures, 1);
  EXPECT_EQ(s.experiment_id, 2);
  const std::string csv = testing::ReadWholeFile((fs::path(options.out_dir) / "runs.csv").string());
  EXPECT_EQ(csv, "x,y\n1,140\n2,140\n");
  EXPECT_NE(testing::ReadWholeFile(s.index_html).find("run once, with :experiments = 2, 1"),
            std::string::npos);
  for (const std::vector<int64_t>& ids : {std::vector<int64_t>{1, 2, 1}, {1, 3}}) {
    options.experiment_ids = ids;
    options.out_dir = (Dir() / "experiments-refused").string();
    try {
      WriteReport(options);
      FAIL() << "experiments " << ids.size() << " were accepted";
    } catch (const InputError& e) {
      const std::string m = e.what();
      EXPECT_TRUE(m.find("experiment 1 is given twice") != std::string::npos ||
                  m.find("has no experiment 3") != std::string::npos)
          << m;
    }
    EXPECT_FALSE(fs::exists(options.out_dir));
  }
}

TEST(OptimalMotion, OnlyTheoremOneMotionsWithSlackAreOneOfMany) {
  const auto many = [](double L, double alpha, double time, double v = 1.0) {
    const Instance i = PaperFamilyInstance(L, alpha, 100.0, 10.0, v, 1.0);
    return OneOfManyOptima(time, i.a_start, i.b_start, i.a_goal, i.b_goal, v);
  };
  for (double L : {200.0, 400.0, 1600.0}) {
    for (double alpha : {16.0, 45.0, 89.0}) {
      EXPECT_TRUE(many(L, alpha, L)) << L << ", " << alpha;                // the bound L/v
      EXPECT_TRUE(many(L, alpha, L / 2.0, 2.0)) << L << ", " << alpha;     // v = 2
      EXPECT_FALSE(many(L, alpha, L * (1 + 1e-6))) << L << ", " << alpha;  // slower
    }
    EXPECT_FALSE(many(L, 90.0, L)) << L;  // a translation: both robots go straight, unique
  }
  EXPECT_FALSE(many(200.0, 1.0, 206.92));  // Theorem 2 (Fig. 6)
  EXPECT_FALSE(many(400.0, 45.0, 400.0, 0.0));
}

TEST(ReportSpec, ThePaperSpecRendersOnADbWithoutRunsAsNoData) {
  ASSERT_TRUE(fs::is_regular_file(DefaultSpecPath())) << DefaultSpecPath();
  ReportOptions options;
  options.db = EmptyExperimentDb("empty.db");
  options.out_dir = (Dir() / "empty-report").string();
  const ReportSummary s = WriteReport(options);
  EXPECT_EQ(s.figures, 21);
  EXPECT_EQ(s.no_data, 21);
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
    EXPECT_NE(m.find("tiny.toml:2:1: figure 'a'"), std::string::npos) << m;
    EXPECT_NE(m.find("out of range"), std::string::npos) << m;
  }
}

// A query whose x or y holds text makes that axis one of names, in order of first appearance:
// here x is 'later' then 'earlier' and y 'low' then 'high', so the smallest value (later, low)
// is the bottom-left cell and the largest (earlier, high) the top-right one.
// Rows that place no cell (every x or y NULL) draw "no data" with the reason, not an empty frame
// that reads as a map of nothing; one row with both still draws the map.
TEST(ReportSpec, AHeatMapWhoseRowsPlaceNoCellSaysNoData) {
  const auto draw = [](const std::string& name, const std::string& query) {
    const std::string spec = testing::WriteTextFile(
        Dir().string(), name + ".toml",
        "[[figure]]\nid = \"m\"\ntype = \"heatmap\"\nquery = \"" + query + "\"\n");
    ReportOptions options;
    options.db = EmptyExperimentDb(name + ".db");
    options.out_dir = (Dir() / name).string();
    options.spec = spec;
    return WriteReport(options);
  };
  const ReportSummary none =
      draw("null-cells", "SELECT NULL AS x, 1 AS y, 2.0 AS z UNION ALL SELECT 'a', NULL, 3.0");
  EXPECT_EQ(none.figures, 1);
  EXPECT_EQ(none.no_data, 1);
  std::ifstream page(Dir() / "null-cells" / "index.html");
  const std::string html((std::istreambuf_iterator<char>(page)), std::istreambuf_iterator<char>());
  EXPECT_NE(html.find("no row has both an x and a y"), std::string::npos);
  const ReportSummary one =
      draw("one-cell", "SELECT NULL AS x, 1 AS y, 2.0 AS z UNION ALL SELECT 'a', 'b', 3.0");
  EXPECT_EQ(one.no_data, 0);
}

TEST(ReportSpec, TextInAHeatMapsXOrYNamesItsCellsInOrderOfFirstAppearance) {
  const std::string spec = testing::WriteTextFile(
      Dir().string(), "named.toml",
      "[[figure]]\nid = \"named\"\ntype = \"heatmap\"\nannotate = true\nquery = \"\"\"\n"
      "SELECT 'later' AS x, 'low' AS y, 1.0 AS z UNION ALL SELECT 'earlier', 'low', 2.0\n"
      "UNION ALL SELECT 'later', 'high', 3.0 UNION ALL SELECT 'earlier', 'high', 4.0\"\"\"\n");
  ReportOptions options;
  options.db = EmptyExperimentDb("named.db");
  options.out_dir = (Dir() / "named").string();
  options.spec = spec;
  const ReportSummary summary = WriteReport(options);
  EXPECT_EQ(summary.figures, 1);
  EXPECT_EQ(summary.no_data, 0);
  const cv::Mat image = cv::imread((fs::path(options.out_dir) / "named.png").string());
  ASSERT_FALSE(image.empty());
  const auto [low_x, low_y] = ColorCentre(image, Viridis(0.0));
  const auto [high_x, high_y] = ColorCentre(image, Viridis(1.0));
  ASSERT_GE(low_x, 0.0);
  ASSERT_GE(high_x, 0.0);
  EXPECT_LT(low_x, high_x) << "'later' appears first, so it is the left column";
  EXPECT_GT(low_y, high_y) << "'low' appears first, so it is the bottom row";
}

// `categories` fixes the categories' colours by their place in its list, whatever order the query
// returns them in: 'a' is in the left cell and 'b' in the right one; without the key 'a' comes
// first and takes the palette's first colour, with categories = ["b", "a"] 'b' takes it. A listed
// category the data lacks keeps its colour's place ("unused" before them shifts both).
TEST(ReportSpec, CategoriesFixTheColoursOfACategoricalMap) {
  const auto draw = [](const std::string& name, const std::string& categories) {
    const std::string spec = testing::WriteTextFile(
        Dir().string(), name + ".toml",
        "[[figure]]\nid = \"c\"\ntype = \"heatmap\"\ncategorical = true\n" + categories +
            "query = \"SELECT 'one' AS x, 1 AS y, 'a' AS z UNION ALL SELECT 'two', 1, 'b'\"\n");
    ReportOptions options;
    options.db = EmptyExperimentDb(name + ".db");
    options.out_dir = (Dir() / name).string();
    options.spec = spec;
    WriteReport(options);
    const cv::Mat image = cv::imread((fs::path(options.out_dir) / "c.png").string());
    EXPECT_FALSE(image.empty());
    return std::pair(ColorCentre(image, PaletteColor(0)).first,
                     ColorCentre(image, PaletteColor(1)).first);
  };
  const auto [plain_first, plain_second] = draw("categories-plain", "");
  ASSERT_GE(plain_first, 0.0);
  ASSERT_GE(plain_second, 0.0);
  EXPECT_LT(plain_first, plain_second) << "'a', first returned, takes the first colour";
  const auto [listed_first, listed_second] =
      draw("categories-listed", "categories = [\"b\", \"a\"]\n");
  ASSERT_GE(listed_first, 0.0);
  ASSERT_GE(listed_second, 0.0);
  EXPECT_GT(listed_first, listed_second) << "'b', listed first, takes the first colour";
  const auto [unused_first, unused_second] =
      draw("categories-unused", "categories = [\"unused\", \"a\", \"b\"]\n");
  EXPECT_LT(unused_first, 0.0) << "the absent category's colour is drawn";
  ASSERT_GE(unused_second, 0.0);
  EXPECT_GT(
      ColorCentre(cv::imread((Dir() / "categories-unused" / "c.png").string()), PaletteColor(2))
          .first,
      unused_second)
      << "'b' is third in the list, so it takes the third colour";
}

TEST(ReportSpec, BadCategoriesAreRefusedWithWhatIsWrong) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"categorical = true\ncategories = []\n", "non-empty list of strings"},
      {"categorical = true\ncategories = [\"a\", 2]\n", "list of strings"},
      {"categorical = true\ncategories = \"a\"\n", "non-empty list of strings"},
      {"categorical = true\ncategories = [\"a\", \"a\"]\n", "lists \"a\" twice"},
      {"categorical = true\ncategories = [\"tie\"]\n", "cannot list \"tie\""},
      {"categories = [\"a\"]\n", "add categorical = true"},
  };
  for (size_t k = 0; k < cases.size(); ++k) {
    const std::string name = "bad-categories-" + std::to_string(k);
    const std::string spec =
        testing::WriteTextFile(Dir().string(), name + ".toml",
                               "[[figure]]\nid = \"c\"\ntype = \"heatmap\"\n" + cases[k].first +
                                   "query = \"SELECT 1 AS x, 1 AS y, 'a' AS z\"\n");
    ReportOptions options;
    options.db = EmptyExperimentDb(name + ".db");
    options.out_dir = (Dir() / name).string();
    options.spec = spec;
    try {
      WriteReport(options);
      ADD_FAILURE() << cases[k].first << " was accepted";
    } catch (const InputError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(name + ".toml:1:1: figure 'c'"), std::string::npos) << m;
      EXPECT_NE(m.find(cases[k].second), std::string::npos) << m;
    }
  }
}

TEST(ReportSpec, AnnotatingACategoricalMapIsRefused) {
  const std::string spec = testing::WriteTextFile(
      Dir().string(), "annotate-categorical.toml",
      "[[figure]]\nid = \"a\"\ntype = \"heatmap\"\ncategorical = true\nannotate = true\n"
      "query = \"SELECT 1 AS x, 1 AS y, 'x' AS z\"\n");
  ReportOptions options;
  options.db = EmptyExperimentDb("annotate-categorical.db");
  options.out_dir = (Dir() / "annotate-categorical").string();
  options.spec = spec;
  try {
    WriteReport(options);
    FAIL() << "annotate with categorical was accepted";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("annotate-categorical.toml:1:1: figure 'a'"), std::string::npos) << m;
    EXPECT_NE(m.find("drop one of the two"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace ladder::reports
