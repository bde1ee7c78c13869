// `ladder report` and `ladder render` through the real CLI: every figure of the paper spec is
// written and linked from index.html, missing data is said and does not stop the report, bad
// specs, runs and output paths are refused with the place and the reason.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <regex>
#include <set>

#include "cli_runner.h"
#include "report_html.h"
#include "sqlite_rows.h"
#include "svg_xml.h"

namespace ladder {
namespace {

namespace fs = std::filesystem;
using testing::CliResult;
using testing::ImagesOf;

CliResult Ladder(const std::vector<std::string>& args) {
  return testing::RunProgram(LADDER_CLI, args);
}

fs::path Dir() {
  return testing::ScratchDir(::testing::TempDir(), "ladder-report");
}

std::string WriteFile(const std::string& name, const std::string& text) {
  return testing::WriteTextFile(Dir().string(), name, text);
}

// The instances of the paper's trajectory figures, for ALG1 s = 3 and ALG2 c = 0.5, with the
// optimal motion: everything the paper spec draws, on a small grid.
const char* kSmallPaper = R"(name = "small-paper"
[world]
plugin = "ideal_spring"
[controller]
plugin = "alg1"
[solver]
plugin = "chen_optimal"
[instance]
L = 200
alpha_deg = 1
[run]
record = "instance.alpha_deg in [1, 45]"
[sweep]
controller = [{ plugin = "alg1", s = 3 }, { plugin = "alg2", s = 3, c = 0.5 }]
"instance.L" = [200, 400]
"instance.alpha_deg" = [1, 20, 45, 70]
)";

std::string SmallPaperDb() {
  static const std::string db = [] {
    std::string path = (Dir() / "small-paper.db").string();
    const CliResult r =
        Ladder({"run", WriteFile("small-paper.toml", kSmallPaper), "--db", path, "-q"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return path;
  }();
  return db;
}

TEST(Report, ThePaperSpecWritesEveryFigureAndTheClaimsTable) {
  const fs::path out = Dir() / "report";
  fs::remove_all(out);
  const CliResult r = Ladder({"report", SmallPaperDb(), "-o", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("21 figures (0 without data)"), std::string::npos) << r.out;
  const std::string html = testing::ReadWholeFile((out / "index.html").string());
  const std::vector<std::string> images = ImagesOf(html);
  EXPECT_EQ(images.size(), 21u);
  for (const char* id :
       {"fig02-L200", "fig05", "fig06", "fig08", "fig09-L200", "fig10", "fig11-L200", "fig12",
        "fig13", "fig14-L400", "fig15", "fig16", "heat-alg1", "heat-alg2", "best-s", "best-c",
        "n-minus-l", "n-against-c", "max-sigma"}) {
    EXPECT_NE(std::find(images.begin(), images.end(), std::string(id) + ".png"), images.end())
        << id;
  }
  for (const std::string& image : images) {
    // Self-contained: images beside the page, nothing fetched from elsewhere.
    EXPECT_EQ(image.find('/'), std::string::npos) << image;
    const cv::Mat png = cv::imread((out / image).string());
    ASSERT_FALSE(png.empty()) << image;
    EXPECT_EQ(png.cols, 1200) << image;
    EXPECT_EQ(png.rows, 750) << image;
  }
  EXPECT_EQ(html.find("http"), std::string::npos) << "the page must not load anything";
  // Each of the 8 motion figures has its viewer (tests/browser/test_viewer.py plays them), with
  // the motion embedded; the viewers' script is in the page once.
  for (const char* id :
       {"fig02-L200", "fig02-L400", "fig05", "fig06", "fig08", "fig10", "fig12", "fig13"}) {
    EXPECT_NE(html.find("<div class=\"ladder-viewer\" id=\"" + std::string(id) + "-viewer\""),
              std::string::npos)
        << id;
  }
  const auto count = [&](const std::string& what) {
    size_t n = 0;
    for (size_t at = html.find(what); at != std::string::npos; at = html.find(what, at + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count("class=\"ladder-viewer\""), 8u);
  EXPECT_EQ(count("<script type=\"application/json\""), 8u);
  EXPECT_EQ(count("window.ladderViewers = "), 1u);
  // The claims table: ten rows, each with a verdict.
  const std::regex row(R"re(<tr class="(holds|fails|nodatarow)"><td>(\d+)</td>)re");
  std::set<int> claims;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), row); it != std::sregex_iterator();
       ++it) {
    claims.insert(std::stoi((*it)[2]));
  }
  EXPECT_EQ(claims, (std::set<int>{1, 2, 3, 4, 5, 6, 7, 8, 9, 10}));
  // Each claim links to a figure of the page: claim 1 to N - (L - eps), claim 7 to N against c,
  // claim 10 to the largest sigma of every run (not to Fig. 15, which holds only two runs).
  const std::regex link(R"re(<tr class="[a-z]+"><td>(\d+)</td>.*?<a href="#([^"]+)">)re");
  std::map<int, std::string> figure_of;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), link); it != std::sregex_iterator();
       ++it) {
    figure_of[std::stoi((*it)[1])] = (*it)[2];
    EXPECT_NE(html.find("<figure id=\"" + (*it)[2].str() + "\""), std::string::npos)
        << "claim " << (*it)[1] << " links to a figure the page lacks: " << (*it)[2];
  }
  EXPECT_EQ(figure_of.size(), 10u);
  EXPECT_EQ(figure_of[1], "n-minus-l");
  EXPECT_EQ(figure_of[7], "n-against-c");
  EXPECT_EQ(figure_of[10], "max-sigma");
  // The instance of Figs. 2 (L = 400), 5, 8 and 12 attains the lower bound (Theorem 1): the optimal
  // motion drawn is one of many, and the captions say so; those of Theorem 2's (L = 200,
  // alpha = 1) do not.
  const auto caption = [&](const std::string& id) {
    const size_t at = html.find("<figure id=\"" + id + "\"");
    return at == std::string::npos ? std::string()
                                   : html.substr(at, html.find("</figure>", at) - at);
  };
  for (const char* id : {"fig02-L400", "fig05", "fig08", "fig12"}) {
    EXPECT_NE(caption(id).find("one of many"), std::string::npos) << id << ": " << caption(id);
  }
  for (const char* id : {"fig02-L200", "fig06", "fig10", "fig13"}) {
    EXPECT_FALSE(caption(id).empty()) << id;
    EXPECT_EQ(caption(id).find("one of many"), std::string::npos) << id << ": " << caption(id);
  }
}

// Every figure is also an SVG beside its PNG, drawn by the same calls at the same size, and its
// caption links it next to its data.
TEST(Report, EveryFigureIsAlsoAnSvgThatItsCaptionLinks) {
  const fs::path out = Dir() / "svg";
  fs::remove_all(out);
  const CliResult r = Ladder({"report", SmallPaperDb(), "-o", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string html = testing::ReadWholeFile((out / "index.html").string());
  const std::vector<std::string> images = ImagesOf(html);
  ASSERT_EQ(images.size(), 21u);
  std::vector<std::string> svgs;
  for (const std::string& image : images) {
    const std::string svg = fs::path(image).replace_extension(".svg").string();
    EXPECT_TRUE(fs::is_regular_file(out / svg)) << svg;
    svgs.push_back((out / svg).string());
    // In the figure's caption, after the link to its data.
    const std::string id = fs::path(image).stem().string();
    const size_t figure = html.find("<figure id=\"" + id + "\"");
    ASSERT_NE(figure, std::string::npos) << id;
    const std::string block = html.substr(figure, html.find("</figure>", figure) - figure);
    const size_t data = block.find(".csv\">data (");
    const size_t link = block.find("<a href=\"" + svg + "\">SVG</a>");
    EXPECT_NE(link, std::string::npos) << block;
    EXPECT_LT(data, link) << block;
  }
  if (!testing::HavePython()) GTEST_SKIP() << testing::kPython << " is needed to parse the SVGs";
  const std::vector<testing::SvgDocument> docs = testing::ParseSvgFiles(svgs);
  ASSERT_EQ(docs.size(), svgs.size());
  for (size_t i = 0; i < docs.size(); ++i) {
    EXPECT_EQ(docs[i].error, "") << svgs[i];
    ASSERT_FALSE(docs[i].elements.empty()) << svgs[i];
    const testing::SvgElement& root = docs[i].elements.front();
    EXPECT_EQ(root.tag, "svg") << svgs[i];
    EXPECT_EQ(root.attrs.at("width"), "8in") << svgs[i];  // the spec's 8 x 5 in at 150 dpi
    EXPECT_EQ(root.attrs.at("height"), "5in") << svgs[i];
    EXPECT_EQ(root.attrs.at("viewBox"), "0 0 1200 750") << svgs[i];
    EXPECT_GE(docs[i].All("text").size(), 3u) << svgs[i] << ": title and axes at least";
  }
  // The heat map's cells are in it, one whole-pixel rect per row of its data, and a motion's
  // paths.
  const auto doc = [&](const std::string& id) {
    const auto it = std::find(images.begin(), images.end(), id + ".png");
    return it == images.end() ? testing::SvgDocument{"missing", {}}
                              : docs[static_cast<size_t>(it - images.begin())];
  };
  const std::string cells = testing::ReadWholeFile((out / "heat-alg1.csv").string());
  int crisp = 0;
  for (const testing::SvgElement& e : doc("heat-alg1").All("rect")) {
    crisp += e.attrs.count("shape-rendering");
  }
  EXPECT_EQ(crisp, std::count(cells.begin(), cells.end(), '\n') - 1);
  EXPECT_EQ(doc("heat-alg1").All("linearGradient").size(), 1u);  // its colour bar
  EXPECT_GE(doc("fig13").All("polyline").size(), 4u);  // both robots, run and optimal motion
}

// The page as a browser shows it: Debian's chromium, headless, loads index.html from the disk and
// the page's own load handler counts the images it could show.
TEST(Report, AHeadlessBrowserShowsEveryImage) {
  if (testing::RunProgram("/bin/sh", {"-c", "command -v chromium"}).exit_code != 0) {
    GTEST_SKIP() << "chromium is not installed (scripts/deps installs it)";
  }
  const fs::path out = Dir() / "browser";
  fs::remove_all(out);
  ASSERT_EQ(Ladder({"report", SmallPaperDb(), "-o", out.string()}).exit_code, 0);
  const CliResult r = testing::RunProgram(
      "/bin/sh",
      {"-c",
       "timeout 120 chromium --headless --no-sandbox --disable-gpu "
       "--virtual-time-budget=10000 --dump-dom " +
           testing::ShellQuote("file://" + (out / "index.html").string()) + " 2>/dev/null"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("data-images-shown=\"21/21\""), std::string::npos) << r.out.substr(0, 2000);
}

// Two sweeps of the small paper grid, the second with a stiffer spring, compared: every figure
// draws both (the trajectories side by side), the page lists both, a browser shows every image,
// and an experiment given twice is refused.
TEST(Report, TwoExperimentsAreComparedInEveryFigure) {
  const std::string db = (Dir() / "compared.db").string();
  for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(db + suffix);
  const std::string config = WriteFile("small-paper-compared.toml", kSmallPaper);
  ASSERT_EQ(Ladder({"run", config, "--db", db, "-q", "--tag", "k10"}).exit_code, 0);
  ASSERT_EQ(
      Ladder({"run", config, "--db", db, "-q", "--tag", "k40", "--set", "world.k=40"}).exit_code,
      0);
  const fs::path out = Dir() / "compared";
  fs::remove_all(out);
  const CliResult r =
      Ladder({"report", db, "-o", out.string(), "--experiment", "1", "--experiment", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("; experiments 1, 2 compared, "), std::string::npos) << r.out;
  for (const char* id : {"fig08", "fig12", "heat-alg1"}) {
    for (const char* e : {"-e1", "-e2"}) {
      EXPECT_TRUE(fs::is_regular_file(out / (std::string(id) + e + ".png"))) << id << e;
      EXPECT_TRUE(fs::is_regular_file(out / (std::string(id) + e + ".svg"))) << id << e;
    }
  }
  EXPECT_TRUE(fs::is_regular_file(out / "fig09-L200.png"));
  const std::string html = testing::ReadWholeFile((out / "index.html").string());
  EXPECT_NE(html.find("<li><b>k10</b>: experiment 1 (<code>small-paper</code>, tag <code>k10"),
            std::string::npos);
  EXPECT_NE(html.find("<li><b>k40</b>: experiment 2 (<code>small-paper</code>, tag <code>k40"),
            std::string::npos);
  EXPECT_NE(html.find("<a href=\"fig08-e1.svg\">SVG of k10</a>, <a href=\"fig08-e2.svg\">SVG of "
                      "k40</a>"),
            std::string::npos);
  // Each trajectory panel plays in a viewer of its own.
  EXPECT_NE(html.find("id=\"fig08-e1-viewer\""), std::string::npos);
  EXPECT_NE(html.find("id=\"fig08-e2-viewer\""), std::string::npos);
  const std::smatch figures = [&] {
    std::smatch m;
    static const std::regex count(": (\\d+) figures \\(");
    std::regex_search(r.out, m, count);
    return m;
  }();
  ASSERT_EQ(figures.size(), 2U) << r.out;
  EXPECT_EQ(ImagesOf(html).size(), std::stoul(figures[1].str()));
  if (testing::RunProgram("/bin/sh", {"-c", "command -v chromium"}).exit_code == 0) {
    const CliResult page = testing::RunProgram(
        "/bin/sh",
        {"-c",
         "timeout 120 chromium --headless --no-sandbox --disable-gpu "
         "--virtual-time-budget=10000 --dump-dom " +
             testing::ShellQuote("file://" + (out / "index.html").string()) + " 2>/dev/null"});
    ASSERT_EQ(page.exit_code, 0) << page.err;
    EXPECT_NE(
        page.out.find("data-images-shown=\"" + figures[1].str() + "/" + figures[1].str() + "\""),
        std::string::npos)
        << page.out.substr(0, 2000);
  }
  const CliResult twice = Ladder(
      {"report", db, "-o", (Dir() / "twice").string(), "--experiment", "2", "--experiment", "2"});
  EXPECT_EQ(twice.exit_code, 2);
  EXPECT_NE(twice.err.find("experiment 2 is given twice"), std::string::npos) << twice.err;
  EXPECT_FALSE(fs::exists(Dir() / "twice"));
}

TEST(Report, MissingDataIsSaidAndTheReportStillRenders) {
  const std::string config = WriteFile("alg1-only.toml", R"(name = "alg1-only"
[world]
plugin = "ideal_spring"
[controller]
plugin = "alg1"
[instance]
L = 600
alpha_deg = 30
[sweep]
"instance.alpha_deg" = [30, 60]
)");
  const std::string db = (Dir() / "alg1-only.db").string();
  fs::remove(db);
  ASSERT_EQ(Ladder({"run", config, "--db", db, "-q"}).exit_code, 0);
  const fs::path out = Dir() / "sparse";
  fs::remove_all(out);
  const CliResult r = Ladder({"report", db, "-o", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Only the best-s map and the claims' N - (L - eps) and max sigma have data (ALG1 runs, no
  // solver, no trajectories, no ALG2).
  EXPECT_NE(r.out.find("21 figures (18 without data)"), std::string::npos) << r.out;
  const std::string html = testing::ReadWholeFile((out / "index.html").string());
  EXPECT_NE(html.find("No data: "), std::string::npos);
  EXPECT_NE(html.find("no data"), std::string::npos);
  std::vector<std::string> svgs;
  for (const std::string& image : ImagesOf(html)) {
    EXPECT_FALSE(cv::imread((out / image).string()).empty()) << image;
    // Its SVG too, linked, saying the same.
    const std::string svg = fs::path(image).replace_extension(".svg").string();
    EXPECT_NE(html.find("<a href=\"" + svg + "\">SVG</a>"), std::string::npos) << svg;
    svgs.push_back((out / svg).string());
  }
  if (!testing::HavePython()) GTEST_SKIP() << testing::kPython << " is needed to parse the SVGs";
  int saying_no_data = 0;
  for (const testing::SvgDocument& doc : testing::ParseSvgFiles(svgs)) {
    EXPECT_EQ(doc.error, "");
    bool says = false;
    for (const testing::SvgElement& t : doc.All("text")) {
      says = says || t.text.find("no data") != std::string::npos;
    }
    saying_no_data += says;
  }
  EXPECT_EQ(saying_no_data, 18);
}

// Without --spec, an experiment of controllers the paper's figures do not draw gets the
// comparison of its controllers, and says so; the paper's controllers keep the paper's report.
// A recorded run of a controller of scenes only (goal_seeker) with a solver of the paper's
// instance (chen_optimal) keeps the optimal motion the solver gives for that instance.
TEST(Report, ControllersThePaperDoesNotDrawGetTheComparisonSpec) {
  const std::string config = WriteFile("compare.toml", R"(name = "compare"
[world]
plugin = "ideal_spring"
[controller]
plugin = "alg2"
[solver]
plugin = "chen_optimal"
[instance]
L = 200
alpha_deg = 1
[run]
record = "all"
[sweep]
controller = [{ plugin = "goal_seeker" }, { plugin = "alg2", c = 0.5 }]
"instance.alpha_deg" = [1, 30, 60]
)");
  const std::string db = (Dir() / "compare.db").string();
  fs::remove(db);
  const CliResult run = Ladder({"run", config, "--db", db, "-q"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string optimal =
      "SELECT r.alpha_deg, o.t, o.ax, o.ay, o.bx, o.by FROM optimal_trajectories o JOIN runs r ON "
      "r.id = o.run_id WHERE r.controller = '";
  const std::vector<std::string> seeker =
      testing::QueryRows(db, optimal + "goal_seeker' ORDER BY 1, 2");
  ASSERT_FALSE(seeker.empty());
  EXPECT_EQ(seeker, testing::QueryRows(db, optimal + "alg2' ORDER BY 1, 2"));
  const std::string out = (Dir() / "compare-report").string();
  const CliResult r = Ladder({"report", db, "-o", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("ladder: the experiment has controllers the paper's figures do not draw"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.out.find("6 figures (0 without data)"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::is_regular_file(fs::path(out) / "outcomes.png"));
  EXPECT_EQ(testing::ReadWholeFile((fs::path(out) / "outcomes.csv").string()),
            "x,y,z\nreached,\"goal_seeker {\"\"synchronise\"\":true}\",3\n"
            "reached,\"alg2 {\"\"s\"\":3.0,\"\"c\"\":0.5}\",3\n");
  // --spec still chooses: the paper's figures of the same DB.
  const CliResult paper = Ladder({"report", db, "-o", out + "-paper", "--spec",
                                  std::string(LADDER_SOURCE_DIR) + "/reports/specs/paper.toml"});
  ASSERT_EQ(paper.exit_code, 0) << paper.err;
  EXPECT_EQ(paper.err, "");
  EXPECT_NE(paper.out.find("21 figures"), std::string::npos) << paper.out;
}

TEST(Report, BadSpecsNameTheFileTheFigureAndWhatIsWrong) {
  const std::string db = SmallPaperDb();
  const fs::path out = Dir() / "bad-spec";
  struct Case {
    const char* name;
    const char* figure;
    const char* pattern;
  } cases[] = {
      {"type.toml", "id = \"a\"\ntype = \"pie\"\nquery = \"SELECT 1 AS x, 2 AS y\"",
       R"(type\.toml:\d+:\d+: figure 'a': unknown plot type 'pie'; the types are lines, heatmap)"},
      {"sql.toml", "id = \"b\"\ntype = \"lines\"\nquery = \"SELECT x FROM nowhere\"",
       R"(sql\.toml:\d+:\d+: figure 'b': .*no such table: nowhere)"},
      {"column.toml", "id = \"c\"\ntype = \"lines\"\nquery = \"SELECT alpha_deg, steps FROM runs\"",
       R"(column\.toml:\d+:\d+: figure 'c': the query has no column 'x' \(it returns alpha_deg, steps\))"},
      {"write.toml", "id = \"d\"\ntype = \"lines\"\nquery = \"DELETE FROM runs\"",
       R"(write\.toml:\d+:\d+: figure 'd': .*read-only)"},
      {"key.toml", "id = \"e\"\ntype = \"lines\"\nquery = \"SELECT 1 AS x, 1 AS y\"\ncolour = 1",
       R"(key\.toml:\d+:\d+: figure 'e': unknown key 'colour')"},
      {"categorical.toml",
       "id = \"f\"\ntype = \"heatmap\"\nquery = \"SELECT 1 AS x, 1 AS y, 1 AS z\"\n"
       "categorical = \"yes\"",
       R"(categorical\.toml:\d+:\d+: figure 'f': 'categorical' must be true or false)"},
  };
  for (const Case& c : cases) {
    const std::string spec = WriteFile(c.name, std::string("[[figure]]\n") + c.figure + "\n");
    const CliResult r = Ladder({"report", db, "-o", out.string(), "--spec", spec});
    EXPECT_EQ(r.exit_code, 2) << c.name << ": " << r.err;
    EXPECT_TRUE(std::regex_search(r.err, std::regex(c.pattern))) << c.name << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  EXPECT_FALSE(fs::exists(out / "index.html")) << "nothing is written for a bad spec";
  const std::string broken = WriteFile("broken.toml", "[[figure]\n");
  const CliResult r = Ladder({"report", db, "-o", out.string(), "--spec", broken});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(std::regex_search(r.err, std::regex(R"(broken\.toml:1:\d+: )"))) << r.err;
}

TEST(Report, BadDbsExperimentsAndOutputFoldersAreRefused) {
  CliResult r = Ladder({"report", (Dir() / "none.db").string(), "-o", (Dir() / "x").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("does not exist"), std::string::npos) << r.err;
  r = Ladder({"report", SmallPaperDb(), "-o", (Dir() / "x").string(), "--experiment", "99"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("has no experiment 99"), std::string::npos) << r.err;
  const std::string file = WriteFile("a-file", "not a folder\n");
  r = Ladder({"report", SmallPaperDb(), "-o", file + "/inside"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("cannot be created or is not writable"), std::string::npos) << r.err;
}

int RunId(const std::string& db, const std::string& where) {
  const CliResult r =
      Ladder({"query", db, "SELECT id FROM run_summary WHERE " + where, "--format", "csv"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return std::stoi(r.out.substr(r.out.find('\n') + 1));
}

// Every frame of the video `path` (none when it cannot be opened).
std::vector<cv::Mat> FramesOf(const std::string& path) {
  cv::VideoCapture video(path);
  EXPECT_TRUE(video.isOpened()) << path;
  std::vector<cv::Mat> frames;
  for (cv::Mat f; video.read(f);) frames.push_back(f.clone());
  return frames;
}

TEST(Render, APngAndAnAnimationOfARecordedRun) {
  const std::string db = SmallPaperDb();
  const int id = RunId(db, "controller = 'alg2' AND L = 200 AND alpha_deg = 1");
  const std::string png = (Dir() / "run.png").string();
  CliResult r = Ladder({"render", db, "--run", std::to_string(id), "-o", png, "--optimal"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const cv::Mat image = cv::imread(png);
  ASSERT_FALSE(image.empty());
  EXPECT_EQ(image.cols, 1200);
  EXPECT_EQ(image.rows, 900);
  const std::string avi = (Dir() / "run.avi").string();
  fs::remove(avi);
  r = Ladder(
      {"render", db, "--run", std::to_string(id), "-o", avi, "--seconds", "1", "--fps", "10"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Read back: 10 frames of 960 x 720, the first and the last different.
  const std::vector<cv::Mat> frames = FramesOf(avi);
  ASSERT_EQ(frames.size(), 10u);
  EXPECT_EQ(frames[0].cols, 960);
  EXPECT_EQ(frames[0].rows, 720);
  EXPECT_GT(cv::norm(frames.front(), frames.back(), cv::NORM_L1), 0.0);
  // WebM (VP8) and MP4 (H.264), which browsers play (tests/browser/test_video.py plays them):
  // fps x seconds frames, also when that is more than the motion's samples (235; the MP4, whose
  // encoder is the faster).
  const struct {
    const char* name;
    const char* seconds;
    size_t frames;
  } videos[] = {{"run.webm", "3", 30}, {"run.mp4", "25", 250}};
  for (const auto& v : videos) {
    const std::string video = (Dir() / v.name).string();
    fs::remove(video);
    r = Ladder({"render", db, "--run", std::to_string(id), "-o", video, "--seconds", v.seconds,
                "--fps", "10"});
    ASSERT_EQ(r.exit_code, 0) << v.name << ": " << r.err;
    EXPECT_EQ(r.err, "") << v.name;
    const std::vector<cv::Mat> played = FramesOf(video);
    EXPECT_EQ(played.size(), v.frames) << v.name;
    ASSERT_FALSE(played.empty()) << v.name;
    EXPECT_EQ(played[0].cols, 960) << v.name;
    EXPECT_EQ(played[0].rows, 720) << v.name;
  }
}

TEST(Render, AnSvgOfARecordedRun) {
  const std::string db = SmallPaperDb();
  const int id = RunId(db, "controller = 'alg2' AND L = 200 AND alpha_deg = 1");
  const std::string svg = (Dir() / "run.svg").string();
  fs::remove(svg);
  const CliResult r = Ladder({"render", db, "--run", std::to_string(id), "-o", svg, "--optimal"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_TRUE(fs::is_regular_file(svg));
  if (!testing::HavePython()) GTEST_SKIP() << testing::kPython << " is needed to parse the SVG";
  const testing::SvgDocument doc = testing::ParseSvgFiles({svg}).front();
  ASSERT_EQ(doc.error, "");
  const testing::SvgElement& root = doc.elements.front();
  EXPECT_EQ(root.attrs.at("width"), "8in");  // the PNG's 8 x 6 in at 150 dpi
  EXPECT_EQ(root.attrs.at("height"), "6in");
  EXPECT_EQ(root.attrs.at("viewBox"), "0 0 1200 900");
  bool title = false;
  for (const testing::SvgElement& t : doc.All("text")) {
    title = title || t.text == "run " + std::to_string(id);
  }
  EXPECT_TRUE(title);
  // Both robots' paths, and the optimal motion's, dashed.
  int dashed = 0;
  for (const testing::SvgElement& p : doc.All("polyline"))
    dashed += p.attrs.count("stroke-dasharray");
  EXPECT_EQ(dashed, 2);
  EXPECT_GE(doc.All("polyline").size(), 4u);
}

// Pixels of `image` within `tolerance` (sum of channel differences) of the RGB colour.
int CountRgb(const cv::Mat& image, int r, int g, int b, int tolerance = 12) {
  int n = 0;
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) {
      const cv::Vec3b& p = image.at<cv::Vec3b>(y, x);
      if (std::abs(p[2] - r) + std::abs(p[1] - g) + std::abs(p[0] - b) <= tolerance) ++n;
    }
  }
  return n;
}

// A square carried by four robots into a wall, which robot 1 meets: the run ends in a collision;
// and the same square beside a shorter wall, reaching its goal. Both recorded.
const char* kSquareScene = R"(name = "square"
[world]
plugin = "ideal_spring"
[controller]
plugin = "goal_seeker"
[scene]
payload = [[-40, -40], [40, -40], [40, 40], [-40, 40]]
start = [0, 0, 0]
goal = [500, 0, 45]
robot_radius = 8
bounds = [[-100, -300], [700, 300]]
[run]
record = "all"
max_steps = 3000
[sweep]
"scene.obstacles" = [[[[250, -30], [280, -30], [280, 200], [250, 200]]],
                     [[[250, 100], [280, 100], [280, 200], [250, 200]]]]
)";

TEST(Render, ManyRobotsObstaclesBoundsAndTheCollisionInPicturesAndVideos) {
  const std::string db = (Dir() / "square.db").string();
  fs::remove(db);
  CliResult r = Ladder({"run", WriteFile("square.toml", kSquareScene), "--db", db, "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(testing::QueryRows(db,
                               "SELECT id, status, robot_count, collision_part FROM runs "
                               "ORDER BY id"),
            (std::vector<std::string>{"1|collision|4|robot 1", "2|reached|4|NULL"}));
  // The obstacle's fill (222, 214, 198), the collision's red (200, 0, 0), each robot's colour.
  const auto picture = [&](int run) {
    const std::string png = (Dir() / ("square-" + std::to_string(run) + ".png")).string();
    const CliResult rendered = Ladder({"render", db, "--run", std::to_string(run), "-o", png});
    EXPECT_EQ(rendered.exit_code, 0) << rendered.err;
    return cv::imread(png);
  };
  const cv::Mat collided = picture(1), reached = picture(2);
  ASSERT_FALSE(collided.empty());
  ASSERT_FALSE(reached.empty());
  EXPECT_GT(CountRgb(collided, 222, 214, 198), 2000);
  EXPECT_GT(CountRgb(reached, 222, 214, 198), 1000);
  EXPECT_GT(CountRgb(collided, 200, 0, 0), 100);
  EXPECT_EQ(CountRgb(reached, 200, 0, 0), 0);
  // Okabe and Ito's first four colours: robots 0 to 3.
  const int colours[4][3] = {{0, 114, 178}, {213, 94, 0}, {0, 158, 115}, {204, 121, 167}};
  for (const auto& c : colours) {
    EXPECT_GT(CountRgb(reached, c[0], c[1], c[2]), 300) << c[0] << " " << c[1] << " " << c[2];
  }

  const std::string avi = (Dir() / "square.avi").string();
  fs::remove(avi);
  r = Ladder({"render", db, "--run", "1", "-o", avi, "--seconds", "1", "--fps", "8"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<cv::Mat> frames = FramesOf(avi);
  ASSERT_EQ(frames.size(), 8u);
  EXPECT_GT(cv::norm(frames.front(), frames.back(), cv::NORM_L1), 0.0);
  // The obstacle in every frame; the collision's red mark (beyond the legend's) in the last
  // only (Motion-JPEG blurs colours, hence the tolerance).
  for (const cv::Mat& f : frames) EXPECT_GT(CountRgb(f, 222, 214, 198, 30), 1000);
  EXPECT_GT(CountRgb(frames.back(), 200, 0, 0, 60), CountRgb(frames.front(), 200, 0, 0, 60) + 50);
}

// A run of more robots whose stored states are incomplete is refused, saying so.
TEST(Render, AManyRobotTrajectoryWithAMissingRowIsRefused) {
  const std::string db = (Dir() / "square-damaged.db").string();
  fs::remove(db);
  CliResult r = Ladder({"run", WriteFile("square.toml", kSquareScene), "--db", db, "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  sqlite3* h = nullptr;
  ASSERT_EQ(sqlite3_open(db.c_str(), &h), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(h,
                         "DELETE FROM scene_trajectories WHERE run_id = 2 AND t = 5 AND "
                         "robot = 2",
                         nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(h);
  r = Ladder({"render", db, "--run", "2", "-o", (Dir() / "damaged.png").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("run 2's scene_trajectories do not hold each of its 4 robots once at t = 5"),
            std::string::npos)
      << r.err;
}

// The paper's runs are drawn the same from a DB of schema 3 (goals and radii from the stored
// scene) as from one without the scene's columns and tables (from the run's parameters), bit for
// bit: the two describe one instance.
TEST(Render, APaperRunIsDrawnAlikeWithAndWithoutItsStoredScene) {
  const std::string db = SmallPaperDb();
  const std::string old = (Dir() / "small-paper-old.db").string();
  fs::remove(old);
  fs::copy_file(db, old);
  sqlite3* h = nullptr;
  ASSERT_EQ(sqlite3_open(old.c_str(), &h), SQLITE_OK);
  char* error = nullptr;
  ASSERT_EQ(sqlite3_exec(h,
                         "DROP TABLE scenes; DROP TABLE scene_trajectories; "
                         "DROP VIEW IF EXISTS run_summary; DROP VIEW IF EXISTS experiment_1; "
                         "ALTER TABLE runs DROP COLUMN robot_count; "
                         "ALTER TABLE runs DROP COLUMN scene_sha256;",
                         nullptr, nullptr, &error),
            SQLITE_OK)
      << (error ? error : "");
  sqlite3_close(h);
  const int id = RunId(db, "controller = 'alg2' AND L = 400 AND alpha_deg = 45");
  const std::string a = (Dir() / "with-scene.png").string(), b = (Dir() / "without.png").string();
  ASSERT_EQ(Ladder({"render", db, "--run", std::to_string(id), "-o", a, "--optimal"}).exit_code, 0);
  const CliResult r = Ladder({"render", old, "--run", std::to_string(id), "-o", b, "--optimal"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const cv::Mat with = cv::imread(a), without = cv::imread(b);
  ASSERT_FALSE(with.empty());
  ASSERT_EQ(with.size(), without.size());
  EXPECT_EQ(cv::norm(with, without, cv::NORM_INF), 0.0);
}

TEST(Render, UnknownRunsUnrecordedRunsAndBadFilesAreRefused) {
  const std::string db = SmallPaperDb();
  CliResult r = Ladder({"render", db, "--run", "123456", "-o", (Dir() / "x.png").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("there is no run 123456"), std::string::npos) << r.err;
  const int unrecorded = RunId(db, "controller = 'alg1' AND L = 400 AND alpha_deg = 20");
  r = Ladder({"render", db, "--run", std::to_string(unrecorded), "-o", (Dir() / "x.png").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("has no recorded trajectory"), std::string::npos) << r.err;
  const int recorded = RunId(db, "controller = 'alg1' AND L = 400 AND alpha_deg = 45");
  r = Ladder({"render", db, "--run", std::to_string(recorded), "-o", (Dir() / "x.gif").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(".png or .svg (a picture), .webm, .mp4 or .avi"), std::string::npos)
      << r.err;
  r = Ladder({"render", db, "--run", std::to_string(recorded), "-o",
              (Dir() / "no/such/folder/x.png").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("does not exist"), std::string::npos) << r.err;
  // A folder no file can be made in (not even by root): the video writer does not open.
  r = Ladder({"render", db, "--run", std::to_string(recorded), "-o", "/proc/ladder-test.avi"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("cannot write the animation '/proc/ladder-test.avi'"), std::string::npos)
      << r.err;
  r = Ladder({"render", db, "--run", std::to_string(recorded), "-o", "/proc/ladder-test.png"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("cannot write"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace ladder
