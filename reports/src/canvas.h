// The drawing basics every report image shares: an image sized from inches and DPI, text at a
// size in points, the colour-blind-safe palette, markers, and two outputs from the same drawing
// calls: a PNG that records the DPI and an SVG (vector) of the same size. The raster is drawn
// with OpenCV (core, imgproc, imgcodecs), everything anti-aliased; each call also records its
// primitive as one SVG element. Points are ladder::Vec2 in pixels; OpenCV's points are made only
// inside the drawing calls (canvas.cc).
#ifndef LADDER_REPORTS_CANVAS_H_
#define LADDER_REPORTS_CANVAS_H_

#include <cmath>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "ladder/plugin.h"

namespace ladder::reports {

/// An RGB colour (stored as OpenCV's BGR when drawn).
struct Color {
  uint8_t r = 0, g = 0, b = 0;
  cv::Scalar Bgr() const { return cv::Scalar(b, g, r); }
  bool operator==(const Color&) const = default;
};

inline constexpr Color kBlack{0, 0, 0};
inline constexpr Color kWhite{255, 255, 255};
inline constexpr Color kGrid{225, 225, 225};
inline constexpr Color kAxis{60, 60, 60};

/// Okabe and Ito's eight colours, safe for the common colour-vision deficiencies; black first is
/// left out (it is the axes' colour). Series take them in order, then repeat.
const std::vector<Color>& Palette();
Color PaletteColor(size_t i);

/// The colour at t in [0, 1] (clamped; NaN as 0) of `stops` spread evenly over [0, 1], linearly
/// interpolated in RGB and rounded (as an SVG gradient interpolates). At least two stops.
Color Interpolate(const std::vector<Color>& stops, double t);

enum class Marker { kNone, kCircle, kSquare, kTriangle, kDiamond, kCross };
/// The marker of series i (cycles through the five shapes), so that lines differ by shape as well
/// as by colour.
Marker PaletteMarker(size_t i);

/// Size of the output: width and height in inches at `dpi` dots per inch.
struct ImageSize {
  double width_in = 8.0;
  double height_in = 5.0;
  double dpi = 150.0;
  int width_px() const { return static_cast<int>(std::lround(width_in * dpi)); }
  int height_px() const { return static_cast<int>(std::lround(height_in * dpi)); }
  /// Pixels of a length given in points (1/72 inch).
  double Px(double points) const { return points * dpi / 72.0; }
};

enum class Align { kLeft, kCenter, kRight };
enum class VAlign { kTop, kMiddle, kBottom };

/// An image being drawn: white background, sizes in points converted with the DPI. Every drawing
/// call draws into the raster image and appends the same primitive to the SVG document, so the
/// PNG and the SVG show the same figure; the image is read-only from outside, so nothing is drawn
/// into one of them alone.
class Canvas {
 public:
  explicit Canvas(const ImageSize& size);

  const ImageSize& size() const { return size_; }
  /// The raster image (BGR, 8 bits a channel).
  const cv::Mat& image() const { return image_; }

  /// Text of height `points` (cap height), anchored at `at` (pixels) as aligned; `angle_deg` 0 or
  /// 90 (reading upwards). In the SVG: a sans-serif font of the same cap height, stretched to the
  /// raster text's width, so the layout measured with TextSize() holds for both.
  void Text(const std::string& text, const Vec2& at, double points, Color color,
            Align align = Align::kLeft, VAlign valign = VAlign::kBottom, double angle_deg = 0.0);
  /// Width and height in pixels that Text() would use.
  cv::Size2d TextSize(const std::string& text, double points) const;

  void Line(const Vec2& a, const Vec2& b, Color color, double width_pt, bool dashed = false);
  void Polyline(const std::vector<Vec2>& points, Color color, double width_pt, bool dashed = false);
  void Circle(const Vec2& center, double radius_px, Color color, double width_pt, bool filled);
  void Rect(const cv::Rect2d& r, Color color, double width_pt, bool filled);
  /// Fills the polygon through `points` (pixels, in order; fewer than 3 draw nothing).
  void FillPolygon(const std::vector<Vec2>& points, Color color);
  void DrawMarker(const Vec2& at, Marker marker, Color color, double size_pt);
  /// Fills the whole pixels `cell` with `fill` and draws thin `hatch` diagonals x + y = k *
  /// spacing across it (image coordinates, so that neighbouring cells' hatching joins up).
  void Hatch(const cv::Rect& cell, Color fill, Color hatch, double spacing_px);
  /// Fills the whole pixels `pixels` (clipped to the image) with `color`, exactly, without
  /// anti-aliasing: heat-map cells.
  void FillPixels(const cv::Rect& pixels, Color color);
  /// Fills the whole pixels `pixels` (clipped to the image) with the colours `stops` from the
  /// bottom row (first) to the top (last), each row the Interpolate() of its centre: a colour bar.
  /// In the SVG, one rect with a linear gradient of the stops.
  void FillGradient(const cv::Rect& pixels, const std::vector<Color>& stops);
  /// What is drawn from here to the matching EndClip() shows only inside the whole pixels
  /// `pixels`; clips nest. @throws std::logic_error from EndClip() without a BeginClip().
  void BeginClip(const cv::Rect& pixels);
  void EndClip();

  /// Writes a PNG that records the DPI (pHYs chunk). @throws std::runtime_error naming the file.
  void WritePng(const std::string& path) const;
  /// The SVG document of everything drawn: width and height in inches (the image's pixels at its
  /// DPI, so it prints at the PNG's size), a viewBox in pixels, one element per primitive.
  std::string Svg() const;
  /// Writes Svg() to `path`. @throws std::runtime_error naming the file.
  void WriteSvg(const std::string& path) const;

 private:
  struct Clip {
    cv::Rect pixels;
    cv::Mat before;  // the image when the clip began: restored outside `pixels` at its end
  };
  // The raster side of Line() and Polyline().
  void DrawPolyline(const std::vector<Vec2>& points, Color color, double width_pt, bool dashed);

  ImageSize size_;
  cv::Mat image_;
  std::string svg_;  // the SVG elements drawn so far, in order
  std::vector<Clip> clips_;
  int ids_ = 0;  // the SVG ids given out (clip paths, gradients)
};

/// PNG bytes of `image` with a pHYs chunk for `dpi`. @throws std::runtime_error
std::vector<unsigned char> EncodePng(const cv::Mat& image, double dpi);

/// The DPI recorded in PNG bytes (0 if none): for tests and checks.
double PngDpi(const std::vector<unsigned char>& png);

}  // namespace ladder::reports

#endif  // LADDER_REPORTS_CANVAS_H_
