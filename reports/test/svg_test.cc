// The SVG side of the Canvas: the document is well-formed XML (read back with Python's parser),
// sized in inches like the PNG with a viewBox in pixels, has one element for each primitive drawn,
// in the colour and at the place the raster has it; text is escaped and turns with the raster;
// clips and dashes carry over; and a browser draws the SVG of a real figure like the PNG.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <string>

#include "canvas.h"
#include "cli_runner.h"
#include "plot.h"
#include "svg_xml.h"
#include "trajectory_render.h"

namespace ladder::reports {
namespace {

using testing::SvgDocument;
using testing::SvgElement;

std::string Dir() {
  return testing::ScratchDir(::testing::TempDir(), "ladder-svg");
}

// The canvas's SVG parsed; the test stops (fatal failure) unless it is well-formed.
SvgDocument Parse(const Canvas& c, const std::string& name) {
  SvgDocument doc = testing::ParseSvgText(c.Svg(), Dir(), name + ".svg");
  EXPECT_EQ(doc.error, "") << name;
  return doc;
}

#define REQUIRE_PYTHON()                                                                   \
  if (!testing::HavePython()) {                                                            \
    GTEST_SKIP() << testing::kPython << " with xml.etree is needed to parse the SVG back"; \
  }

double Number(const SvgElement& e, const std::string& name) {
  const auto it = e.attrs.find(name);
  if (it == e.attrs.end()) {
    ADD_FAILURE() << "<" << e.tag << "> has no " << name;
    return std::numeric_limits<double>::quiet_NaN();
  }
  return std::stod(it->second);
}

// The drawn shapes, without the white background every document starts with.
std::vector<SvgElement> Drawn(const SvgDocument& doc, const std::string& tag) {
  std::vector<SvgElement> out;
  for (const SvgElement& e : doc.All(tag)) {
    if (e.attrs.count("id") == 0 || e.attrs.at("id") != "background") out.push_back(e);
  }
  return out;
}

// The smallest rectangle holding every pixel of `image` that is not white (empty if none).
cv::Rect InkBox(const cv::Mat& image, int tolerance = 0) {
  int x0 = image.cols, y0 = image.rows, x1 = -1, y1 = -1;
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) {
      const cv::Vec3b& p = image.at<cv::Vec3b>(y, x);
      if (3 * 255 - p[0] - p[1] - p[2] <= tolerance) continue;
      x0 = std::min(x0, x);
      y0 = std::min(y0, y);
      x1 = std::max(x1, x);
      y1 = std::max(y1, y);
    }
  }
  return x1 < 0 ? cv::Rect() : cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1);
}

TEST(CanvasSvg, IsSizedInInchesLikeThePngWithAViewBoxInPixels) {
  REQUIRE_PYTHON();
  for (const ImageSize& size : {ImageSize{8.0, 5.0, 150.0}, ImageSize{3.3, 2.1, 300.0}}) {
    const Canvas c(size);
    const SvgDocument doc = Parse(c, "size");
    ASSERT_FALSE(doc.elements.empty());
    const SvgElement& svg = doc.elements.front();
    EXPECT_EQ(svg.tag, "svg");
    EXPECT_EQ(std::stod(svg.attrs.at("width")), size.width_in);
    EXPECT_EQ(svg.attrs.at("width").substr(svg.attrs.at("width").size() - 2), "in");
    EXPECT_EQ(std::stod(svg.attrs.at("height")), size.height_in);
    EXPECT_EQ(svg.attrs.at("viewBox"),
              "0 0 " + std::to_string(size.width_px()) + " " + std::to_string(size.height_px()));
    // Only the white background, as the PNG's.
    ASSERT_EQ(doc.All("rect").size(), 1u);
    EXPECT_EQ(doc.All("rect")[0].attrs.at("fill"), "#ffffff");
  }
}

TEST(CanvasSvg, EveryDrawingCallIsAnElementOfItsKind) {
  REQUIRE_PYTHON();
  Canvas c(ImageSize{4.0, 3.0, 100.0});
  const Color blue = PaletteColor(0);
  for (int i = 0; i < 3; ++i) c.Line({10.0 + i, 10}, {200, 100}, blue, 1.0);
  for (int i = 0; i < 4; ++i) c.Polyline({{10, 10}, {50, 80}, {90, 20.0 + i}}, blue, 1.5, i % 2);
  c.Polyline({{10, 10}}, blue, 1.0);  // one point: nothing in either image
  for (int i = 0; i < 5; ++i) c.Circle({100, 100}, 5.0 + i, blue, 1.0, i % 2 == 0);
  for (int i = 0; i < 6; ++i) c.Rect(cv::Rect2d(20, 20, 30 + i, 40), blue, 1.0, i % 2 == 0);
  for (int i = 0; i < 2; ++i) c.FillPolygon({{1, 1}, {30, 5}, {10, 40.0 + i}}, blue);
  c.FillPolygon({{1, 1}, {30, 5}}, blue);  // two points: nothing
  for (int i = 0; i < 7; ++i) c.Text("label " + std::to_string(i), {50, 50}, 9, kBlack);
  c.Text("", {50, 50}, 9, kBlack);  // nothing
  for (int i = 0; i < 3; ++i) c.FillPixels(cv::Rect(100, 100 + i, 50, 1), blue);
  c.Hatch(cv::Rect(200, 100, 40, 30), kGrid, kAxis, 6.0);
  c.FillGradient(cv::Rect(10, 200, 20, 80), {kBlack, blue, kWhite});
  const SvgDocument doc = Parse(c, "kinds");
  EXPECT_EQ(Drawn(doc, "line").size(), 3u);
  EXPECT_EQ(Drawn(doc, "polyline").size(), 4u);
  EXPECT_EQ(Drawn(doc, "circle").size(), 5u);
  EXPECT_EQ(Drawn(doc, "polygon").size(), 2u);
  EXPECT_EQ(Drawn(doc, "text").size(), 7u);
  // Six Rect(), three FillPixels(), the hatch's fill and the gradient's; the hatch's diagonals
  // are one path.
  EXPECT_EQ(Drawn(doc, "rect").size(), 6u + 3u + 1u + 1u);
  EXPECT_EQ(Drawn(doc, "path").size(), 1u);
  EXPECT_EQ(Drawn(doc, "linearGradient").size(), 1u);
  // Markers are made of the same primitives: circle, square, triangle, diamond, cross.
  Canvas m(ImageSize{4.0, 3.0, 100.0});
  for (Marker k : {Marker::kCircle, Marker::kSquare, Marker::kTriangle, Marker::kDiamond,
                   Marker::kCross, Marker::kNone}) {
    m.DrawMarker({50, 50}, k, blue, 6.0);
  }
  const SvgDocument markers = Parse(m, "markers");
  EXPECT_EQ(Drawn(markers, "circle").size(), 1u);
  EXPECT_EQ(Drawn(markers, "rect").size(), 1u);
  EXPECT_EQ(Drawn(markers, "polygon").size(), 2u);
  EXPECT_EQ(Drawn(markers, "line").size(), 2u);
}

// A filled rectangle in a colour of its own: at the same place in the PNG and the SVG.
TEST(CanvasSvg, AShapeHasTheRastersColourAndPlace) {
  REQUIRE_PYTHON();
  Canvas c(ImageSize{4.0, 3.0, 100.0});
  const Color teal{12, 200, 99};
  c.Rect(cv::Rect2d(100, 50, 120, 80), teal, 1.0, true);
  c.FillPixels(cv::Rect(300, 200, 40, 20), Color{200, 10, 30});
  EXPECT_EQ(c.image().at<cv::Vec3b>(90, 160), cv::Vec3b(99, 200, 12));  // BGR
  const SvgDocument doc = Parse(c, "place");
  const std::vector<SvgElement> rects = Drawn(doc, "rect");
  ASSERT_EQ(rects.size(), 2u);
  EXPECT_EQ(rects[0].attrs.at("fill"), "#0cc863");
  // OpenCV puts a pixel's centre at whole numbers, SVG its corner; the document's group shifts by
  // half a pixel, so SVG's x is OpenCV's. The raster's fill spreads about 0.7 px past the exact
  // edges (anti-aliasing), and so does the SVG's rect.
  ASSERT_FALSE(doc.All("g").empty());
  EXPECT_EQ(doc.All("g")[0].attrs.at("transform"), "translate(0.5 0.5)");
  const double x = Number(rects[0], "x"), width = Number(rects[0], "width");
  double ink = 0.0;  // the raster's coverage along row 90
  for (int col = 0; col < c.image().cols; ++col) ink += 255 - c.image().at<cv::Vec3b>(90, col)[1];
  ink /= 255 - 200;
  EXPECT_NEAR(width, ink, 0.1);
  EXPECT_NEAR(x + width / 2, 160, 0.01);  // centred where the raster's is
  EXPECT_NEAR(Number(rects[0], "y") + Number(rects[0], "height") / 2, 90, 0.01);
  EXPECT_NEAR(Number(rects[0], "height"), 80 + 1.44, 0.01);
  // Whole pixels: the SVG rect covers exactly the pixels the raster filled.
  EXPECT_EQ(rects[1].attrs.at("fill"), "#c80a1e");
  EXPECT_EQ(Number(rects[1], "x") + 0.5, 300);
  EXPECT_EQ(Number(rects[1], "width"), 40);
  EXPECT_EQ(rects[1].attrs.at("shape-rendering"), "crispEdges");
  EXPECT_EQ(c.image().at<cv::Vec3b>(200, 300), cv::Vec3b(30, 10, 200));
  EXPECT_EQ(c.image().at<cv::Vec3b>(219, 339), cv::Vec3b(30, 10, 200));
  EXPECT_EQ(c.image().at<cv::Vec3b>(220, 340), cv::Vec3b(255, 255, 255));
  EXPECT_EQ(c.image().at<cv::Vec3b>(199, 300), cv::Vec3b(255, 255, 255));
}

// The ink across the raster's vertical column `x` (0 white .. 1 black per pixel), rows [y0, y1).
double InkAcross(const cv::Mat& image, int x, int y0, int y1) {
  double ink = 0;
  for (int y = y0; y < y1; ++y) ink += (255 - image.at<cv::Vec3b>(y, x)[0]) / 255.0;
  return ink;
}

TEST(CanvasSvg, StrokesHaveTheRastersWidthAndDashes) {
  REQUIRE_PYTHON();
  const ImageSize size{8.0, 5.0, 150.0};
  Canvas c(size);
  c.Line({10, 10}, {500, 10}, kBlack, 1.5, true);
  c.Polyline({{10, 50}, {500, 50}, {500, 300}}, kBlack, 0.5, false);
  c.Line({10, 100}, {500, 100}, kBlack, 1.0);
  c.Line({10, 150}, {500, 150}, kBlack, 2.0);
  c.Circle({300, 300}, 40, kAxis, 2.0, false);
  const SvgDocument doc = Parse(c, "strokes");
  const std::vector<SvgElement> lines = Drawn(doc, "line");
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0].attrs.at("stroke-dasharray"), "12.5 8.33");  // 6 pt dashes, 4 pt gaps
  // Each stroke as wide as the raster's ink across it (1.5, 1, 2 and 0.5 pt at 150 dpi).
  EXPECT_NEAR(Number(lines[0], "stroke-width"), InkAcross(c.image(), 15, 0, 30), 0.1);
  EXPECT_NEAR(Number(lines[1], "stroke-width"), InkAcross(c.image(), 200, 80, 120), 0.1);
  EXPECT_NEAR(Number(lines[2], "stroke-width"), InkAcross(c.image(), 200, 130, 170), 0.1);
  const SvgElement poly = Drawn(doc, "polyline").at(0);
  EXPECT_NEAR(Number(poly, "stroke-width"), InkAcross(c.image(), 200, 30, 70), 0.1);
  EXPECT_EQ(poly.attrs.count("stroke-dasharray"), 0u);
  EXPECT_EQ(poly.attrs.at("points"), "10,50 500,50 500,300");
  EXPECT_EQ(poly.attrs.at("fill"), "none");
  EXPECT_EQ(poly.attrs.at("stroke"), "#000000");
  const SvgElement circle = Drawn(doc, "circle").at(0);
  EXPECT_EQ(circle.attrs.at("stroke"), "#3c3c3c");
  EXPECT_EQ(Number(circle, "r"), 40);
  // The dashes with their round caps (half the stroke width at each end): as much of the dashed
  // line is inked in the raster as the SVG's dash array and width say.
  int inked = 0;
  for (int x = 10; x < 500; ++x) inked += c.image().at<cv::Vec3b>(10, x)[0] < 128;
  EXPECT_NEAR(inked / 490.0, (12.5 + Number(lines[0], "stroke-width")) / (12.5 + 8.33), 0.05);
}

TEST(CanvasSvg, TextIsEscapedAndSizedLikeTheRasters) {
  REQUIRE_PYTHON();
  Canvas c(ImageSize{6.0, 4.0, 150.0});
  const std::string tricky = "a < b & c > \"d\" 'e' &amp; ]]> <!--";
  c.Text(tricky, {20, 100}, 9, kBlack);
  c.Text("caf\xc3\xa9\x01", {20, 200}, 9, kBlack);  // bytes the Hershey fonts do not have
  c.Text("STEPS", {100, 400}, 12, kBlack, Align::kLeft, VAlign::kBottom);
  const SvgDocument doc = Parse(c, "text");  // well-formed despite all that
  const std::vector<SvgElement> texts = doc.All("text");
  ASSERT_EQ(texts.size(), 3u);
  EXPECT_EQ(texts[0].text, tricky);
  EXPECT_EQ(texts[1].text, "caf???");
  EXPECT_EQ(c.Svg().find(tricky), std::string::npos) << "the markup went in unescaped";
  // The capitals' ink in the raster: the SVG's baseline is at its foot, its start at its left,
  // and its width (textLength) spans it; the font's cap height is the raster's.
  Canvas alone(ImageSize{6.0, 4.0, 150.0});
  alone.Text("STEPS", {100, 400}, 12, kBlack, Align::kLeft, VAlign::kBottom);
  const cv::Rect ink = InkBox(alone.image(), 100);
  const SvgElement& t = texts[2];
  const double stroke = 2;  // Hershey's stroke at 12 pt, 150 dpi
  EXPECT_NEAR(Number(t, "y"), ink.y + ink.height - 1, stroke);
  EXPECT_NEAR(Number(t, "x"), ink.x, 2 * stroke);
  EXPECT_NEAR(Number(t, "textLength"), ink.width, 0.1 * ink.width);
  EXPECT_NEAR(Number(t, "font-size") * 0.72, ink.height - stroke, stroke);
  EXPECT_EQ(t.attrs.at("lengthAdjust"), "spacingAndGlyphs");
  EXPECT_EQ(t.attrs.count("transform"), 0u);
  EXPECT_EQ(doc.elements.front().attrs.at("space"), "preserve");  // runs of spaces kept
}

TEST(CanvasSvg, RotatedTextTurnsWithTheRaster) {
  REQUIRE_PYTHON();
  Canvas c(ImageSize{6.0, 4.0, 150.0});
  c.Text("STEPS", {300, 300}, 12, kBlack, Align::kLeft, VAlign::kMiddle, 90.0);
  const cv::Rect ink = InkBox(c.image(), 100);
  EXPECT_GT(ink.height, 2 * ink.width) << "the raster's text reads upwards";
  const SvgElement t = Parse(c, "rotated").All("text").at(0);
  const std::string& transform = t.attrs.at("transform");
  ASSERT_NE(transform.find("rotate(-90)"), std::string::npos) << transform;
  // translate(X Y): the baseline's start, at the bottom right of the upward capitals' ink.
  double x = 0, y = 0;
  ASSERT_EQ(std::sscanf(transform.c_str(), "translate(%lf %lf)", &x, &y), 2) << transform;
  EXPECT_NEAR(x, ink.x + ink.width - 1, 2);
  EXPECT_NEAR(y, ink.y + ink.height - 1, 4);
  EXPECT_NEAR(Number(t, "textLength"), ink.height, 0.1 * ink.height);
  EXPECT_THROW(c.Text("x", {10, 10}, 9, kBlack, Align::kLeft, VAlign::kBottom, 45.0),
               std::invalid_argument);
}

// A gradient: each raster row the colour at its centre, the SVG's stops the same colours from the
// bottom up, over the same pixels.
TEST(CanvasSvg, AGradientRunsFromTheBottomUpInBoth) {
  REQUIRE_PYTHON();
  Canvas c(ImageSize{4.0, 3.0, 100.0});
  const std::vector<Color> stops = {{0, 0, 0}, {200, 0, 100}, {255, 255, 255}};
  const cv::Rect bar(50, 20, 10, 200);
  c.FillGradient(bar, stops);
  const auto bgr = [](Color k) { return cv::Vec3b(k.b, k.g, k.r); };
  EXPECT_EQ(c.image().at<cv::Vec3b>(219, 55), bgr(Interpolate(stops, 0.5 / 200)));
  EXPECT_EQ(c.image().at<cv::Vec3b>(120, 55), bgr(Interpolate(stops, 99.5 / 200)));
  EXPECT_EQ(c.image().at<cv::Vec3b>(20, 55), bgr(Interpolate(stops, 199.5 / 200)));
  EXPECT_EQ(Interpolate(stops, 0.5), stops[1]);
  EXPECT_EQ(Interpolate(stops, 0.25), (Color{100, 0, 50}));
  EXPECT_EQ(c.image().at<cv::Vec3b>(19, 55), cv::Vec3b(255, 255, 255));
  EXPECT_EQ(c.image().at<cv::Vec3b>(220, 55), cv::Vec3b(255, 255, 255));
  const SvgDocument doc = Parse(c, "gradient");
  const SvgElement gradient = doc.All("linearGradient").at(0);
  EXPECT_EQ(gradient.attrs.at("y1"), "1");  // from the bottom
  EXPECT_EQ(gradient.attrs.at("y2"), "0");
  const std::vector<SvgElement> stop = doc.All("stop");
  ASSERT_EQ(stop.size(), 3u);
  EXPECT_EQ(stop[0].attrs.at("stop-color"), "#000000");
  EXPECT_EQ(stop[1].attrs.at("stop-color"), "#c80064");
  EXPECT_EQ(Number(stop[1], "offset"), 0.5);
  const SvgElement rect = Drawn(doc, "rect").at(0);
  EXPECT_EQ(rect.attrs.at("fill"), "url(#" + gradient.attrs.at("id") + ")");
  EXPECT_EQ(Number(rect, "y") + 0.5, 20);
  EXPECT_EQ(Number(rect, "height"), 200);
  EXPECT_THROW(c.FillGradient(bar, {kBlack}), std::invalid_argument);
}

TEST(CanvasSvg, ClipsKeepDrawingInsideInBoth) {
  REQUIRE_PYTHON();
  Canvas c(ImageSize{4.0, 3.0, 100.0});
  const cv::Rect inside(100, 100, 100, 80);
  c.BeginClip(inside);
  c.Line({0, 140}, {400, 140}, kBlack, 200.0);  // covers the whole image but for the clip
  c.EndClip();
  c.Line({0, 290}, {50, 290}, kBlack, 1.0);  // after the clip: not clipped
  EXPECT_THROW(c.EndClip(), std::logic_error);
  EXPECT_EQ(InkBox(c.image()(cv::Rect(0, 0, 400, 280))), inside);
  const SvgDocument doc = Parse(c, "clip");
  const std::vector<SvgElement> paths = doc.All("clipPath");
  ASSERT_EQ(paths.size(), 1u);
  const std::string id = paths[0].attrs.at("id");
  const std::vector<SvgElement> lines = Drawn(doc, "line");
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0].clip, "url(#" + id + ")");
  EXPECT_EQ(lines[1].clip, "");
  // The clip's rect is the pixels, in OpenCV's coordinates (half a pixel before the centres).
  const std::vector<SvgElement> rects = Drawn(doc, "rect");
  ASSERT_EQ(rects.size(), 1u);
  EXPECT_EQ(Number(rects[0], "x"), 99.5);
  EXPECT_EQ(Number(rects[0], "width"), 100);
}

TEST(CanvasSvg, WriteSvgNamesAFileItCannotWrite) {
  const Canvas c(ImageSize{2.0, 2.0, 50.0});
  try {
    c.WriteSvg("/proc/no-such-dir/x.svg");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/proc/no-such-dir/x.svg"), std::string::npos);
  }
  const std::string path = (std::filesystem::path(Dir()) / "written.svg").string();
  c.WriteSvg(path);
  EXPECT_EQ(testing::ReadWholeFile(path), c.Svg());
}

// A heat map: one rect per cell in the cell's colour, missing cells hatched, the colour bar a rect
// per pixel row; nothing of it only in the PNG.
TEST(PlotSvg, HeatMapCellsAreRectsOfTheirColour) {
  REQUIRE_PYTHON();
  HeatMap map;
  map.title = "cells";
  map.z_label = "z";
  for (int i = 0; i < 30; ++i) map.xs.push_back(i);
  for (int i = 0; i < 8; ++i) map.ys.push_back(i);
  for (int i = 0; i < 240; ++i) map.z.push_back(i == 17 ? std::nan("") : i);
  const ImageSize size{8.0, 5.0, 150.0};
  const Canvas c = RenderHeatMap(map, size);
  const PlotFrame f = LayoutHeatMap(map, size);
  const SvgDocument doc = Parse(c, "heat");
  int crisp = 0;
  std::map<std::string, int> fills;
  for (const SvgElement& r : Drawn(doc, "rect")) {
    if (r.attrs.count("shape-rendering") == 0) continue;
    ++crisp;
    ++fills[r.attrs.at("fill")];
  }
  EXPECT_EQ(crisp, 240);  // 239 cells and the hatched cell's fill
  EXPECT_EQ(Drawn(doc, "path").size(), 1u);
  // The colour bar: one rect of viridis's stops, where the raster has it.
  const std::vector<SvgElement> gradients = doc.All("linearGradient");
  ASSERT_EQ(gradients.size(), 1u);
  EXPECT_EQ(doc.All("stop").size(), ViridisStops().size());
  int bars = 0;
  for (const SvgElement& r : Drawn(doc, "rect")) {
    if (r.attrs.at("fill") != "url(#" + gradients[0].attrs.at("id") + ")") continue;
    ++bars;
    EXPECT_NEAR(Number(r, "x") + 0.5, f.color_bar.x, 1);
    EXPECT_NEAR(Number(r, "height"), f.color_bar.height, 1);
  }
  EXPECT_EQ(bars, 1);
  // The cell of z = 100: in the raster and in the SVG in the same colour.
  const Color hundred = Viridis(100.0 / 239.0);
  const Vec2 at = f.ToPixel(map.xs[100 % 30], map.ys[100 / 30]);  // z = iy * 30 + ix
  const cv::Vec3b pixel =
      c.image().at<cv::Vec3b>(static_cast<int>(at.y()), static_cast<int>(at.x()));
  EXPECT_EQ(pixel, cv::Vec3b(hundred.b, hundred.g, hundred.r));
  char hex[8];
  std::snprintf(hex, sizeof hex, "#%02x%02x%02x", hundred.r, hundred.g, hundred.b);
  EXPECT_GE(fills[hex], 1) << hex;
  EXPECT_LT(c.Svg().size(), 60'000u) << "a few hundred cells make a small file";
}

// A line plot's series are drawn inside the plot area's clip, in the SVG as in the PNG.
TEST(PlotSvg, LinePlotSeriesAreClippedToTheArea) {
  REQUIRE_PYTHON();
  LinePlot plot;
  plot.title = "clip";
  plot.y.max = 5.0;  // the series runs out of the top
  Series s;
  s.label = "up";
  for (int i = 0; i <= 10; ++i) {
    s.x.push_back(i);
    s.y.push_back(i);
  }
  plot.series.push_back(s);
  const Canvas c = RenderLinePlot(plot, ImageSize{6.0, 4.0, 100.0});
  const SvgDocument doc = Parse(c, "lines");
  ASSERT_EQ(doc.All("clipPath").size(), 1u);
  int clipped = 0;
  for (const SvgElement& e : doc.elements) clipped += !e.clip.empty() && e.tag != "g";
  EXPECT_GT(clipped, 1);  // the line and its markers
  // The legend and the axes are outside the clip.
  for (const SvgElement& t : doc.All("text")) EXPECT_EQ(t.clip, "") << t.text;
}

TEST(TrajectorySvg, EveryFigureKindIsWellFormed) {
  REQUIRE_PYTHON();
  TrajectoryView v;
  v.title = "a <motion> & more";
  v.motion.robots.resize(2);
  for (int i = 0; i <= 100; ++i) {
    v.motion.t.push_back(i);
    v.motion.robots[0].emplace_back(i, 100);
    v.motion.robots[1].emplace_back(i, 0);
  }
  v.goals = {v.motion.robots[0].back(), v.motion.robots[1].back()};
  v.robot_radii = {10, 10};
  for (const Canvas& c : {RenderTrajectory(v, ImageSize{6.0, 4.0, 100.0}),
                          RenderTrajectoryFrame(v, 50, ImageSize{6.0, 4.0, 100.0}),
                          RenderMessage("t & u", "no data: <none>", ImageSize{6.0, 4.0, 100.0})}) {
    const SvgDocument doc = Parse(c, "trajectory");
    EXPECT_GT(doc.elements.size(), 5u);
  }
  const SvgDocument doc = Parse(RenderTrajectory(v, ImageSize{6.0, 4.0, 100.0}), "paths");
  // Both robots' paths, each a polyline of every state, in its colour.
  int paths = 0;
  for (const SvgElement& p : Drawn(doc, "polyline")) {
    const std::string& points = p.attrs.at("points");
    if (std::count(points.begin(), points.end(), ',') == 101) ++paths;
  }
  EXPECT_EQ(paths, 2);
}

// The strongest check: a browser (headless chromium) draws the SVG of a real figure, and the
// picture matches the PNG: the same inked box to a few pixels, and few pixels far apart (text is
// a different font; everything else is the same geometry).
TEST(PlotSvg, ABrowserDrawsTheSvgLikeThePng) {
  if (testing::RunProgram("/bin/sh", {"-c", "command -v chromium"}).exit_code != 0) {
    GTEST_SKIP() << "chromium is not installed (scripts/deps installs it)";
  }
  HeatMap map;
  map.title = "N / T* over (L, alpha)";
  map.x.label = "alpha (deg)";
  map.y.label = "L";
  map.z_label = "ratio";
  for (int i = 1; i <= 30; ++i) map.xs.push_back(i * 3);
  for (int i = 1; i <= 6; ++i) map.ys.push_back(i * 200);
  for (int i = 0; i < 180; ++i) map.z.push_back(i % 37 == 5 ? std::nan("") : 1.0 + i / 180.0);
  LinePlot plot;
  plot.title = "Steps N against alpha";
  plot.x.label = "alpha (deg)";
  plot.y.label = "N";
  for (int k = 0; k < 3; ++k) {
    Series s;
    s.label = "c = " + std::to_string(k);
    s.dashed = k == 2;
    for (int i = 1; i <= 90; ++i) {
      s.x.push_back(i);
      s.y.push_back(200 + 100.0 * k + 50 * std::sin(i / 10.0));
    }
    plot.series.push_back(s);
  }
  const ImageSize size{6.0, 4.0, 100.0};
  const int w = size.width_px(), h = size.height_px();
  const std::string dir = Dir();
  const std::vector<Canvas> figures = {RenderHeatMap(map, size), RenderLinePlot(plot, size)};
  // One page with the SVGs side by side at their pixel size (their own size is in inches, which a
  // browser takes at 96 px), one browser run for the screenshot of both.
  std::string page = "<!DOCTYPE html><html><body style=\"margin:0;overflow:hidden\">";
  for (size_t i = 0; i < figures.size(); ++i) {
    const std::string name = "browser" + std::to_string(i) + ".svg";
    figures[i].WriteSvg((std::filesystem::path(dir) / name).string());
    page += "<img src=\"" + name +
            "\" style=\"position:absolute;top:0;left:" + std::to_string(static_cast<int>(i) * w) +
            "px;width:" + std::to_string(w) + "px;height:" + std::to_string(h) + "px\">";
  }
  const std::string html = testing::WriteTextFile(dir, "browser.html", page + "</body></html>");
  const std::string shot = (std::filesystem::path(dir) / "browser.png").string();
  const testing::CliResult r = testing::RunProgram(
      "/bin/sh", {"-c",
                  "timeout 60 chromium --headless --no-sandbox --disable-gpu "
                  "--hide-scrollbars --force-device-scale-factor=1 --screenshot=" +
                      testing::ShellQuote(shot) + " --window-size=" +
                      std::to_string(w * static_cast<int>(figures.size())) + "," +
                      std::to_string(h) + " " + testing::ShellQuote("file://" + html) + " 2>&1"});
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const cv::Mat screenshot = cv::imread(shot);
  ASSERT_FALSE(screenshot.empty()) << r.out;
  ASSERT_EQ(screenshot.cols, w * static_cast<int>(figures.size())) << r.out;
  ASSERT_EQ(screenshot.rows, h) << r.out;
  for (size_t i = 0; i < figures.size(); ++i) {
    const cv::Mat& png = figures[i].image();
    const cv::Mat browser = screenshot(cv::Rect(static_cast<int>(i) * w, 0, w, h));
    const cv::Rect a = InkBox(png, 30), b = InkBox(browser, 30);
    EXPECT_NEAR(a.x, b.x, 3) << i;
    EXPECT_NEAR(a.y, b.y, 3) << i;
    EXPECT_NEAR(a.x + a.width, b.x + b.width, 3) << i;
    EXPECT_NEAR(a.y + a.height, b.y + b.height, 3) << i;
    int far = 0;
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const cv::Vec3b p = png.at<cv::Vec3b>(y, x), q = browser.at<cv::Vec3b>(y, x);
        const int d = std::abs(p[0] - q[0]) + std::abs(p[1] - q[1]) + std::abs(p[2] - q[2]);
        far += d > 3 * 80;
      }
    }
    EXPECT_LT(far, 0.02 * w * h) << i << ": " << far << " of " << w * h << " pixels differ";
  }
}

}  // namespace
}  // namespace ladder::reports
