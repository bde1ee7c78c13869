// The plotting layer on real rendered images: sizes, series where the frame says, clipping to the
// plot area, the legend away from the data, log axes, gaps at NaN, nothing clipped at the image
// border, heat map colours, viridis, and the missing-data figure.
#include "plot.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

namespace ladder::reports {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Largest per-channel difference between a pixel (BGR) and a colour.
int Distance(const cv::Vec3b& bgr, Color c) {
  return std::max({std::abs(bgr[0] - c.b), std::abs(bgr[1] - c.g), std::abs(bgr[2] - c.r)});
}

bool InRect(const cv::Rect2d& r, double x, double y) {
  return x >= r.x && x < r.x + r.width && y >= r.y && y < r.y + r.height;
}

// Whether a pixel within `radius` of `at` is within `tolerance` of `color`.
bool ColorNear(const cv::Mat& image, const Vec2& at, int radius, Color color, int tolerance = 40) {
  const int cx = static_cast<int>(std::lround(at.x())), cy = static_cast<int>(std::lround(at.y()));
  for (int y = cy - radius; y <= cy + radius; ++y) {
    for (int x = cx - radius; x <= cx + radius; ++x) {
      if (x < 0 || y < 0 || x >= image.cols || y >= image.rows) continue;
      if (Distance(image.at<cv::Vec3b>(y, x), color) <= tolerance) return true;
    }
  }
  return false;
}

// Pixels close to `color` inside `inside` (or outside it when `outside`), not in `skip`.
int CountColor(const cv::Mat& image, Color color, const cv::Rect2d& inside, bool outside,
               const cv::Rect2d& skip = {}, int tolerance = 60) {
  int n = 0;
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) {
      if (InRect(inside, x, y) == outside) continue;
      if (skip.area() > 0 && InRect(skip, x, y)) continue;
      if (Distance(image.at<cv::Vec3b>(y, x), color) <= tolerance) ++n;
    }
  }
  return n;
}

int NonWhite(const cv::Mat& image, cv::Rect r) {
  r &= cv::Rect(0, 0, image.cols, image.rows);
  int n = 0;
  for (int y = r.y; y < r.y + r.height; ++y) {
    for (int x = r.x; x < r.x + r.width; ++x) {
      if (image.at<cv::Vec3b>(y, x) != cv::Vec3b(255, 255, 255)) ++n;
    }
  }
  return n;
}

cv::Rect ToInt(const cv::Rect2d& r) {
  return cv::Rect(static_cast<int>(std::floor(r.x)), static_cast<int>(std::floor(r.y)),
                  static_cast<int>(std::ceil(r.width)), static_cast<int>(std::ceil(r.height)));
}

// Non-white pixels in the outer `ring` pixels of the image.
// The rectangle with corners a and b, in either order.
cv::Rect2d Between(const Vec2& a, const Vec2& b) {
  const double x = std::min(a.x(), b.x()), y = std::min(a.y(), b.y());
  return cv::Rect2d(x, y, std::max(a.x(), b.x()) - x, std::max(a.y(), b.y()) - y);
}

// The pixel a point falls in.
cv::Vec3b At(const cv::Mat& image, const Vec2& p) {
  return image.at<cv::Vec3b>(static_cast<int>(p.y()), static_cast<int>(p.x()));
}

int InkAtBorder(const cv::Mat& image, int ring) {
  return NonWhite(image, cv::Rect(0, 0, image.cols, image.rows)) -
         NonWhite(image, cv::Rect(ring, ring, image.cols - 2 * ring, image.rows - 2 * ring));
}

const std::vector<ImageSize> kSizes = {{6.0, 4.0, 100.0}, {8.0, 5.0, 150.0}, {10.0, 6.0, 300.0}};

Series Quadratic() {
  Series s;
  s.label = "quadratic";
  for (int i = 0; i <= 10; ++i) {
    s.x.push_back(i);
    s.y.push_back(i * i / 10.0);
  }
  return s;
}

TEST(Plot, ImageSizeFollowsImageSize) {
  LinePlot plot;
  plot.title = "Size";
  plot.series.push_back(Quadratic());
  HeatMap map;
  map.xs = {1, 2};
  map.ys = {1, 2};
  map.z = {1, 2, 3, 4};
  for (const ImageSize& size : kSizes) {
    for (const Canvas& c : {RenderLinePlot(plot, size), RenderHeatMap(map, size),
                            RenderMessage("t", "no data", size)}) {
      EXPECT_EQ(c.image().cols, size.width_px());
      EXPECT_EQ(c.image().rows, size.height_px());
    }
    const PlotFrame f = LayoutLinePlot(plot, size);
    EXPECT_GT(f.area.x, 0);
    EXPECT_GT(f.area.y, 0);
    EXPECT_LT(f.area.x + f.area.width, size.width_px());
    EXPECT_LT(f.area.y + f.area.height, size.height_px());
    // The plot area takes most of the image.
    EXPECT_GT(f.area.area(), 0.5 * size.width_px() * size.height_px());
  }
}

TEST(LinePlot, SeriesIsDrawnWhereToPixelSays) {
  LinePlot plot;
  plot.x.label = "x";
  plot.y.label = "y";
  Series s = Quadratic();
  s.markers = false;
  s.label = "";
  plot.series.push_back(s);
  for (const ImageSize& size : kSizes) {
    const Canvas c = RenderLinePlot(plot, size);
    const PlotFrame f = LayoutLinePlot(plot, size);
    for (size_t i = 0; i + 1 < s.x.size(); ++i) {
      for (double t : {0.0, 0.3, 0.7}) {
        const double x = s.x[i] + t * (s.x[i + 1] - s.x[i]);
        const double y = s.y[i] + t * (s.y[i + 1] - s.y[i]);
        const Vec2 p = f.ToPixel(x, y);
        EXPECT_TRUE(InRect(f.area, p.x(), p.y())) << x << ", " << y;
        EXPECT_TRUE(ColorNear(c.image(), p, 2, PaletteColor(0)))
            << "no series pixel at " << x << ", " << y << " (" << size.dpi << " dpi)";
      }
    }
    // And not far from the line: the point (0, 10) is empty.
    EXPECT_FALSE(ColorNear(c.image(), f.ToPixel(0.5, 9.0), 3, PaletteColor(0)));
  }
}

TEST(LinePlot, AutoRangeHoldsTheDataWithAMargin) {
  LinePlot plot;
  plot.series.push_back(Quadratic());
  const PlotFrame f = LayoutLinePlot(plot, kSizes[0]);
  EXPECT_LT(f.x_min, 0.0);
  EXPECT_GT(f.x_min, -1.0);
  EXPECT_GT(f.x_max, 10.0);
  EXPECT_LT(f.x_max, 11.0);
  EXPECT_LT(f.y_min, 0.0);
  EXPECT_GT(f.y_max, 10.0);
  plot.x.min = 2.0;
  plot.x.max = 5.0;
  const PlotFrame g = LayoutLinePlot(plot, kSizes[0]);
  EXPECT_EQ(g.x_min, 2.0);
  EXPECT_EQ(g.x_max, 5.0);
}

TEST(LinePlot, NothingOfASeriesOutsideTheFrame) {
  LinePlot plot;
  plot.x = {"x", false, 0.0, 10.0};
  plot.y = {"y", false, 0.0, 10.0};
  Series s;
  s.label = "wild";
  s.line_width_pt = 4.0;
  s.x = {5, 50, 5, -100, 8, 9, 2, 2, 10, 0};
  s.y = {5, -40, 8, 200, 1e6, -1e7, 3, 1e12, 10, 0};
  plot.series.push_back(s);
  for (const ImageSize& size : kSizes) {
    const Canvas c = RenderLinePlot(plot, size);
    const PlotFrame f = LayoutLinePlot(plot, size);
    const cv::Rect2d legend(f.legend.x - 1, f.legend.y - 1, f.legend.width + 2,
                            f.legend.height + 2);
    EXPECT_EQ(CountColor(c.image(), PaletteColor(0), f.area, true, legend), 0)
        << size.dpi << " dpi";
    EXPECT_GT(CountColor(c.image(), PaletteColor(0), f.area, false, legend), 100);
    // The line towards the far point runs up to the frame.
    const Vec2 from = f.ToPixel(5, 5), to = f.ToPixel(50, -40);
    Vec2 edge = from;
    while (InRect(f.area, edge.x() + (to.x() - from.x()) * 1e-3,
                  edge.y() + (to.y() - from.y()) * 1e-3)) {
      edge += (to - from) * 1e-3;
    }
    EXPECT_TRUE(ColorNear(c.image(), edge - (to - from) * 2e-3, 3, PaletteColor(0)));
    // A point a trillion units up: the line still runs straight up to the frame.
    EXPECT_TRUE(ColorNear(c.image(), f.ToPixel(2.0, 9.8), 2, PaletteColor(0)));
    EXPECT_TRUE(ColorNear(c.image(), f.ToPixel(2.0, 6.0), 2, PaletteColor(0)));
  }
}

TEST(LinePlot, LegendShowsTheSeriesAwayFromTheData) {
  LinePlot plot;
  plot.x = {"x", false, 0.0, 10.0};
  plot.y = {"y", false, 0.0, 10.0};
  Series s;
  s.label = "upper right cluster";
  for (int i = 0; i < 20; ++i) {
    s.x.push_back(7.0 + 3.0 * i / 19.0);
    s.y.push_back(7.0 + 3.0 * ((i * 7) % 19) / 19.0);
  }
  plot.series.push_back(s);
  Series t;
  t.label = "second";
  t.x = {8.0, 9.5};
  t.y = {9.5, 8.0};
  plot.series.push_back(t);
  for (const ImageSize& size : kSizes) {
    const Canvas c = RenderLinePlot(plot, size);
    const PlotFrame f = LayoutLinePlot(plot, size);
    ASSERT_GT(f.legend.area(), 0);
    EXPECT_TRUE((f.legend & cv::Rect2d(0, 0, c.image().cols, c.image().rows)) == f.legend);
    EXPECT_TRUE((f.legend & f.area) == f.legend) << "kBest puts the legend inside";
    EXPECT_GT(NonWhite(c.image(), ToInt(f.legend)), 0);
    EXPECT_GT(CountColor(c.image(), PaletteColor(0), f.legend, false, {}, 30), 0);
    EXPECT_GT(CountColor(c.image(), PaletteColor(1), f.legend, false, {}, 30), 0);
    // Not over the data in the upper right.
    const Vec2 centre(f.legend.x + f.legend.width / 2, f.legend.y + f.legend.height / 2);
    const Vec2 middle = f.ToPixel(5.0, 5.0);
    EXPECT_FALSE(centre.x() > middle.x() && centre.y() < middle.y());
    EXPECT_EQ((f.legend & Between(f.ToPixel(7, 10), f.ToPixel(10, 7))).area(), 0);
  }
  plot.legend = LegendPlace::kUpperRight;
  const PlotFrame ur = LayoutLinePlot(plot, kSizes[0]);
  EXPECT_GT(ur.legend.x, ur.ToPixel(5, 5).x());
  EXPECT_LT(ur.legend.y, ur.ToPixel(5, 5).y());
  plot.legend = LegendPlace::kOutsideRight;
  const PlotFrame out = LayoutLinePlot(plot, kSizes[0]);
  EXPECT_GE(out.legend.x, out.area.x + out.area.width);
  EXPECT_LE(out.legend.x + out.legend.width, kSizes[0].width_px());
  // No labelled series, no legend.
  plot.series[0].label = plot.series[1].label = "";
  EXPECT_EQ(LayoutLinePlot(plot, kSizes[0]).legend.area(), 0);
}

TEST(LinePlot, LogAxisIsEvenInDecades) {
  LinePlot plot;
  plot.x.log = true;
  plot.y.log = true;
  Series s;
  s.x = {1, 10, 100, 1000};
  s.y = {0.001, 0.1, 10, 1000};
  plot.series.push_back(s);
  const PlotFrame f = LayoutLinePlot(plot, kSizes[1]);
  EXPECT_TRUE(f.x_log);
  EXPECT_NEAR(f.ToPixel(10, 1).x(), (f.ToPixel(1, 1).x() + f.ToPixel(100, 1).x()) / 2, 1.0);
  EXPECT_NEAR(f.ToPixel(1, 0.1).y(), (f.ToPixel(1, 0.01).y() + f.ToPixel(1, 1).y()) / 2, 1.0);
  EXPECT_GT(f.ToPixel(100, 1).x() - f.ToPixel(10, 1).x(), 50);
  EXPECT_TRUE(std::isnan(f.ToPixel(0, 1).x()));
  // Non-positive values are skipped without a crash, and the line is drawn.
  s.x = {-1, 0, 1, 10, 100};
  s.y = {1, 2, 0, 5, 50};
  plot.series = {s};
  const Canvas c = RenderLinePlot(plot, kSizes[0]);
  const PlotFrame g = LayoutLinePlot(plot, kSizes[0]);
  EXPECT_GT(g.x_min, 0);
  EXPECT_GT(g.y_min, 0);
  EXPECT_TRUE(
      ColorNear(c.image(), g.ToPixel(std::sqrt(1000.0), std::sqrt(250.0)), 2, PaletteColor(0)));
  // All values non-positive: still a figure.
  s.x = {-1, 0};
  s.y = {0, -2};
  plot.series = {s};
  EXPECT_NO_THROW(RenderLinePlot(plot, kSizes[0]));
}

TEST(LinePlot, LogTicksAtDecadesWithMinorTicks) {
  const std::vector<Tick> ticks = AxisTicks(1.0, 1000.0, true);
  std::vector<std::string> labels;
  int minors = 0;
  for (const Tick& t : ticks) {
    if (t.major) {
      labels.push_back(t.label);
    } else {
      ++minors;
    }
  }
  EXPECT_EQ(labels, (std::vector<std::string>{"1", "10", "100", "1000"}));
  EXPECT_EQ(minors, 24);
  labels.clear();
  for (const Tick& t : AxisTicks(1e-4, 0.2, true)) {
    if (t.major) labels.push_back(t.label);
  }
  EXPECT_EQ(labels, (std::vector<std::string>{"1e-4", "1e-3", "0.01", "0.1"}));
  // Less than a decade still has labelled ticks.
  EXPECT_GE(AxisTicks(2.0, 8.0, true).size(), 2u);
}

TEST(LinePlot, LinearTicksAreNice) {
  for (auto [lo, hi] : std::vector<std::pair<double, double>>{
           {0, 1}, {-3, 7}, {0, 123456}, {0.001, 0.0042}, {-1e7, 2e7}, {99.5, 100.5}}) {
    const std::vector<Tick> ticks = AxisTicks(lo, hi, false);
    ASSERT_GE(ticks.size(), 4u) << lo << ".." << hi;
    EXPECT_LE(ticks.size(), 8u) << lo << ".." << hi;
    const double step = ticks[1].value - ticks[0].value;
    const double mantissa = step / std::pow(10.0, std::floor(std::log10(step) + 1e-9));
    EXPECT_TRUE(std::abs(mantissa - 1) < 1e-6 || std::abs(mantissa - 2) < 1e-6 ||
                std::abs(mantissa - 5) < 1e-6)
        << step;
    for (const Tick& t : ticks) {
      EXPECT_GE(t.value, lo - 1e-9);
      EXPECT_LE(t.value, hi + 1e-9);
      EXPECT_FALSE(t.label.empty());
      if (t.label.find('.') != std::string::npos && t.label.find('e') == std::string::npos) {
        EXPECT_NE(t.label.back(), '0') << t.label;
      }
    }
  }
  EXPECT_EQ(FormatTickLabel(0.5), "0.5");
  EXPECT_EQ(FormatTickLabel(2.0), "2");
  EXPECT_EQ(FormatTickLabel(0.1 + 0.2), "0.3");
  EXPECT_EQ(FormatTickLabel(120000.0), "120000");
  EXPECT_EQ(FormatTickLabel(-0.0), "0");
  EXPECT_EQ(FormatTickLabel(0.001, true), "1e-3");
  EXPECT_EQ(FormatTickLabel(1.5e6, true), "1.5e6");
}

TEST(LinePlot, NanBreaksTheLine) {
  LinePlot plot;
  Series s;
  s.markers = false;
  for (int i = 0; i <= 10; ++i) {
    s.x.push_back(i);
    s.y.push_back(i);
  }
  plot.series.push_back(s);
  const PlotFrame f = LayoutLinePlot(plot, kSizes[0]);
  const Canvas whole = RenderLinePlot(plot, kSizes[0]);
  EXPECT_TRUE(ColorNear(whole.image(), f.ToPixel(5.0, 5.0), 2, PaletteColor(0)));
  plot.series[0].y[5] = kNaN;
  const Canvas gap = RenderLinePlot(plot, kSizes[0]);
  EXPECT_FALSE(ColorNear(gap.image(), f.ToPixel(5.0, 5.0), 4, PaletteColor(0)));
  EXPECT_FALSE(ColorNear(gap.image(), f.ToPixel(4.5, 4.5), 3, PaletteColor(0)));
  EXPECT_TRUE(ColorNear(gap.image(), f.ToPixel(3.5, 3.5), 2, PaletteColor(0)));
  EXPECT_TRUE(ColorNear(gap.image(), f.ToPixel(6.5, 6.5), 2, PaletteColor(0)));
  plot.series[0].y[5] = std::numeric_limits<double>::infinity();
  const Canvas inf = RenderLinePlot(plot, kSizes[0]);
  EXPECT_FALSE(ColorNear(inf.image(), f.ToPixel(5.0, 5.0), 4, PaletteColor(0)));
}

// Marker blobs of the first palette colour: the mask of its pixels, opened so thin lines vanish.
int MarkerBlobs(const cv::Mat& image, double marker_px) {
  cv::Mat mask(image.rows, image.cols, CV_8U, cv::Scalar(0));
  for (int y = 0; y < mask.rows; ++y) {
    for (int x = 0; x < mask.cols; ++x) {
      if (Distance(image.at<cv::Vec3b>(y, x), PaletteColor(0)) <= 60) mask.at<uint8_t>(y, x) = 255;
    }
  }
  const int k = std::max(3, static_cast<int>(marker_px * 0.7));
  cv::morphologyEx(mask, mask, cv::MORPH_OPEN,
                   cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(k, k)));
  cv::Mat labels;
  return cv::connectedComponents(mask, labels) - 1;
}

TEST(LinePlot, MarkersOnALineAreThinnedAScatterIsNot) {
  const ImageSize size = kSizes[1];
  LinePlot plot;
  Series s;
  s.marker = Marker::kSquare;
  for (int i = 0; i < 1000; ++i) {
    s.x.push_back(i);
    s.y.push_back(0.5);
  }
  plot.series.push_back(s);
  const int thinned = MarkerBlobs(RenderLinePlot(plot, size).image(), size.Px(kMarkerPt));
  EXPECT_GE(thinned, 20);
  EXPECT_LE(thinned, 35);
  // A scatter of 60 points spread out: all of them.
  plot.series[0].line = false;
  plot.series[0].x.resize(60);
  plot.series[0].y.resize(60);
  EXPECT_EQ(MarkerBlobs(RenderLinePlot(plot, size).image(), size.Px(kMarkerPt)), 60);
}

TEST(LinePlot, MismatchedSeriesThrow) {
  LinePlot plot;
  Series s;
  s.x = {1, 2, 3};
  s.y = {1, 2};
  plot.series.push_back(s);
  EXPECT_THROW(LayoutLinePlot(plot, kSizes[0]), std::invalid_argument);
}

TEST(LinePlot, NoTextIsClippedAtTheBorder) {
  LinePlot plot;
  plot.title = "A rather long title: tip tracking error of both robots over the whole sweep";
  plot.x = {"time since the start of the run, including the settling phase (s)", false, {}, {}};
  plot.y = {"squared tracking error integrated over the run (mm^2 s)", false, {}, {}};
  Series a;
  a.label = "alg1, L = 200 cm, with a rather long legend label";
  a.x = {-123456, 0, 50000, 123456};
  a.y = {0, 123456, 2000, 99999};
  Series b;
  b.label = "alg2";
  b.dashed = true;
  b.x = {-100000, 100000};
  b.y = {100000, 0};
  plot.series = {a, b};
  for (const ImageSize& size : kSizes) {
    for (LegendPlace place : {LegendPlace::kBest, LegendPlace::kOutsideRight}) {
      plot.legend = place;
      const Canvas c = RenderLinePlot(plot, size);
      EXPECT_EQ(InkAtBorder(c.image(), 2), 0)
          << size.width_in << "x" << size.height_in << " in at " << size.dpi << " dpi";
      EXPECT_GT(NonWhite(c.image(), cv::Rect(0, 0, c.image().cols, c.image().rows)), 1000);
    }
  }
  // Big and tiny numbers, log axes.
  plot.x.log = plot.y.log = true;
  plot.series[0].x = {1e-7, 1e-3, 1, 1e8};
  for (const ImageSize& size : kSizes) {
    EXPECT_EQ(InkAtBorder(RenderLinePlot(plot, size).image(), 2), 0);
  }
}

TEST(LinePlot, YLabelLeavesRoomForTickLabels) {
  LinePlot plot;
  plot.y.label = "Y";
  Series s;
  s.x = {0, 1};
  s.y = {0, 123456};
  plot.series = {s};
  const ImageSize size = kSizes[0];
  const Canvas c = RenderLinePlot(plot, size);
  const PlotFrame f = LayoutLinePlot(plot, size);
  // Between the y label (at the left edge) and the tick labels there is a blank column.
  const int top = static_cast<int>(f.area.y), h = static_cast<int>(f.area.height);
  int first_ink = -1, blank_after_ink = -1;
  for (int x = 0; x < static_cast<int>(f.area.x); ++x) {
    const bool ink = NonWhite(c.image(), cv::Rect(x, top, 1, h)) > 0;
    if (ink && first_ink < 0) first_ink = x;
    if (!ink && first_ink >= 0 && blank_after_ink < 0) blank_after_ink = x;
  }
  EXPECT_GE(first_ink, 0);
  EXPECT_GT(blank_after_ink, first_ink);
  EXPECT_GT(NonWhite(c.image(), cv::Rect(blank_after_ink, top,
                                         static_cast<int>(f.area.x) - blank_after_ink, h)),
            0);
}

HeatMap SampleMap() {
  HeatMap map;
  map.title = "Heat";
  map.x.label = "L (cm)";
  map.y.label = "alpha (deg)";
  map.z_label = "error";
  map.xs = {1, 2, 4, 8};
  map.ys = {0.1, 0.2, 0.3};
  map.z = {0, 1, 2, 3, 4, kNaN, 6, 7, 8, 9, 10, 11};
  return map;
}

TEST(HeatMap, CellsAreViridisOfTheirValue) {
  const HeatMap map = SampleMap();
  for (const ImageSize& size : kSizes) {
    const Canvas c = RenderHeatMap(map, size);
    const PlotFrame f = LayoutHeatMap(map, size);
    ASSERT_EQ(c.image().cols, size.width_px());
    for (size_t iy = 0; iy < map.ys.size(); ++iy) {
      for (size_t ix = 0; ix < map.xs.size(); ++ix) {
        const cv::Vec3b pixel = At(c.image(), f.ToPixel(map.xs[ix], map.ys[iy]));
        const double z = map.z[iy * map.xs.size() + ix];
        if (std::isnan(z)) {
          int nearest = 255;
          for (int k = 0; k <= 255; ++k)
            nearest = std::min(nearest, Distance(pixel, Viridis(k / 255.0)));
          EXPECT_GT(nearest, 30) << "a missing cell looks like data";
        } else {
          EXPECT_LE(Distance(pixel, Viridis(z / 11.0)), 2) << ix << ", " << iy;
        }
      }
    }
    // Uneven cells: the cell of x = 8 spans 6..10.
    EXPECT_LE(Distance(At(c.image(), f.ToPixel(9.8, 0.1)), Viridis(3 / 11.0)), 2);
    EXPECT_LE(Distance(At(c.image(), f.ToPixel(5.8, 0.1)), Viridis(2 / 11.0)), 2);
    // The colour bar: right of the cells, inside the image, dark at the bottom, yellow on top.
    const cv::Rect2d& bar = f.color_bar;
    ASSERT_GT(bar.area(), 0);
    EXPECT_GE(bar.x, f.area.x + f.area.width);
    EXPECT_LE(bar.x + bar.width, c.image().cols);
    const int bx = static_cast<int>(bar.x + bar.width / 2);
    for (double t : {0.05, 0.25, 0.5, 0.75, 0.95}) {
      const int row = static_cast<int>(bar.y + (1.0 - t) * bar.height);
      EXPECT_LE(Distance(c.image().at<cv::Vec3b>(row, bx), Viridis(t)), 4) << t;
    }
    EXPECT_EQ(InkAtBorder(c.image(), 2), 0);
    // Tick labels of the colour bar right of it.
    EXPECT_GT(NonWhite(c.image(),
                       cv::Rect(static_cast<int>(bar.x + bar.width + 2), static_cast<int>(bar.y),
                                static_cast<int>(c.image().cols - bar.x - bar.width - 2),
                                static_cast<int>(bar.height))),
              0);
  }
}

// A categorical map: each cell in its category's colour (the tie in the tie colour), a legend of
// the categories right of the cells instead of a colour bar, nothing at the border.
TEST(HeatMap, CategoricalCellsTakeTheirCategorysColourAndTheLegendShowsThem) {
  HeatMap map;
  map.xs = {1, 2, 3};
  map.ys = {10, 20};
  const std::vector<Color> colours = DistinctColors(2);
  map.categories = {{"0.5", colours[0]}, {"2", colours[1]}, {"tie", kTieColor}};
  map.z = {0, 1, 2, 2, kNaN, 7};  // 7: no such category, drawn as missing
  map.z_label = "best c";
  for (const ImageSize& size : kSizes) {
    const Canvas c = RenderHeatMap(map, size);
    const PlotFrame f = LayoutHeatMap(map, size);
    const auto at = [&](double x, double y) { return At(c.image(), f.ToPixel(x, y)); };
    EXPECT_LE(Distance(at(1, 10), colours[0]), 1);
    EXPECT_LE(Distance(at(2, 10), colours[1]), 1);
    EXPECT_LE(Distance(at(3, 10), kTieColor), 1);
    EXPECT_LE(Distance(at(1, 20), kTieColor), 1);
    for (double x : {2.0, 3.0}) {
      for (const HeatCategory& k : map.categories) {
        EXPECT_GT(Distance(at(x, 20), k.color), 30) << "a missing cell looks like a category";
      }
    }
    // The legend: a swatch of every category right of the cells, none of the viridis bar.
    const cv::Rect2d& legend = f.color_bar;
    ASSERT_GT(legend.area(), 0);
    EXPECT_GE(legend.x, f.area.x + f.area.width);
    for (const HeatCategory& k : map.categories) {
      EXPECT_GT(CountColor(c.image(), k.color, f.area, true, {}, 1), 20) << k.label;
    }
    EXPECT_EQ(CountColor(c.image(), Viridis(0.5), f.area, true, {}, 4), 0);
    EXPECT_EQ(InkAtBorder(c.image(), 2), 0);
  }
}

// A map with named axes: cell i of an axis is at i, its name labels it. Names that do not fit
// side by side read upwards, which takes room below the cells; the cells keep their colours.
TEST(HeatMap, NamedAxesLabelEveryCellAndReadUpwardsWhenCrowded) {
  const auto map_with = [](const std::vector<std::string>& x_names) {
    HeatMap map;
    map.y_names = {"first row", "second row"};
    map.ys = {0, 1};
    map.x_names = x_names;
    for (size_t i = 0; i < x_names.size(); ++i) map.xs.push_back(static_cast<double>(i));
    for (size_t k = 0; k < 2 * x_names.size(); ++k) map.z.push_back(static_cast<double>(k));
    map.x.label = "robot B";
    map.y.label = "robot A";
    return map;
  };
  const HeatMap short_names = map_with({"a", "b", "c", "d", "e", "f"});
  const HeatMap long_names = map_with({"ALG1 v=1", "ALG2 v=1", "ALG3 v=1", "pacer v=1",
                                       "ALG1 v=0.5", "ALG2 v=0.5", "ALG3 v=0.5", "pacer v=0.5"});
  for (const ImageSize& size : kSizes) {
    for (const HeatMap* map : {&short_names, &long_names}) {
      const Canvas c = RenderHeatMap(*map, size);
      const PlotFrame f = LayoutHeatMap(*map, size);
      const double top = 2.0 * static_cast<double>(map->xs.size()) - 1.0;
      for (size_t iy = 0; iy < 2; ++iy) {
        for (size_t ix = 0; ix < map->xs.size(); ++ix) {
          const double z = map->z[iy * map->xs.size() + ix];
          EXPECT_LE(Distance(At(c.image(), f.ToPixel(map->xs[ix], map->ys[iy])), Viridis(z / top)),
                    2)
              << ix << ", " << iy;
        }
      }
      EXPECT_EQ(InkAtBorder(c.image(), 2), 0);
      // Every name is drawn under its column: ink below each cell.
      const double below = f.area.y + f.area.height + 1;
      for (size_t ix = 0; ix < map->xs.size(); ++ix) {
        const Vec2 left = f.ToPixel(map->xs[ix] - 0.2, 0), right = f.ToPixel(map->xs[ix] + 0.2, 0);
        EXPECT_GT(NonWhite(c.image(), ToInt(cv::Rect2d(left.x(), below, right.x() - left.x(),
                                                       c.image().rows - below))),
                  0)
            << ix;
      }
    }
    // Upright names need more room below the cells than one line of text.
    const PlotFrame flat = LayoutHeatMap(short_names, size);
    const PlotFrame upright = LayoutHeatMap(long_names, size);
    EXPECT_LT(upright.area.y + upright.area.height, flat.area.y + flat.area.height - size.Px(10.0));
  }
  HeatMap bad = short_names;
  bad.xs[2] = 2.5;
  EXPECT_THROW(RenderHeatMap(bad, kSizes[0]), std::invalid_argument);
  bad = short_names;
  bad.x_names.pop_back();
  EXPECT_THROW(RenderHeatMap(bad, kSizes[0]), std::invalid_argument);
}

// An annotated map writes each cell's value in it: white on the dark end of viridis, black on
// the light end; without annotate, the cells are plain colour.
TEST(HeatMap, AnnotatedCellsShowTheirValueInInkThatContrasts) {
  HeatMap map;
  map.xs = {1, 2};
  map.ys = {1, 2};
  map.z = {0.5, 1.5, 2.5, 3.5};
  map.z_min = 0.0;
  map.z_max = 4.0;
  for (const ImageSize& size : kSizes) {
    for (bool annotate : {false, true}) {
      map.annotate = annotate;
      const Canvas c = RenderHeatMap(map, size);
      const PlotFrame f = LayoutHeatMap(map, size);
      for (size_t k = 0; k < 4; ++k) {
        const double x = map.xs[k % 2], y = map.ys[k / 2];
        const cv::Rect2d cell = Between(f.ToPixel(x - 0.3, y - 0.3), f.ToPixel(x + 0.3, y + 0.3));
        const Color fill = Viridis(map.z[k] / 4.0);
        const Color ink = map.z[k] / 4.0 < 0.55 ? kWhite : kBlack;
        const int inked = CountColor(c.image(), ink, cell, false, {}, 40);
        if (annotate) {
          EXPECT_GT(inked, 5) << k;
        } else {
          EXPECT_EQ(inked, 0) << k;
        }
        // The text is small beside the cell: it stays mostly its colour.
        EXPECT_GT(CountColor(c.image(), fill, cell, false, {}, 2), cell.area() / 2) << k;
      }
    }
  }
}

// Lines and categories get colours that differ from each other and from black (the reference
// line), white (the background) and the tie grey, however many there are.
TEST(Plot, DistinctColorsAreAllDifferent) {
  for (size_t n = 0; n <= 20; ++n) {
    const std::vector<Color> colours = DistinctColors(n);
    ASSERT_EQ(colours.size(), n);
    for (size_t i = 0; i < n; ++i) {
      for (Color other : {kBlack, kWhite, kTieColor, kGrid}) {
        EXPECT_GT(std::max({std::abs(colours[i].r - other.r), std::abs(colours[i].g - other.g),
                            std::abs(colours[i].b - other.b)}),
                  40)
            << n << " colours: colour " << i;
      }
      for (size_t j = 0; j < i; ++j) {
        EXPECT_GT(
            std::max({std::abs(colours[i].r - colours[j].r), std::abs(colours[i].g - colours[j].g),
                      std::abs(colours[i].b - colours[j].b)}),
            30)
            << n << " colours: " << i << " and " << j << " look alike";
      }
    }
  }
  // Up to seven lines keep the Okabe-Ito palette of every other figure.
  EXPECT_EQ(DistinctColors(7), Palette());
}

TEST(HeatMap, FixedColourRangeClamps) {
  HeatMap map = SampleMap();
  map.z_min = 2.0;
  map.z_max = 6.0;
  const Canvas c = RenderHeatMap(map, kSizes[0]);
  const PlotFrame f = LayoutHeatMap(map, kSizes[0]);
  const auto at = [&](double x, double y) { return At(c.image(), f.ToPixel(x, y)); };
  EXPECT_LE(Distance(at(1, 0.1), Viridis(0.0)), 2);  // z = 0 below the range
  EXPECT_LE(Distance(at(1, 0.2), Viridis(0.5)), 2);  // z = 4
  EXPECT_LE(Distance(at(8, 0.3), Viridis(1.0)), 2);  // z = 11 above
  const std::pair<double, double> range = HeatMapRange(map);
  EXPECT_EQ(range.first, 2.0);
  EXPECT_EQ(range.second, 6.0);
}

TEST(HeatMap, ManyCellsThinTheTickLabelsAndMismatchThrows) {
  HeatMap map;
  for (int i = 0; i < 200; ++i) map.xs.push_back(1000.0 + i * 12.5);
  for (int i = 0; i < 100; ++i) map.ys.push_back(i * 0.01);
  for (size_t i = 0; i < map.xs.size() * map.ys.size(); ++i) map.z.push_back(std::sin(i * 0.01));
  map.z_label = "z";
  const Canvas c = RenderHeatMap(map, kSizes[0]);
  EXPECT_EQ(InkAtBorder(c.image(), 2), 0);
  map.z.pop_back();
  EXPECT_THROW(RenderHeatMap(map, kSizes[0]), std::invalid_argument);
}

// CIE L* of an sRGB colour.
double Lightness(Color c) {
  const auto linear = [](uint8_t v) {
    const double u = v / 255.0;
    return u <= 0.04045 ? u / 12.92 : std::pow((u + 0.055) / 1.055, 2.4);
  };
  const double y = 0.2126 * linear(c.r) + 0.7152 * linear(c.g) + 0.0722 * linear(c.b);
  return y > 0.008856 ? 116.0 * std::cbrt(y) - 16.0 : 903.3 * y;
}

TEST(Plot, ViridisEndpointsAndRisingLightness) {
  const Color lo = Viridis(0.0), hi = Viridis(1.0);
  EXPECT_NEAR(lo.r, 68, 3);
  EXPECT_NEAR(lo.g, 1, 3);
  EXPECT_NEAR(lo.b, 84, 3);
  EXPECT_NEAR(hi.r, 253, 3);
  EXPECT_NEAR(hi.g, 231, 3);
  EXPECT_NEAR(hi.b, 37, 3);
  EXPECT_EQ(Viridis(-1.0), lo);
  EXPECT_EQ(Viridis(2.0), hi);
  double previous = -1.0;
  for (int i = 0; i <= 100; ++i) {
    const double l = Lightness(Viridis(i / 100.0));
    EXPECT_GT(l, previous) << "at t = " << i / 100.0;
    previous = l;
  }
  // Mid-scale is the teal of viridis.
  const Color mid = Viridis(0.5);
  EXPECT_GT(mid.g, mid.r);
  EXPECT_GT(mid.b, mid.r);
}

TEST(Plot, MessageFigureShowsTheMessage) {
  for (const ImageSize& size : kSizes) {
    const Canvas blank = RenderMessage("Figure 3", "", size);
    const Canvas c = RenderMessage("Figure 3", "no data: no runs of alg1 with L = 200", size);
    const int w = c.image().cols, h = c.image().rows;
    const cv::Rect centre(w / 4, h / 3, w / 2, h / 3);
    EXPECT_EQ(NonWhite(blank.image(), centre), 0);
    EXPECT_GT(NonWhite(c.image(), centre), 200);
    EXPECT_GT(NonWhite(c.image(), cv::Rect(0, 0, w, h / 10)), 0) << "title";
    EXPECT_EQ(InkAtBorder(c.image(), 2), 0);
  }
}

TEST(LinePlot, DegenerateInputsStillRender) {
  const ImageSize size = kSizes[0];
  std::vector<LinePlot> plots(6);
  plots[1].series.push_back({"empty", {}, {}});
  plots[2].series.push_back({"one point", {3.0}, {7.0}});
  plots[3].series.push_back({"all NaN", {kNaN, 1.0}, {2.0, kNaN}});
  plots[4].series.push_back({"flat", {0, 1, 2}, {5, 5, 5}});
  plots[5].x = {"x", false, 5.0, 5.0};
  plots[5].y = {"y", true, -1.0, {}};
  plots[5].series.push_back({"odd ranges", {5, 6}, {-1, 100}});
  for (const LinePlot& plot : plots) {
    const Canvas c = RenderLinePlot(plot, size);
    const PlotFrame f = LayoutLinePlot(plot, size);
    EXPECT_LT(f.x_min, f.x_max);
    EXPECT_LT(f.y_min, f.y_max);
    EXPECT_EQ(InkAtBorder(c.image(), 2), 0);
  }
  const PlotFrame one = LayoutLinePlot(plots[2], size);
  EXPECT_TRUE(InRect(one.area, one.ToPixel(3, 7).x(), one.ToPixel(3, 7).y()));
  EXPECT_TRUE(
      ColorNear(RenderLinePlot(plots[2], size).image(), one.ToPixel(3, 7), 1, PaletteColor(0)))
      << "a lone point shows as its marker";
  HeatMap empty;
  EXPECT_NO_THROW(RenderHeatMap(empty, size));
  HeatMap one_cell;
  one_cell.xs = {2};
  one_cell.ys = {3};
  one_cell.z = {kNaN};
  EXPECT_NO_THROW(RenderHeatMap(one_cell, size));
}

}  // namespace
}  // namespace ladder::reports
