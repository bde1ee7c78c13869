// The report page's trajectory viewer as HTML: the motion's data embedded as JSON that parses and
// holds the view (compact numbers, at most kMaxViewerSamples samples with the last kept), the
// controls, and nothing that could close its script element. The viewer in a browser:
// tests/browser/test_viewer.py.
#include "viewer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace ladder::reports {
namespace {

TrajectoryView Line(size_t samples) {
  TrajectoryView v;
  v.title = "a <title> & \"quotes\"";
  v.motion.robots.resize(2);
  v.motion.sigma.resize(2);
  for (size_t k = 0; k < samples; ++k) {
    const double x = 0.123456789 * static_cast<double>(k);
    v.motion.t.push_back(static_cast<double>(k));
    v.motion.robots[0].emplace_back(x, 0.0);
    v.motion.robots[1].emplace_back(x, 100.0);
    v.motion.sigma[0].push_back(1.0 / 3.0);
    v.motion.sigma[1].push_back(std::nan(""));
  }
  v.goals = {v.motion.robots[0].back(), v.motion.robots[1].back()};
  v.robot_radii = {10, 10};
  return v;
}

// The JSON of the viewer's <script type="application/json">.
nlohmann::json DataOf(const std::string& html) {
  const std::string open = "<script type=\"application/json\" class=\"lv-data\">";
  const size_t begin = html.find(open) + open.size();
  return nlohmann::json::parse(html.substr(begin, html.find("</script>", begin) - begin));
}

TEST(Viewer, EmbedsTheMotionCompactlyWithTheControls) {
  TrajectoryView v = Line(301);
  v.overlay = v.motion;
  v.overlay_label = "optimal </script>";
  v.obstacles = {{{1, 1}, {2, 1}, {2, 2}}};
  v.bounds = std::make_pair(Vec2(-50, -50), Vec2(100, 150));
  const std::string html = ViewerHtml(v, "fig-1");
  EXPECT_NE(html.find("<div class=\"ladder-viewer\" id=\"fig-1\""), std::string::npos);
  for (const char* control : {"class=\"lv-play\"", "type=\"range\"", "max=\"300\"",
                              "class=\"lv-speed\"", "value=\"0.25\"", "value=\"8\""}) {
    EXPECT_NE(html.find(control), std::string::npos) << control;
  }
  // One </script> only: the data's own end.
  EXPECT_EQ(html.find("</script>"), html.rfind("</script>"));
  EXPECT_EQ(html.find("<title>"), std::string::npos);
  const nlohmann::json data = DataOf(html);
  EXPECT_EQ(data["n"], 2);
  EXPECT_EQ(data["motion"]["t"].size(), 301u);
  EXPECT_EQ(data["motion"]["p"][1].size(), 602u);
  EXPECT_EQ(data["motion"]["e"], nullptr);
  // Six significant digits for positions, four for sigma; NaN as null.
  EXPECT_EQ(data["motion"]["p"][0][2 * 300].get<double>(), 37.037);
  EXPECT_EQ(data["motion"]["s"][0][0].get<double>(), 0.3333);
  EXPECT_EQ(data["motion"]["s"][1][0], nullptr);
  EXPECT_EQ(data["ghost"]["t"].size(), 301u);
  EXPECT_EQ(data["obstacles"][0].size(), 6u);
  EXPECT_EQ(data["bounds"], nlohmann::json::parse("[-50, -50, 100, 150]"));
  EXPECT_EQ(data["colors"][0], "#0072b2");
  // The box: the bounds hold everything.
  EXPECT_EQ(data["box"], nlohmann::json::parse("[-50, -50, 100, 150]"));
  EXPECT_NE(html.find("optimal &lt;/script&gt; (ghost)"), std::string::npos);
}

TEST(Viewer, ALongMotionIsStridedKeepingItsLastSample) {
  const TrajectoryView v = Line(10'001);
  const nlohmann::json data = DataOf(ViewerHtml(v, "long"));
  const nlohmann::json& t = data["motion"]["t"];
  EXPECT_LE(t.size(), kMaxViewerSamples);
  EXPECT_GT(t.size(), kMaxViewerSamples / 2);
  EXPECT_EQ(t.front().get<double>(), 0.0);
  EXPECT_EQ(t.back().get<double>(), 10000.0);
  EXPECT_EQ(data["motion"]["p"][0].size(), 2 * t.size());
  EXPECT_EQ(data["motion"]["s"][0].size(), t.size());
}

TEST(Viewer, TheScriptIsSharedAndLoadsNothing) {
  const std::string script = ViewerScript();
  EXPECT_EQ(script.rfind("<script>", 0), 0u);
  EXPECT_EQ(script.find("http"), std::string::npos);
  EXPECT_EQ(script.find("fetch"), std::string::npos);
  EXPECT_NE(script.find("window.ladderViewers"), std::string::npos);
  const TrajectoryView v = Line(3);
  const std::string first = ViewerFigure(v, "a", true), second = ViewerFigure(v, "b", false);
  EXPECT_EQ(first.rfind(script, 0), 0u);
  EXPECT_EQ(second.find("window.ladderViewers"), std::string::npos);
  EXPECT_NE(second.find("<summary>Play the motion</summary>"), std::string::npos);
}

TEST(Viewer, RefusesABadIdAndAnEmptyMotion) {
  EXPECT_THROW(ViewerHtml(Line(3), "a b"), std::invalid_argument);
  EXPECT_THROW(ViewerHtml(Line(3), ""), std::invalid_argument);
  TrajectoryView v = Line(3);
  v.goals.pop_back();
  EXPECT_THROW(ViewerHtml(v, "a"), std::invalid_argument);
  TrajectoryView empty = Line(3);
  empty.motion = Motion{};
  empty.motion.robots.resize(2);
  EXPECT_THROW(ViewerHtml(empty, "a"), std::invalid_argument);
}

}  // namespace
}  // namespace ladder::reports
