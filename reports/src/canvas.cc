#include "canvas.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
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

// ---------------------------------------------------------------------------------------------
// The SVG side. Coordinates are OpenCV's (a pixel's centre at whole numbers); the document's group
// shifts them by half a pixel onto SVG's (a pixel spans whole numbers), so both images agree.

// OpenCV's anti-aliased drawing covers a little more than the exact shape: a fill about 0.72 px
// more on every side, a stroke of t whole pixels (t > 1) t rounded up to even plus that on both
// sides, a line of one pixel about 1.3 px (measured: the ink summed across long strokes and
// fills). The SVG takes these widths, so that both images have the same weight.
constexpr double kAaGrow = 0.72;

double InkWidth(int thickness) {
  return thickness <= 1 ? 1.3 : thickness + thickness % 2 + 2 * kAaGrow;
}

constexpr double kSvgCapHeightEm = 0.72;  // cap height of the common sans-serif fonts, in em
constexpr const char* kSvgFonts = "DejaVu Sans, Verdana, Arial, Helvetica, sans-serif";

// A number with at most `digits` decimals, trailing zeros dropped; non-finite as 0 (the element
// then lies at the origin, and the document stays valid).
void Num(std::string& out, double v, int digits = 2) {
  if (!std::isfinite(v)) v = 0.0;
  char buf[48];
  int n = std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  if (n <= 0 || n >= static_cast<int>(sizeof buf)) {
    out += '0';
    return;
  }
  while (buf[n - 1] == '0') --n;
  if (buf[n - 1] == '.') --n;
  if (n == 2 && buf[0] == '-' && buf[1] == '0') {
    out += '0';
    return;
  }
  out.append(buf, static_cast<size_t>(n));
}

// ` name="number"`
void Attr(std::string& out, const char* name, double v) {
  out += ' ';
  out += name;
  out += "=\"";
  Num(out, v);
  out += '"';
}

// x, y, width and height of the whole pixels `pixels` (OpenCV coordinates: half a pixel before the
// first centre).
void PixelRectAttrs(std::string& out, const cv::Rect& pixels) {
  Attr(out, "x", pixels.x - 0.5);
  Attr(out, "y", pixels.y - 0.5);
  Attr(out, "width", pixels.width);
  Attr(out, "height", pixels.height);
}

std::string Hex(Color c) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c.r, c.g, c.b);
  return buf;
}

// A stroke's attributes: colour, the width the raster's stroke of `thickness` pixels covers, and
// the dashes of 6 pt with gaps of 4 pt that the raster draws.
void Stroke(std::string& out, const ImageSize& size, Color color, int thickness, bool dashed) {
  out += " fill=\"none\" stroke=\"" + Hex(color) + "\"";
  Attr(out, "stroke-width", InkWidth(thickness));
  if (dashed) {
    out += " stroke-dasharray=\"";
    Num(out, size.Px(6.0));
    out += ' ';
    Num(out, size.Px(4.0));
    out += '"';
  }
}

void Points(std::string& out, const std::vector<Vec2>& points) {
  out += " points=\"";
  for (size_t i = 0; i < points.size(); ++i) {
    if (i > 0) out += ' ';
    Num(out, points[i].x());
    out += ',';
    Num(out, points[i].y());
  }
  out += '"';
}

// A filled polygon, grown by the raster's fringe (a round-joined stroke of its colour).
void PolygonElement(std::string& out, const std::vector<Vec2>& points, Color color) {
  out += "<polygon";
  Points(out, points);
  const std::string hex = Hex(color);
  out += " fill=\"" + hex + "\" stroke=\"" + hex + "\"";
  Attr(out, "stroke-width", 2 * kAaGrow);
  out += "/>\n";
}

// An SVG rect over the whole pixels `r` (OpenCV coordinates: half a pixel before the first centre).
void PixelRectElement(std::string& out, const cv::Rect& r, Color color) {
  out += "<rect";
  PixelRectAttrs(out, r);
  out += " fill=\"" + Hex(color) + "\" shape-rendering=\"crispEdges\"/>\n";
}

// Text as XML character data: the markup characters escaped, and control characters and bytes
// outside ASCII (which the raster's Hershey fonts do not have) as '?', so that the document stays
// well-formed whatever the text's bytes.
std::string XmlText(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char ch : text) {
    const auto u = static_cast<unsigned char>(ch);
    if (u == '&') {
      out += "&amp;";
    } else if (u == '<') {
      out += "&lt;";
    } else if (u == '>') {
      out += "&gt;";
    } else if (u == '"') {
      out += "&quot;";
    } else if (u == '\'') {
      out += "&apos;";
    } else if (u < 0x20 || u > 0x7e) {
      out += '?';
    } else {
      out += ch;
    }
  }
  return out;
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

Color Interpolate(const std::vector<Color>& stops, double t) {
  if (stops.size() < 2) throw std::invalid_argument("interpolating needs two colours at least");
  if (std::isnan(t)) t = 0.0;
  t = std::clamp(t, 0.0, 1.0) * static_cast<double>(stops.size() - 1);
  const size_t i = std::min(stops.size() - 2, static_cast<size_t>(t));
  const double u = t - static_cast<double>(i);
  const auto mix = [u](uint8_t a, uint8_t b) {
    return static_cast<uint8_t>(std::lround(a + (static_cast<double>(b) - a) * u));
  };
  const Color& a = stops[i];
  const Color& b = stops[i + 1];
  return {mix(a.r, b.r), mix(a.g, b.g), mix(a.b, b.b)};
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
  // The SVG text: its baseline where the tile has it, at the same cap height and width.
  const Vec2 upright_origin(thickness, s.height + thickness);  // the baseline's start in the tile
  svg_ += "<text";
  if (angle_deg == 0.0) {
    Attr(svg_, "x", left + upright_origin.x());
    Attr(svg_, "y", top + upright_origin.y());
  } else {
    // Turned counter-clockwise with the tile: its column u, row v went to column v, row W - 1 - u.
    svg_ += " transform=\"translate(";
    Num(svg_, left + upright_origin.y());
    svg_ += ' ';
    Num(svg_, top + (s.width + 2 * thickness - 1) - upright_origin.x());
    svg_ += ") rotate(-90)\"";
  }
  Attr(svg_, "font-size", size_.Px(points) / kSvgCapHeightEm);
  Attr(svg_, "textLength", s.width);
  svg_ += " lengthAdjust=\"spacingAndGlyphs\" fill=\"" + Hex(color) + "\">" + XmlText(text) +
          "</text>\n";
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
  DrawPolyline({a, b}, color, width_pt, dashed);
  svg_ += "<line";
  Attr(svg_, "x1", a.x());
  Attr(svg_, "y1", a.y());
  Attr(svg_, "x2", b.x());
  Attr(svg_, "y2", b.y());
  Stroke(svg_, size_, color, Thickness(size_, width_pt), dashed);
  svg_ += "/>\n";
}

void Canvas::Polyline(const std::vector<Vec2>& points, Color color, double width_pt, bool dashed) {
  if (points.size() < 2) return;
  DrawPolyline(points, color, width_pt, dashed);
  svg_ += "<polyline";
  Points(svg_, points);
  Stroke(svg_, size_, color, Thickness(size_, width_pt), dashed);
  svg_ += "/>\n";
}

void Canvas::DrawPolyline(const std::vector<Vec2>& points, Color color, double width_pt,
                          bool dashed) {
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
  const int thickness = Thickness(size_, width_pt);
  const long radius = std::lround(radius_px * kOne);
  cv::circle(image_, Fixed(center), static_cast<int>(radius), color.Bgr(),
             filled ? cv::FILLED : thickness, cv::LINE_AA, kShift);
  svg_ += "<circle";
  Attr(svg_, "cx", center.x());
  Attr(svg_, "cy", center.y());
  Attr(svg_, "r", static_cast<double>(radius) / kOne + (filled ? kAaGrow : 0.0));
  if (filled) {
    svg_ += " fill=\"" + Hex(color) + "\"";
  } else {
    Stroke(svg_, size_, color, thickness, false);
  }
  svg_ += "/>\n";
}

void Canvas::Rect(const cv::Rect2d& r, Color color, double width_pt, bool filled) {
  const int thickness = Thickness(size_, width_pt);
  cv::rectangle(image_, Fixed(Vec2(r.x, r.y)), Fixed(Vec2(r.x + r.width, r.y + r.height)),
                color.Bgr(), filled ? cv::FILLED : thickness, cv::LINE_AA, kShift);
  const double grow = filled ? kAaGrow : 0.0;
  svg_ += "<rect";
  Attr(svg_, "x", std::min(r.x, r.x + r.width) - grow);
  Attr(svg_, "y", std::min(r.y, r.y + r.height) - grow);
  Attr(svg_, "width", std::abs(r.width) + 2 * grow);
  Attr(svg_, "height", std::abs(r.height) + 2 * grow);
  if (filled) {
    svg_ += " fill=\"" + Hex(color) + "\"";
  } else {
    Stroke(svg_, size_, color, thickness, false);
  }
  svg_ += "/>\n";
}

void Canvas::FillPolygon(const std::vector<Vec2>& points, Color color) {
  if (points.size() < 3) return;
  std::vector<cv::Point> fixed;
  fixed.reserve(points.size());
  for (const Vec2& p : points) fixed.push_back(Fixed(p));
  const std::vector<std::vector<cv::Point>> polygons = {fixed};
  cv::fillPoly(image_, polygons, color.Bgr(), cv::LINE_AA, kShift);
  PolygonElement(svg_, points, color);
}

void Canvas::Hatch(const cv::Rect& cell_in, Color fill, Color hatch, double spacing_px) {
  const cv::Rect cell = cell_in & cv::Rect(0, 0, image_.cols, image_.rows);
  if (cell.empty()) return;
  cv::Mat roi = image_(cell);
  roi.setTo(fill.Bgr());
  PixelRectElement(svg_, cell, fill);
  const int spacing = std::max(3, static_cast<int>(std::lround(spacing_px)));
  const int from = cell.x + cell.y, to = from + cell.width + cell.height;
  // The same diagonals x + y = k in the SVG, cut to the cell's pixels.
  const double x0 = cell.x - 0.5, x1 = cell.x + cell.width - 0.5;
  const double y0 = cell.y - 0.5, y1 = cell.y + cell.height - 0.5;
  std::string d;
  for (int k = (from / spacing) * spacing; k <= to; k += spacing) {
    const int s = k - from;  // x + y = s in the cell's coordinates
    cv::line(roi, cv::Point(s, 0), cv::Point(s - cell.height, cell.height), hatch.Bgr(), 1,
             cv::LINE_AA);
    const double lo = std::max(x0, k - y1), hi = std::min(x1, k - y0);
    if (!(lo < hi)) continue;
    d += 'M';
    Num(d, lo);
    d += ' ';
    Num(d, k - lo);
    d += 'L';
    Num(d, hi);
    d += ' ';
    Num(d, k - hi);
  }
  if (d.empty()) return;
  svg_ += "<path d=\"" + d + "\"";
  Stroke(svg_, size_, hatch, 1, false);
  svg_ += "/>\n";
}

void Canvas::FillPixels(const cv::Rect& pixels, Color color) {
  const cv::Rect r = pixels & cv::Rect(0, 0, image_.cols, image_.rows);
  if (r.empty()) return;
  image_(r).setTo(color.Bgr());
  PixelRectElement(svg_, r, color);
}

void Canvas::FillGradient(const cv::Rect& pixels, const std::vector<Color>& stops) {
  if (stops.size() < 2) throw std::invalid_argument("a gradient needs two colours at least");
  const cv::Rect r = pixels & cv::Rect(0, 0, image_.cols, image_.rows);
  if (r.empty()) return;
  const int bottom = pixels.y + pixels.height;
  for (int row = r.y; row < r.y + r.height; ++row) {
    const double t = (bottom - row - 0.5) / pixels.height;
    image_(cv::Rect(r.x, row, r.width, 1)).setTo(Interpolate(stops, t).Bgr());
  }
  // The gradient over the whole of `pixels`, bottom to top (the viewBox cuts what is outside).
  const std::string id = "gradient" + std::to_string(++ids_);
  svg_ += "<linearGradient id=\"" + id + "\" x1=\"0\" y1=\"1\" x2=\"0\" y2=\"0\">";
  for (size_t i = 0; i < stops.size(); ++i) {
    svg_ += "<stop";
    Attr(svg_, "offset", static_cast<double>(i) / static_cast<double>(stops.size() - 1));
    svg_ += " stop-color=\"" + Hex(stops[i]) + "\"/>";
  }
  svg_ += "</linearGradient>\n";
  svg_ += "<rect";
  PixelRectAttrs(svg_, pixels);
  svg_ += " fill=\"url(#" + id + ")\"/>\n";
}

void Canvas::BeginClip(const cv::Rect& pixels) {
  clips_.push_back({pixels & cv::Rect(0, 0, image_.cols, image_.rows), image_.clone()});
  const std::string id = "clip" + std::to_string(++ids_);
  svg_ += "<clipPath id=\"" + id + "\">";
  svg_ += "<rect";
  PixelRectAttrs(svg_, clips_.back().pixels);
  svg_ += "/></clipPath>\n<g clip-path=\"url(#" + id + ")\">\n";
}

void Canvas::EndClip() {
  if (clips_.empty()) throw std::logic_error("Canvas::EndClip() without a BeginClip()");
  Clip clip = std::move(clips_.back());
  clips_.pop_back();
  // Keep what was drawn inside; put back what was there before outside.
  const cv::Mat inside = image_(clip.pixels).clone();
  clip.before.copyTo(image_);
  inside.copyTo(image_(clip.pixels));
  svg_ += "</g>\n";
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
      std::vector<Vec2> corners;
      corners.reserve(p.size());
      for (const cv::Point& q : p) corners.emplace_back(q.x / kOne, q.y / kOne);
      PolygonElement(svg_, corners, color);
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

std::string Canvas::Svg() const {
  std::string out;
  out.reserve(svg_.size() + 1024);
  out +=
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"";
  Num(out, image_.cols / size_.dpi, 4);
  out += "in\" height=\"";
  Num(out, image_.rows / size_.dpi, 4);
  out += "in\" viewBox=\"0 0 " + std::to_string(image_.cols) + " " + std::to_string(image_.rows) +
         "\" xml:space=\"preserve\">\n";
  out += "<rect id=\"background\" x=\"0\" y=\"0\" width=\"" + std::to_string(image_.cols) +
         "\" height=\"" + std::to_string(image_.rows) + "\" fill=\"#ffffff\"/>\n";
  out +=
      "<g transform=\"translate(0.5 0.5)\" stroke-linecap=\"round\" "
      "stroke-linejoin=\"round\" font-family=\"";
  out += kSvgFonts;
  out += "\">\n";
  out += svg_;
  for (size_t i = 0; i < clips_.size(); ++i) out += "</g>\n";  // clips still open
  out += "</g>\n</svg>\n";
  return out;
}

void Canvas::WriteSvg(const std::string& path) const {
  const std::string svg = Svg();
  std::ofstream out(path, std::ios::binary);
  out.write(svg.data(), static_cast<std::streamsize>(svg.size()));
  out.close();
  if (!out) throw std::runtime_error("cannot write the image '" + path + "'");
}

}  // namespace ladder::reports
