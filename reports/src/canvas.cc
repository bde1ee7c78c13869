#include "canvas.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "crc32.h"

namespace ladder::reports {
namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kFontCapHeight = 22.0;  // pixels of a capital at scale 1 (cv::getTextSize)
constexpr int kShift = 4;                // sub-pixel bits for OpenCV's drawing calls
constexpr double kOne = 1 << kShift;

// The one conversion of a point to OpenCV's: a Vec2 in pixels to the fixed-point pixel (kShift
// fractional bits) that the drawing calls take.
cv::Point Fixed(const Vec2& p) {
  return cv::Point(static_cast<int>(std::lround(p.x() * kOne)),
                   static_cast<int>(std::lround(p.y() * kOne)));
}

int Thickness(const ImageSize& size, double width_pt) {
  return std::max(1, static_cast<int>(std::lround(size.Px(width_pt))));
}

double FontScale(const ImageSize& size, double points) {
  return size.Px(points) / kFontCapHeight;
}

int FontThickness(double scale) {
  return std::max(1, static_cast<int>(std::lround(scale * 1.7)));
}

void PutBigEndian(std::vector<unsigned char>& out, uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8)
    out.push_back(static_cast<unsigned char>(v >> shift));
}

uint32_t GetBigEndian(const std::vector<unsigned char>& in, size_t at) {
  return (uint32_t{in[at]} << 24) | (uint32_t{in[at + 1]} << 16) | (uint32_t{in[at + 2]} << 8) |
         uint32_t{in[at + 3]};
}

}  // namespace

const std::vector<Color>& Palette() {
  static const std::vector<Color> colors = {
      {0, 114, 178},    // blue
      {213, 94, 0},     // vermillion
      {0, 158, 115},    // bluish green
      {204, 121, 167},  // reddish purple
      {230, 159, 0},    // orange
      {86, 180, 233},   // sky blue
      {240, 228, 66},   // yellow
  };
  return colors;
}

Color PaletteColor(size_t i) {
  return Palette()[i % Palette().size()];
}

Marker PaletteMarker(size_t i) {
  static constexpr Marker kOrder[] = {Marker::kCircle, Marker::kSquare, Marker::kTriangle,
                                      Marker::kDiamond, Marker::kCross};
  return kOrder[i % 5];
}

Canvas::Canvas(const ImageSize& size)
    : size_(size), image_(size.height_px(), size.width_px(), CV_8UC3, kWhite.Bgr()) {
  if (size.width_px() < 16 || size.height_px() < 16 || size.width_px() > 20000 ||
      size.height_px() > 20000) {
    throw std::invalid_argument("image size " + std::to_string(size.width_px()) + "x" +
                                std::to_string(size.height_px()) +
                                " px is out of range (16 to 20000 px a side)");
  }
}

cv::Size2d Canvas::TextSize(const std::string& text, double points) const {
  const double scale = FontScale(size_, points);
  int baseline = 0;
  const cv::Size s = cv::getTextSize(text, kFont, scale, FontThickness(scale), &baseline);
  return {static_cast<double>(s.width), static_cast<double>(s.height + baseline)};
}

void Canvas::Text(const std::string& text, const Vec2& at, double points, Color color, Align align,
                  VAlign valign, double angle_deg) {
  if (text.empty()) return;
  const double scale = FontScale(size_, points);
  const int thickness = FontThickness(scale);
  int baseline = 0;
  const cv::Size s = cv::getTextSize(text, kFont, scale, thickness, &baseline);
  // The text drawn upright on its own tile (with room for descenders), then placed.
  cv::Mat tile(s.height + baseline + 2 * thickness, s.width + 2 * thickness, CV_8UC1,
               cv::Scalar(0));
  cv::putText(tile, text, cv::Point(thickness, s.height + thickness), kFont, scale, cv::Scalar(255),
              thickness, cv::LINE_AA);
  if (std::abs(angle_deg - 90.0) < 1e-9) {
    cv::rotate(tile, tile, cv::ROTATE_90_COUNTERCLOCKWISE);
  } else if (angle_deg != 0.0) {
    throw std::invalid_argument("text can be drawn at 0 or 90 degrees only");
  }
  double x = at.x(), y = at.y();
  if (align == Align::kCenter) x -= tile.cols / 2.0;
  if (align == Align::kRight) x -= tile.cols;
  if (valign == VAlign::kMiddle) y -= tile.rows / 2.0;
  if (valign == VAlign::kBottom) y -= tile.rows;
  const int left = static_cast<int>(std::lround(x)), top = static_cast<int>(std::lround(y));
  // Blend the tile's coverage into the image, clipped to it.
  const cv::Rect target =
      cv::Rect(left, top, tile.cols, tile.rows) & cv::Rect(0, 0, image_.cols, image_.rows);
  if (target.empty()) return;
  const cv::Scalar c = color.Bgr();
  for (int row = target.y; row < target.y + target.height; ++row) {
    const uint8_t* coverage = tile.ptr<uint8_t>(row - top);
    cv::Vec3b* pixel = image_.ptr<cv::Vec3b>(row);
    for (int col = target.x; col < target.x + target.width; ++col) {
      const double a = coverage[col - left] / 255.0;
      if (a == 0.0) continue;
      for (int k = 0; k < 3; ++k) {
        pixel[col][k] = static_cast<uint8_t>(std::lround(pixel[col][k] * (1 - a) + c[k] * a));
      }
    }
  }
}

void Canvas::Line(const Vec2& a, const Vec2& b, Color color, double width_pt, bool dashed) {
  Polyline({a, b}, color, width_pt, dashed);
}

void Canvas::Polyline(const std::vector<Vec2>& points, Color color, double width_pt, bool dashed) {
  const int thickness = Thickness(size_, width_pt);
  if (!dashed) {
    for (size_t i = 1; i < points.size(); ++i) {
      cv::line(image_, Fixed(points[i - 1]), Fixed(points[i]), color.Bgr(), thickness, cv::LINE_AA,
               kShift);
    }
    return;
  }
  // Dashes of 6 pt with gaps of 4 pt, continued across the vertices.
  const double dash = size_.Px(6.0), gap = size_.Px(4.0);
  double phase = 0.0;  // distance into the current dash+gap period
  for (size_t i = 1; i < points.size(); ++i) {
    const Vec2 d = points[i] - points[i - 1];
    const double length = std::hypot(d.x(), d.y());
    double done = 0.0;
    while (done < length) {
      const bool on = phase < dash;
      const double step = std::min(length - done, on ? dash - phase : dash + gap - phase);
      if (on) {
        cv::line(image_, Fixed(points[i - 1] + d * (done / length)),
                 Fixed(points[i - 1] + d * ((done + step) / length)), color.Bgr(), thickness,
                 cv::LINE_AA, kShift);
      }
      done += step;
      phase = std::fmod(phase + step, dash + gap);
    }
  }
}

void Canvas::Circle(const Vec2& center, double radius_px, Color color, double width_pt,
                    bool filled) {
  cv::circle(image_, Fixed(center), static_cast<int>(std::lround(radius_px * kOne)), color.Bgr(),
             filled ? cv::FILLED : Thickness(size_, width_pt), cv::LINE_AA, kShift);
}

void Canvas::Rect(const cv::Rect2d& r, Color color, double width_pt, bool filled) {
  cv::rectangle(image_, Fixed(Vec2(r.x, r.y)), Fixed(Vec2(r.x + r.width, r.y + r.height)),
                color.Bgr(), filled ? cv::FILLED : Thickness(size_, width_pt), cv::LINE_AA, kShift);
}

void Canvas::FillPolygon(const std::vector<Vec2>& points, Color color) {
  if (points.size() < 3) return;
  std::vector<cv::Point> fixed;
  fixed.reserve(points.size());
  for (const Vec2& p : points) fixed.push_back(Fixed(p));
  const std::vector<std::vector<cv::Point>> polygons = {fixed};
  cv::fillPoly(image_, polygons, color.Bgr(), cv::LINE_AA, kShift);
}

void Canvas::Hatch(const cv::Rect& cell, Color fill, Color hatch, double spacing_px) {
  cv::Mat roi = image_(cell);
  roi.setTo(fill.Bgr());
  const int spacing = std::max(3, static_cast<int>(std::lround(spacing_px)));
  const int from = cell.x + cell.y, to = from + cell.width + cell.height;
  for (int k = (from / spacing) * spacing; k <= to; k += spacing) {
    const int s = k - from;  // x + y = s in the cell's coordinates
    cv::line(roi, cv::Point(s, 0), cv::Point(s - cell.height, cell.height), hatch.Bgr(), 1,
             cv::LINE_AA);
  }
}

void Canvas::DrawMarker(const Vec2& at, Marker marker, Color color, double size_pt) {
  const double h = size_.Px(size_pt) / 2.0;
  switch (marker) {
    case Marker::kNone:
      return;
    case Marker::kCircle:
      Circle(at, h, color, 1.0, true);
      return;
    case Marker::kSquare:
      Rect(cv::Rect2d(at.x() - h, at.y() - h, 2 * h, 2 * h), color, 1.0, true);
      return;
    case Marker::kTriangle:
    case Marker::kDiamond: {
      std::vector<cv::Point> p;
      if (marker == Marker::kTriangle) {
        p = {Fixed(Vec2(at.x(), at.y() - h * 1.15)), Fixed(Vec2(at.x() + h, at.y() + h * 0.85)),
             Fixed(Vec2(at.x() - h, at.y() + h * 0.85))};
      } else {
        p = {Fixed(Vec2(at.x(), at.y() - h * 1.25)), Fixed(Vec2(at.x() + h, at.y())),
             Fixed(Vec2(at.x(), at.y() + h * 1.25)), Fixed(Vec2(at.x() - h, at.y()))};
      }
      cv::fillConvexPoly(image_, p, color.Bgr(), cv::LINE_AA, kShift);
      return;
    }
    case Marker::kCross:
      Line(Vec2(at.x() - h, at.y() - h), Vec2(at.x() + h, at.y() + h), color, 1.5);
      Line(Vec2(at.x() - h, at.y() + h), Vec2(at.x() + h, at.y() - h), color, 1.5);
      return;
  }
}

std::vector<unsigned char> EncodePng(const cv::Mat& image, double dpi) {
  std::vector<unsigned char> png;
  if (!cv::imencode(".png", image, png) || png.size() < 33) {
    throw std::runtime_error("OpenCV could not encode the image as PNG");
  }
  // pHYs (pixels per metre, unit 1) right after the 8-byte signature and the 25-byte IHDR chunk.
  const uint32_t per_metre = static_cast<uint32_t>(std::lround(dpi / 0.0254));
  std::vector<unsigned char> chunk;
  PutBigEndian(chunk, 9);
  for (char c : std::string("pHYs")) chunk.push_back(static_cast<unsigned char>(c));
  PutBigEndian(chunk, per_metre);
  PutBigEndian(chunk, per_metre);
  chunk.push_back(1);
  PutBigEndian(chunk, Crc32(chunk.data() + 4, chunk.size() - 4));
  png.insert(png.begin() + 33, chunk.begin(), chunk.end());
  return png;
}

double PngDpi(const std::vector<unsigned char>& png) {
  size_t at = 8;
  while (at + 12 <= png.size()) {
    const uint32_t length = GetBigEndian(png, at);
    const std::string type(png.begin() + static_cast<long>(at) + 4,
                           png.begin() + static_cast<long>(at) + 8);
    if (type == "pHYs" && length == 9 && at + 17 <= png.size() && png[at + 16] == 1) {
      return GetBigEndian(png, at + 8) * 0.0254;
    }
    at += 12 + length;
  }
  return 0.0;
}

void Canvas::WritePng(const std::string& path) const {
  const std::vector<unsigned char> png = EncodePng(image_, size_.dpi);
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
  out.close();
  if (!out) throw std::runtime_error("cannot write the image '" + path + "'");
}

}  // namespace ladder::reports
