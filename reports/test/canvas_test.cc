// The drawing basics: sizes from inches and DPI, text where it is asked for, clipping to the
// image, dashes, markers, and the DPI written into the PNG.
#include "canvas.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <set>

namespace ladder::reports {
namespace {

// Pixels of `image` inside `r` that are not white (with `dark`: darker than mid-grey).
int Inked(const cv::Mat& image, cv::Rect r, bool dark = false) {
  r &= cv::Rect(0, 0, image.cols, image.rows);
  int n = 0;
  for (int y = r.y; y < r.y + r.height; ++y) {
    for (int x = r.x; x < r.x + r.width; ++x) {
      const cv::Vec3b& p = image.at<cv::Vec3b>(y, x);
      if (dark ? p[0] + p[1] + p[2] < 3 * 128 : p != cv::Vec3b(255, 255, 255)) ++n;
    }
  }
  return n;
}

TEST(Canvas, SizeComesFromInchesAndDpi) {
  const Canvas c(ImageSize{8.0, 5.0, 150.0});
  EXPECT_EQ(c.image().cols, 1200);
  EXPECT_EQ(c.image().rows, 750);
  EXPECT_EQ(Inked(c.image(), cv::Rect(0, 0, 1200, 750)), 0);
  EXPECT_THROW(Canvas(ImageSize{0.01, 5.0, 100.0}), std::invalid_argument);
}

TEST(Canvas, TextIsDrawnWhereAnchoredAndScalesWithDpi) {
  for (double dpi : {100.0, 200.0}) {
    Canvas c(ImageSize{4.0, 2.0, dpi});
    const cv::Size2d s = c.TextSize("Steps N", 12.0);
    c.Text("Steps N", {c.image().cols / 2.0, c.image().rows / 2.0}, 12.0, kBlack, Align::kCenter,
           VAlign::kMiddle);
    const cv::Rect box(static_cast<int>(c.image().cols / 2.0 - s.width / 2 - 4),
                       static_cast<int>(c.image().rows / 2.0 - s.height / 2 - 4),
                       static_cast<int>(s.width + 8), static_cast<int>(s.height + 8));
    const int all = Inked(c.image(), cv::Rect(0, 0, c.image().cols, c.image().rows));
    EXPECT_GT(all, 0);
    EXPECT_EQ(Inked(c.image(), box), all) << "text outside its box at " << dpi << " dpi";
    // 12 pt is a sixth of an inch: its cap height in pixels follows the DPI.
    EXPECT_NEAR(s.height, dpi / 6.0, dpi / 6.0 * 0.6);
  }
}

TEST(Canvas, VerticalTextIsTallerThanWide) {
  Canvas c(ImageSize{3.0, 3.0, 100.0});
  c.Text("a long axis label", {150, 150}, 10.0, kBlack, Align::kCenter, VAlign::kMiddle, 90.0);
  int min_x = 1000, max_x = -1, min_y = 1000, max_y = -1;
  for (int y = 0; y < 300; ++y) {
    for (int x = 0; x < 300; ++x) {
      if (c.image().at<cv::Vec3b>(y, x) != cv::Vec3b(255, 255, 255)) {
        min_x = std::min(min_x, x), max_x = std::max(max_x, x);
        min_y = std::min(min_y, y), max_y = std::max(max_y, y);
      }
    }
  }
  EXPECT_GT(max_y - min_y, 3 * (max_x - min_x));
  EXPECT_THROW(c.Text("x", {10, 10}, 10.0, kBlack, Align::kLeft, VAlign::kTop, 45.0),
               std::invalid_argument);
}

TEST(Canvas, DrawingOutsideTheImageIsClipped) {
  Canvas c(ImageSize{2.0, 2.0, 100.0});
  c.Line({-500, -500}, {1000, 1000}, PaletteColor(0), 2.0);
  c.Text("far away", {5000, 5000}, 12.0, kBlack);
  EXPECT_GT(Inked(c.image(), cv::Rect(0, 0, 200, 200)), 100);
}

TEST(Canvas, DashedLinesLeaveGaps) {
  Canvas solid(ImageSize{4.0, 1.0, 100.0}), dashed(ImageSize{4.0, 1.0, 100.0});
  solid.Line({10, 50}, {390, 50}, kBlack, 2.0);
  dashed.Line({10, 50}, {390, 50}, kBlack, 2.0, true);
  const cv::Rect row(0, 40, 400, 20);
  // Dashes of 6 pt and gaps of 4 pt: about 60 % of the solid line's ink (anti-aliased caps add
  // a little), counted where the ink is dark.
  EXPECT_LT(Inked(dashed.image(), row, true), 0.8 * Inked(solid.image(), row, true));
  EXPECT_GT(Inked(dashed.image(), row, true), 0.4 * Inked(solid.image(), row, true));
}

TEST(Canvas, PaletteColoursAndMarkersAreDistinct) {
  std::set<std::tuple<int, int, int>> colours;
  for (size_t i = 0; i < Palette().size(); ++i) {
    const Color c = PaletteColor(i);
    colours.insert({c.r, c.g, c.b});
    EXPECT_NE(c, kWhite);
  }
  EXPECT_EQ(colours.size(), Palette().size());
  EXPECT_EQ(PaletteColor(Palette().size()), PaletteColor(0));
  for (int m = 0; m < 5; ++m) {
    Canvas c(ImageSize{1.0, 1.0, 100.0});
    c.DrawMarker({50, 50}, PaletteMarker(m), kBlack, 10.0);
    EXPECT_GT(Inked(c.image(), cv::Rect(40, 40, 21, 21)), 10) << m;
    EXPECT_EQ(Inked(c.image(), cv::Rect(0, 0, 35, 100)), 0) << m;
  }
}

TEST(Canvas, PngRecordsTheDpiAndDecodesToTheSameImage) {
  Canvas c(ImageSize{2.0, 1.0, 300.0});
  c.Line({0, 0}, {600, 300}, PaletteColor(1), 3.0);
  const std::vector<unsigned char> png = EncodePng(c.image(), 300.0);
  EXPECT_NEAR(PngDpi(png), 300.0, 0.01);
  const cv::Mat back = cv::imdecode(png, cv::IMREAD_COLOR);
  ASSERT_EQ(back.size(), c.image().size());
  EXPECT_EQ(cv::norm(back, c.image(), cv::NORM_INF), 0.0);
  std::vector<unsigned char> plain;
  cv::imencode(".png", c.image(), plain);
  EXPECT_EQ(PngDpi(plain), 0.0);
}

}  // namespace
}  // namespace ladder::reports
