#include "plot.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <stdexcept>
#include <tuple>
#include <utility>

namespace ladder::reports {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Lengths in points.
constexpr double kOuterMarginPt = 6.0;    // between the image border and anything drawn
constexpr double kGapPt = 3.0;            // between a tick and its label, a label and the next
constexpr double kTickLenPt = 3.5;        // major ticks (outward)
constexpr double kMinorTickLenPt = 2.0;   // minor ticks of log axes
constexpr double kFrameWidthPt = 0.8;     // the plot area's frame
constexpr double kGridWidthPt = 0.5;      // grid lines at major ticks
constexpr double kLegendPadPt = 5.0;      // inside the legend box
constexpr double kLegendInsetPt = 6.0;    // between the legend box and the frame
constexpr double kLegendSamplePt = 20.0;  // the line sample of a legend row
constexpr double kColorBarGapPt = 10.0;   // between the heat map and its colour bar
constexpr double kColorBarWidthPt = 12.0;
constexpr double kMinFontPt = 4.0;  // text is shrunk to fit, never below this

constexpr Color kLegendBorder{150, 150, 150};
constexpr Color kMissingFill{235, 235, 235};
constexpr Color kMissingHatch{185, 185, 185};
constexpr Color kMessage{90, 90, 90};

// ---------------------------------------------------------------------------------------------
// Text measurement.

// The footprint of Canvas::Text(): TextSize() plus the tile's padding of one stroke width on every
// side (Canvas draws Hershey text with a stroke of about 1.7 x scale, scale = cap px / 22).
cv::Size2d Extent(const Canvas& c, const std::string& text, double pt) {
  if (text.empty()) return {0.0, 0.0};
  const cv::Size2d s = c.TextSize(text, pt);
  const double stroke = std::max(1.0, std::round(c.size().Px(pt) / 22.0 * 1.7));
  return {s.width + 2.0 * stroke + 1.0, s.height + 2.0 * stroke + 1.0};
}

// The largest size up to `pt` at which `text` is at most `avail` pixels wide.
double FitPt(const Canvas& c, const std::string& text, double pt, double avail) {
  for (int i = 0; i < 30 && pt > kMinFontPt; ++i) {
    const double w = Extent(c, text, pt).width;
    if (w <= avail) break;
    pt = std::max(kMinFontPt, pt * std::clamp(avail / w, 0.5, 0.97));
  }
  return pt;
}

// Vertical offset that centres digits on a line with VAlign::kMiddle: the tile also holds room
// for descenders, which digits do not use.
double DigitCentering(const Canvas& c, double pt) {
  const double descent = c.TextSize("0", pt).height - c.size().Px(pt);
  return std::max(0.0, descent) / 2.0;
}

// A measuring canvas for layouts without an image: TextSize depends on the DPI only.
Canvas MeasureCanvas(const ImageSize& size) {
  const double side_in = std::max(1.0, 32.0 / std::max(size.dpi, 1.0));
  return Canvas(ImageSize{side_in, side_in, size.dpi});
}

// ---------------------------------------------------------------------------------------------
// Axes.

double Fwd(double v, bool log) {
  if (!log) return v;
  return v > 0.0 ? std::log10(v) : kNaN;
}

double Inv(double t, bool log) {
  return log ? std::pow(10.0, t) : t;
}

// The range of an axis in transformed units (log10 for a log axis).
struct Range {
  double lo = 0.0, hi = 1.0;
};

Range AxisRange(const std::vector<double>& values, const AxisSpec& spec, bool log) {
  std::optional<double> fixed_lo, fixed_hi;
  if (spec.min && std::isfinite(*spec.min) && (!log || *spec.min > 0.0)) {
    fixed_lo = Fwd(*spec.min, log);
  }
  if (spec.max && std::isfinite(*spec.max) && (!log || *spec.max > 0.0)) {
    fixed_hi = Fwd(*spec.max, log);
  }
  if (fixed_lo && fixed_hi && *fixed_lo > *fixed_hi) std::swap(fixed_lo, fixed_hi);
  double data_lo = kInf, data_hi = -kInf;
  for (double v : values) {
    if (!std::isfinite(v)) continue;
    data_lo = std::min(data_lo, v);
    data_hi = std::max(data_hi, v);
  }
  const bool have = data_lo <= data_hi;
  Range r;
  if (!fixed_lo && !fixed_hi && !have) return r;  // [0, 1], or [1, 10] on a log axis
  r.lo = fixed_lo ? *fixed_lo : (have ? data_lo : *fixed_hi - 1.0);
  r.hi = fixed_hi ? *fixed_hi : (have ? data_hi : *fixed_lo + 1.0);
  if (fixed_lo && !fixed_hi && r.hi <= r.lo) r.hi = r.lo + 1.0;
  if (fixed_hi && !fixed_lo && r.lo >= r.hi) r.lo = r.hi - 1.0;
  const double span = r.hi - r.lo;
  if (span <= 1e-12 * std::max(1.0, std::abs(r.lo))) {
    // A single value: a window around it.
    const double half = log ? 0.5 : (r.lo != 0.0 ? std::abs(r.lo) * 0.1 : 0.5);
    if (fixed_lo && !fixed_hi) {
      r.hi = r.lo + 2.0 * half;
    } else if (fixed_hi && !fixed_lo) {
      r.lo = r.hi - 2.0 * half;
    } else {
      r.lo -= half;
      r.hi += half;
    }
    return r;
  }
  const double pad = 0.04 * span;
  if (!fixed_lo) r.lo -= pad;
  if (!fixed_hi) r.hi += pad;
  return r;
}

// Whether a set of ticks is acceptable (its labels keep apart on the image).
using TickFit = std::function<bool(const std::vector<Tick>&)>;

bool UseExponent(const std::vector<Tick>& ticks) {
  double biggest = 0.0;
  for (const Tick& t : ticks) biggest = std::max(biggest, std::abs(t.value));
  return biggest >= 1e6 || (biggest > 0.0 && biggest < 1e-3);
}

void LabelLinear(std::vector<Tick>& ticks) {
  const bool exponent = UseExponent(ticks);
  for (Tick& t : ticks) t.label = t.major ? FormatTickLabel(t.value, exponent) : "";
}

// Labels of a log axis: plain numbers when all majors are in [0.01, 1e6), else exponent form
// ("1e-3", "1e5") outside [0.01, 1e4].
void LabelLog(std::vector<Tick>& ticks) {
  double lo = kInf, hi = 0.0;
  for (const Tick& t : ticks) {
    if (!t.major) continue;
    lo = std::min(lo, t.value);
    hi = std::max(hi, t.value);
  }
  const bool plain = lo >= 0.01 * (1 - 1e-9) && hi < 1e6 * (1 - 1e-9);
  for (Tick& t : ticks) {
    const bool exponent = !plain && !(t.value >= 0.01 * (1 - 1e-9) && t.value <= 1e4 * (1 + 1e-9));
    t.label = t.major ? FormatTickLabel(t.value, exponent) : "";
  }
}

size_t Majors(const std::vector<Tick>& ticks) {
  return static_cast<size_t>(
      std::count_if(ticks.begin(), ticks.end(), [](const Tick& t) { return t.major; }));
}

std::vector<Tick> LinearTicks(double lo, double hi, int max_major, const TickFit& fits) {
  std::vector<Tick> ticks;
  const double span = hi - lo;
  if (!(span > 0.0) || !std::isfinite(span)) return ticks;
  const int e0 = static_cast<int>(std::floor(std::log10(span))) - 2;
  for (int e = e0; e <= e0 + 4; ++e) {
    for (double mult : {1.0, 2.0, 5.0}) {
      const double step = mult * std::pow(10.0, e);
      const double k0 = std::ceil(lo / step - 1e-9), k1 = std::floor(hi / step + 1e-9);
      const double count = k1 - k0 + 1;
      if (count > max_major) continue;
      ticks.clear();
      for (double k = k0; k <= k1; ++k) ticks.push_back({k * step + 0.0, "", true});
      LabelLinear(ticks);
      if (count <= 2 || fits(ticks)) return ticks;
    }
  }
  return ticks;
}

std::vector<Tick> LogTicks(double lo, double hi, int max_major, const TickFit& fits) {
  if (!(lo > 0.0) || !(hi > lo) || !std::isfinite(hi)) return {};
  const double a = std::log10(lo), b = std::log10(hi);
  const int d0 = static_cast<int>(std::ceil(a - 1e-9)), d1 = static_cast<int>(std::floor(b + 1e-9));
  const int first = static_cast<int>(std::floor(a)), last = static_cast<int>(std::ceil(b));
  const auto in_range = [&](double v) { return v >= lo * (1 - 1e-9) && v <= hi * (1 + 1e-9); };
  const auto sorted = [](std::vector<Tick> ticks) {
    std::sort(ticks.begin(), ticks.end(),
              [](const Tick& x, const Tick& y) { return x.value < y.value; });
    return ticks;
  };
  // Decades, every `stride`-th labelled; minor ticks at 2..9 (stride 1) or the other decades.
  const auto decades = [&]() {
    std::vector<Tick> ticks;
    for (int stride : {1, 2, 3, 4, 5, 10, 20, 25, 50, 100}) {
      ticks.clear();
      for (int d = d0; d <= d1; ++d) {
        const double v = std::pow(10.0, d);
        const bool major = ((d % stride) + stride) % stride == 0;
        ticks.push_back({v, "", major});
      }
      if (stride == 1) {
        for (int d = first; d <= d1; ++d) {
          for (int m = 2; m <= 9; ++m) {
            const double v = m * std::pow(10.0, d);
            if (in_range(v)) ticks.push_back({v, "", false});
          }
        }
      }
      LabelLog(ticks);
      const size_t majors = Majors(ticks);
      if (majors > static_cast<size_t>(max_major)) continue;
      if (majors <= 2 || fits(ticks)) break;
    }
    return sorted(ticks);
  };
  if (d1 - d0 + 1 >= 3) return decades();
  // Up to about two decades: 1, 2, 5 x 10^k labelled, minor ticks at the other digits.
  std::vector<Tick> ticks;
  for (int d = first; d <= last; ++d) {
    for (int m = 1; m <= 9; ++m) {
      const double v = m * std::pow(10.0, d);
      if (!in_range(v)) continue;
      const bool major = m == 1 || m == 2 || m == 5;
      ticks.push_back({v, "", major});
    }
  }
  ticks = sorted(ticks);
  LabelLog(ticks);
  if (Majors(ticks) >= 2 && Majors(ticks) <= static_cast<size_t>(max_major) && fits(ticks)) {
    return ticks;
  }
  if (d1 - d0 + 1 >= 2) return decades();
  // Less than a decade and crowded: plain nice numbers over the range.
  ticks = LinearTicks(lo, hi, max_major, fits);
  ticks.erase(
      std::remove_if(ticks.begin(), ticks.end(), [](const Tick& t) { return t.value <= 0; }),
      ticks.end());
  return ticks;
}

// Ticks for an axis over [lo, hi] in transformed units.
std::vector<Tick> Ticks(Range r, bool log, int max_major, const TickFit& fits) {
  if (log) return LogTicks(Inv(r.lo, true), Inv(r.hi, true), max_major, fits);
  return LinearTicks(r.lo, r.hi, max_major, fits);
}

// A fit test for labels placed along an axis: `pos` maps a tick value to pixels, `extent` gives a
// label's length along the axis, `gap` the space kept between labels.
TickFit SpacedLabels(const Canvas& c, double pt, bool along_x, std::function<double(double)> pos,
                     double gap) {
  return [&c, pt, along_x, pos = std::move(pos), gap](const std::vector<Tick>& ticks) {
    double prev_pos = 0.0, prev_half = 0.0;
    bool first = true;
    for (const Tick& t : ticks) {
      if (!t.major || t.label.empty()) continue;
      const cv::Size2d e = Extent(c, t.label, pt);
      const double half = (along_x ? e.width : e.height) / 2.0;
      const double p = pos(t.value);
      if (!first && std::abs(p - prev_pos) < prev_half + half + gap) return false;
      prev_pos = p;
      prev_half = half;
      first = false;
    }
    return true;
  };
}

double WidestLabel(const Canvas& c, const std::vector<Tick>& ticks, double pt) {
  double w = 0.0;
  for (const Tick& t : ticks) {
    if (t.major) w = std::max(w, Extent(c, t.label, pt).width);
  }
  return w;
}

// How far the first/last major label reaches past the ends of an axis of `length` px whose
// ticks are at pos(value) px from its start.
std::pair<double, double> LabelOverhang(const Canvas& c, const std::vector<Tick>& ticks, double pt,
                                        const std::function<double(double)>& pos, double length) {
  double before = 0.0, after = 0.0;
  for (const Tick& t : ticks) {
    if (!t.major || t.label.empty()) continue;
    const double half = Extent(c, t.label, pt).width / 2.0, p = pos(t.value);
    before = std::max(before, half - p);
    after = std::max(after, p + half - length);
  }
  return {before, after};
}

// ---------------------------------------------------------------------------------------------
// Geometry.

// Liang-Barsky: clips the segment a-b to `r`; false if nothing of it is inside.
bool ClipSegment(Vec2& a, Vec2& b, const cv::Rect2d& r) {
  const double dx = b.x() - a.x(), dy = b.y() - a.y();
  const std::array<double, 4> p = {-dx, dx, -dy, dy};
  const std::array<double, 4> q = {a.x() - r.x, r.x + r.width - a.x(), a.y() - r.y,
                                   r.y + r.height - a.y()};
  double t0 = 0.0, t1 = 1.0;
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return false;
      continue;
    }
    const double t = q[i] / p[i];
    if (p[i] < 0.0) {
      if (t > t1) return false;
      t0 = std::max(t0, t);
    } else {
      if (t < t0) return false;
      t1 = std::min(t1, t);
    }
  }
  const Vec2 start = a;
  a = start + Vec2(dx, dy) * t0;
  b = start + Vec2(dx, dy) * t1;
  return true;
}

bool Inside(const Vec2& p, const cv::Rect2d& r) {
  return p.x() >= r.x && p.x() <= r.x + r.width && p.y() >= r.y && p.y() <= r.y + r.height;
}

bool Usable(const Vec2& p) {
  return std::isfinite(p.x()) && std::isfinite(p.y()) && std::abs(p.x()) < 1e300 &&
         std::abs(p.y()) < 1e300;
}

// The whole pixels of `area` (its frame lies on the border pixels).
cv::Rect PixelRect(const cv::Rect2d& area, const cv::Mat& image) {
  const int x0 = static_cast<int>(std::lround(area.x)), y0 = static_cast<int>(std::lround(area.y));
  const int x1 = static_cast<int>(std::lround(area.x + area.width));
  const int y1 = static_cast<int>(std::lround(area.y + area.height));
  return cv::Rect(x0, y0, std::max(0, x1 - x0), std::max(0, y1 - y0)) &
         cv::Rect(0, 0, image.cols, image.rows);
}

// ---------------------------------------------------------------------------------------------
// Common layout of a framed plot: outer margins, title and axis labels, tick labels.

struct Texts {
  double title_pt = kTitlePt, x_label_pt = kAxisLabelPt, y_label_pt = kAxisLabelPt;
  double title_h = 0.0, x_label_h = 0.0, y_label_h = 0.0, tick_h = 0.0;
  double x_tick_h = 0.0;  ///< the x tick labels' height: tick_h, or the widest one drawn upright
};

Texts FitTexts(const Canvas& c, const ImageSize& s, const std::string& title,
               const std::string& x_label, const std::string& y_label) {
  const double w = s.width_px(), h = s.height_px(), m = s.Px(kOuterMarginPt);
  Texts t;
  t.title_pt = FitPt(c, title, kTitlePt, w - 2 * m);
  t.x_label_pt = FitPt(c, x_label, kAxisLabelPt, w - 2 * m);
  t.y_label_pt = FitPt(c, y_label, kAxisLabelPt, h - 2 * m);
  t.title_h = Extent(c, title, t.title_pt).height;
  t.x_label_h = Extent(c, x_label, t.x_label_pt).height;
  t.y_label_h = Extent(c, y_label, t.y_label_pt).height;
  t.tick_h = Extent(c, "0", kTickLabelPt).height;
  t.x_tick_h = t.tick_h;
  return t;
}

// Shrinks the y label to the height of the plot area (and the half tick labels beyond it), so
// that it stays clear of the title and the x label.
void FitYLabel(const Canvas& c, Texts& t, const std::string& label, double area_h) {
  t.y_label_pt = FitPt(c, label, t.y_label_pt, area_h + t.tick_h);
  t.y_label_h = Extent(c, label, t.y_label_pt).height;
}

// Top and bottom margins (pixels) of a plot with these texts.
double TopMargin(const Canvas& c, const Texts& t) {
  const ImageSize& s = c.size();
  return s.Px(kOuterMarginPt) + (t.title_h > 0 ? t.title_h + 2 * s.Px(kGapPt) : 0.0) +
         t.tick_h / 2.0;
}

double BottomMargin(const Canvas& c, const Texts& t) {
  const ImageSize& s = c.size();
  return s.Px(kOuterMarginPt) + (t.x_label_h > 0 ? t.x_label_h + s.Px(kGapPt) : 0.0) + t.x_tick_h +
         s.Px(kTickLenPt) + s.Px(kGapPt);
}

// Left margin for y tick labels up to `widest` px wide.
double LeftMargin(const Canvas& c, const Texts& t, double widest) {
  const ImageSize& s = c.size();
  return s.Px(kOuterMarginPt) + (t.y_label_h > 0 ? t.y_label_h + 2 * s.Px(kGapPt) : 0.0) + widest +
         s.Px(kGapPt) + s.Px(kTickLenPt);
}

cv::Rect2d AreaFromMargins(const ImageSize& s, double left, double top, double right,
                           double bottom) {
  const double l = std::round(left), t = std::round(top), r = std::round(right),
               b = std::round(bottom);
  return cv::Rect2d(l, t, std::max(1.0, s.width_px() - l - r),
                    std::max(1.0, s.height_px() - t - b));
}

// Draws the title, axis labels, frame, ticks and tick labels of a plot.
struct AxesDrawing {
  std::string title, x_label, y_label;
  Texts texts;
  std::vector<Tick> x_ticks, y_ticks;
  bool grid = true;
  bool x_ticks_upright =
      false;  ///< x tick labels read upwards (names too wide to stand side by side)
};

void DrawGrid(Canvas& c, const PlotFrame& f, const AxesDrawing& d) {
  const cv::Rect2d& a = f.area;
  for (const Tick& t : d.x_ticks) {
    if (!t.major) continue;
    const double x = f.ToPixel(t.value, f.y_log ? f.y_min : 0.0).x();
    if (x > a.x + 0.5 && x < a.x + a.width - 0.5) {
      c.Line({x, a.y}, {x, a.y + a.height}, kGrid, kGridWidthPt);
    }
  }
  for (const Tick& t : d.y_ticks) {
    if (!t.major) continue;
    const double y = f.ToPixel(f.x_log ? f.x_min : 0.0, t.value).y();
    if (y > a.y + 0.5 && y < a.y + a.height - 0.5) {
      c.Line({a.x, y}, {a.x + a.width, y}, kGrid, kGridWidthPt);
    }
  }
}

void DrawAxes(Canvas& c, const PlotFrame& f, const AxesDrawing& d) {
  const ImageSize& s = c.size();
  const cv::Rect2d& a = f.area;
  const double w = s.width_px(), h = s.height_px(), m = s.Px(kOuterMarginPt);
  const double gap = s.Px(kGapPt), tick = s.Px(kTickLenPt), minor = s.Px(kMinorTickLenPt);
  c.Rect(a, kAxis, kFrameWidthPt, false);
  const double bottom = a.y + a.height;
  for (const Tick& t : d.x_ticks) {
    const double x = f.ToPixel(t.value, f.y_log ? f.y_min : 0.0).x();
    if (!(x >= a.x - 0.5 && x <= a.x + a.width + 0.5)) continue;
    c.Line({x, bottom}, {x, bottom + (t.major ? tick : minor)}, kAxis, kFrameWidthPt);
    if (t.major && d.x_ticks_upright) {
      c.Text(t.label, {x, bottom + tick + gap}, kTickLabelPt, kBlack, Align::kCenter, VAlign::kTop,
             90.0);
    } else if (t.major) {
      c.Text(t.label, {x, bottom + tick + gap}, kTickLabelPt, kBlack, Align::kCenter, VAlign::kTop);
    }
  }
  const double centering = DigitCentering(c, kTickLabelPt);
  for (const Tick& t : d.y_ticks) {
    const double y = f.ToPixel(f.x_log ? f.x_min : 0.0, t.value).y();
    if (!(y >= a.y - 0.5 && y <= bottom + 0.5)) continue;
    c.Line({a.x, y}, {a.x - (t.major ? tick : minor), y}, kAxis, kFrameWidthPt);
    if (t.major) {
      c.Text(t.label, {a.x - tick - gap, y + centering}, kTickLabelPt, kBlack, Align::kRight,
             VAlign::kMiddle);
    }
  }
  // Title above, x label below the tick labels, y label at the left edge (reading upwards); each
  // centred on the plot area but kept inside the image.
  const auto centre = [&](double at, double length, double lo, double hi) {
    return std::clamp(at, lo + length / 2.0, std::max(lo + length / 2.0, hi - length / 2.0));
  };
  if (!d.title.empty()) {
    const double tw = Extent(c, d.title, d.texts.title_pt).width;
    c.Text(d.title, {centre(a.x + a.width / 2.0, tw, m, w - m), m}, d.texts.title_pt, kBlack,
           Align::kCenter, VAlign::kTop);
  }
  if (!d.x_label.empty()) {
    const double lw = Extent(c, d.x_label, d.texts.x_label_pt).width;
    c.Text(
        d.x_label,
        {centre(a.x + a.width / 2.0, lw, m, w - m), bottom + tick + gap + d.texts.x_tick_h + gap},
        d.texts.x_label_pt, kBlack, Align::kCenter, VAlign::kTop);
  }
  if (!d.y_label.empty()) {
    const double lw = Extent(c, d.y_label, d.texts.y_label_pt).width;
    c.Text(d.y_label, {m, centre(a.y + a.height / 2.0, lw, m, h - m)}, d.texts.y_label_pt, kBlack,
           Align::kLeft, VAlign::kMiddle, 90.0);
  }
}

// ---------------------------------------------------------------------------------------------
// Line plots.

// Transformed (log10 where asked) finite coordinates of the drawable points, for the ranges.
void CollectValues(const LinePlot& plot, std::vector<double>& xs, std::vector<double>& ys) {
  for (const Series& s : plot.series) {
    if (s.x.size() != s.y.size()) {
      throw std::invalid_argument("series '" + s.label + "' has " + std::to_string(s.x.size()) +
                                  " x values but " + std::to_string(s.y.size()) + " y values");
    }
    for (size_t i = 0; i < s.x.size(); ++i) {
      const double tx = Fwd(s.x[i], plot.x.log), ty = Fwd(s.y[i], plot.y.log);
      if (!std::isfinite(tx) || !std::isfinite(ty)) continue;
      xs.push_back(tx);
      ys.push_back(ty);
    }
  }
}

std::vector<Vec2> ToPixels(const PlotFrame& f, const Series& s) {
  std::vector<Vec2> p(s.x.size());
  for (size_t i = 0; i < p.size(); ++i) {
    p[i] = f.ToPixel(s.x[i], s.y[i]);
    if (!Usable(p[i])) p[i] = Vec2(kNaN, kNaN);
  }
  return p;
}

// The visible pieces of a series' line: runs of consecutive drawable points, clipped to `area`.
std::vector<std::vector<Vec2>> VisibleRuns(const std::vector<Vec2>& p, const cv::Rect2d& area) {
  std::vector<std::vector<Vec2>> runs;
  std::vector<Vec2> run;
  const auto finish = [&] {
    if (run.size() >= 2) runs.push_back(std::move(run));
    run = {};
  };
  for (size_t i = 1; i < p.size(); ++i) {
    if (!Usable(p[i - 1]) || !Usable(p[i])) {
      finish();
      continue;
    }
    Vec2 a = p[i - 1], b = p[i];
    if (!ClipSegment(a, b, area)) {
      finish();
      continue;
    }
    if (run.empty() || run.back() != a) {
      finish();
      run.push_back(a);
    }
    run.push_back(b);
    if (b != p[i]) finish();  // left the area
  }
  finish();
  return runs;
}

struct Legend {
  std::vector<size_t> entries;      // indices of the labelled series
  std::vector<std::string> labels;  // their labels, shortened with "..." if too wide
  double pt = kLegendPt;
  double width = 0.0, height = 0.0, row_h = 0.0;
};

// The smallest legend font before labels are shortened instead.
constexpr double kMinLegendPt = 7.0;

// The legend of the labelled series, at most `max_width` px wide (smaller text, then shortened
// labels if needed).
Legend MeasureLegend(const Canvas& c, const LinePlot& plot, double max_width) {
  Legend l;
  const ImageSize& s = c.size();
  std::string widest_label;
  double widest = 0.0;
  for (size_t i = 0; i < plot.series.size(); ++i) {
    if (plot.series[i].label.empty()) continue;
    l.entries.push_back(i);
    l.labels.push_back(plot.series[i].label);
    const double w = Extent(c, plot.series[i].label, kLegendPt).width;
    if (w > widest) {
      widest = w;
      widest_label = plot.series[i].label;
    }
  }
  if (l.entries.empty()) return l;
  const double pad = s.Px(kLegendPadPt);
  const double fixed = 2 * pad + s.Px(kLegendSamplePt) + s.Px(kGapPt) * 1.5;
  const double avail = std::max(s.Px(20.0), max_width - fixed);
  if (widest > avail) {
    l.pt = std::max(kMinLegendPt, FitPt(c, widest_label, kLegendPt, avail));
    widest = 0.0;
    for (std::string& label : l.labels) {
      if (Extent(c, label, l.pt).width > avail) {
        while (label.size() > 1 && Extent(c, label + "...", l.pt).width > avail) label.pop_back();
        while (!label.empty() && label.back() == ' ') label.pop_back();
        label += "...";
      }
      widest = std::max(widest, Extent(c, label, l.pt).width);
    }
  }
  l.row_h = std::max(Extent(c, "Ag", l.pt).height, s.Px(kMarkerPt) + s.Px(2.0)) + s.Px(1.0);
  l.width = fixed + widest;
  l.height = 2 * pad + l.row_h * static_cast<double>(l.entries.size());
  return l;
}

struct LineLayout {
  PlotFrame frame;
  AxesDrawing axes;
  Legend legend;
};

// Consecutive points in the same pixel column reduced to the first, lowest, highest and last
// (in their order): the same pixels drawn, far fewer segments for dense series.
std::vector<Vec2> ColumnReduce(const std::vector<Vec2>& run) {
  if (run.size() <= 4) return run;
  std::vector<Vec2> out;
  size_t begin = 0;
  while (begin < run.size()) {
    const double column = std::floor(run[begin].x());
    size_t end = begin + 1, low = begin, high = begin;
    while (end < run.size() && std::floor(run[end].x()) == column) {
      if (run[end].y() < run[low].y()) low = end;
      if (run[end].y() > run[high].y()) high = end;
      ++end;
    }
    if (end - begin <= 4) {
      out.insert(out.end(), run.begin() + static_cast<long>(begin),
                 run.begin() + static_cast<long>(end));
    } else {
      std::array<size_t, 4> keep = {begin, low, high, end - 1};
      std::sort(keep.begin(), keep.end());
      for (size_t k = 0; k < keep.size(); ++k) {
        if (k == 0 || keep[k] != keep[k - 1]) out.push_back(run[keep[k]]);
      }
    }
    begin = end;
  }
  return out;
}

// A run without the points closer than `min_px` to the last one kept (always keeping its ends):
// sub-pixel detail that only costs drawing time.
std::vector<Vec2> Decimate(const std::vector<Vec2>& run, double min_px) {
  if (run.size() <= 2) return run;
  std::vector<Vec2> out = {run.front()};
  for (size_t i = 1; i + 1 < run.size(); ++i) {
    const Vec2 d = run[i] - out.back();
    if (d.x() * d.x() + d.y() * d.y() >= min_px * min_px) out.push_back(run[i]);
  }
  out.push_back(run.back());
  return out;
}

// The polylines drawn for a series: its visible runs, simplified below the pixel level.
std::vector<std::vector<Vec2>> DrawnRuns(const std::vector<Vec2>& p, const cv::Rect2d& area) {
  std::vector<std::vector<Vec2>> runs = VisibleRuns(p, area);
  for (auto& run : runs) run = Decimate(ColumnReduce(run), 0.5);
  return runs;
}

// Which cells (of `cell` px) of the plot area hold data: drawable points and the visible lines.
class Occupancy {
 public:
  Occupancy(const cv::Rect2d& area, double cell)
      : area_(area),
        cell_(std::max(1.0, cell)),
        cols_(static_cast<int>(area.width / cell_) + 1),
        rows_(static_cast<int>(area.height / cell_) + 1),
        used_(static_cast<size_t>(cols_) * static_cast<size_t>(rows_), false) {}

  void Mark(const Vec2& p) {
    if (!Inside(p, area_)) return;
    const int col = std::min(cols_ - 1, static_cast<int>((p.x() - area_.x) / cell_));
    const int row = std::min(rows_ - 1, static_cast<int>((p.y() - area_.y) / cell_));
    used_[static_cast<size_t>(row) * static_cast<size_t>(cols_) + static_cast<size_t>(col)] = true;
  }

  void MarkSegment(const Vec2& a, const Vec2& b) {
    const Vec2 d = b - a;
    const int steps =
        std::min(100000, static_cast<int>(std::hypot(d.x(), d.y()) / (cell_ / 2)) + 1);
    for (int k = 0; k <= steps; ++k) Mark(a + d * (static_cast<double>(k) / steps));
  }

  // Cells with data whose centre is in `r`.
  size_t CountIn(const cv::Rect2d& r) const {
    size_t n = 0;
    for (int row = 0; row < rows_; ++row) {
      for (int col = 0; col < cols_; ++col) {
        const Vec2 centre(area_.x + (col + 0.5) * cell_, area_.y + (row + 0.5) * cell_);
        if (used_[static_cast<size_t>(row) * static_cast<size_t>(cols_) +
                  static_cast<size_t>(col)] &&
            Inside(centre, r)) {
          ++n;
        }
      }
    }
    return n;
  }

 private:
  cv::Rect2d area_;
  double cell_;
  int cols_, rows_;
  std::vector<bool> used_;
};

Occupancy DataOccupancy(const LinePlot& plot, const PlotFrame& f, double cell) {
  Occupancy grid(f.area, cell);
  for (const Series& s : plot.series) {
    const std::vector<Vec2> p = ToPixels(f, s);
    for (const Vec2& q : p) {
      if (Usable(q)) grid.Mark(q);
    }
    if (!s.line) continue;
    for (const auto& run : DrawnRuns(p, f.area)) {
      for (size_t i = 1; i < run.size(); ++i) grid.MarkSegment(run[i - 1], run[i]);
    }
  }
  return grid;
}

// `c` measures text (its DPI is that of `s`, its size need not be).
LineLayout DoLayoutLinePlot(const LinePlot& plot, const Canvas& c, const ImageSize& s,
                            LegendPlace place) {
  const double width = s.width_px(), height = s.height_px(), m = s.Px(kOuterMarginPt);
  LineLayout out;
  out.axes.title = plot.title;
  out.axes.x_label = plot.x.label;
  out.axes.y_label = plot.y.label;
  out.axes.texts = FitTexts(c, s, plot.title, plot.x.label, plot.y.label);
  const Texts& t = out.axes.texts;

  std::vector<double> xs, ys;
  CollectValues(plot, xs, ys);
  const Range xr = AxisRange(xs, plot.x, plot.x.log), yr = AxisRange(ys, plot.y, plot.y.log);

  const double top = TopMargin(c, t), bottom = BottomMargin(c, t);
  const double area_h = std::max(1.0, height - top - bottom);
  FitYLabel(c, out.axes.texts, plot.y.label, area_h);
  const auto y_pos = [&](double v) {
    return (Fwd(v, plot.y.log) - yr.lo) / (yr.hi - yr.lo) * area_h;
  };
  out.axes.y_ticks =
      Ticks(yr, plot.y.log, 8, SpacedLabels(c, kTickLabelPt, false, y_pos, s.Px(3.0)));
  double left = LeftMargin(c, t, WidestLabel(c, out.axes.y_ticks, kTickLabelPt));
  double right = m;
  // Outside, the legend takes at most 30% of the width; inside, it must fit the plot area.
  const bool outside = place == LegendPlace::kOutsideRight;
  out.legend = MeasureLegend(c, plot, outside ? 0.3 * width : kInf);
  if (outside && !out.legend.entries.empty()) right += out.legend.width + s.Px(kLegendInsetPt);
  const double left0 = left, right0 = right;
  for (int pass = 0; pass < 3; ++pass) {
    const double area_w = std::max(1.0, width - left - right);
    const auto x_pos = [&](double v) {
      return (Fwd(v, plot.x.log) - xr.lo) / (xr.hi - xr.lo) * area_w;
    };
    out.axes.x_ticks =
        Ticks(xr, plot.x.log, 8, SpacedLabels(c, kTickLabelPt, true, x_pos, s.Px(6.0)));
    const auto [before, after] = LabelOverhang(c, out.axes.x_ticks, kTickLabelPt, x_pos, area_w);
    const double new_left = std::max(left0, m + before), new_right = std::max(right0, m + after);
    if (new_left == left && new_right == right) break;
    left = new_left;
    right = new_right;
  }
  PlotFrame& f = out.frame;
  f.area = AreaFromMargins(s, left, top, right, bottom);
  f.x_log = plot.x.log;
  f.y_log = plot.y.log;
  f.x_min = Inv(xr.lo, f.x_log);
  f.x_max = Inv(xr.hi, f.x_log);
  f.y_min = Inv(yr.lo, f.y_log);
  f.y_max = Inv(yr.hi, f.y_log);

  if (out.legend.entries.empty()) return out;
  const double lw = out.legend.width, lh = out.legend.height;
  const cv::Rect2d& a = f.area;
  if (outside) {
    f.legend = cv::Rect2d(a.x + a.width + s.Px(kLegendInsetPt), a.y, lw, lh);
    return out;
  }
  const double inset = s.Px(kLegendInsetPt);
  if (lw > a.width - 2 * inset || lh > a.height - 2 * inset) {
    return DoLayoutLinePlot(plot, c, s, LegendPlace::kOutsideRight);  // does not fit inside
  }
  const double l = a.x + inset, r = a.x + a.width - inset - lw;
  const double tp = a.y + inset, bt = a.y + a.height - inset - lh;
  const auto corner = [&](LegendPlace p) {
    switch (p) {
      case LegendPlace::kUpperLeft:
        return cv::Rect2d(l, tp, lw, lh);
      case LegendPlace::kLowerRight:
        return cv::Rect2d(r, bt, lw, lh);
      case LegendPlace::kLowerLeft:
        return cv::Rect2d(l, bt, lw, lh);
      default:
        return cv::Rect2d(r, tp, lw, lh);
    }
  };
  if (place != LegendPlace::kBest) {
    f.legend = corner(place);
    return out;
  }
  const Occupancy data = DataOccupancy(plot, f, s.Px(3.0));
  size_t best = std::numeric_limits<size_t>::max();
  for (LegendPlace p : {LegendPlace::kUpperRight, LegendPlace::kUpperLeft, LegendPlace::kLowerRight,
                        LegendPlace::kLowerLeft}) {
    const cv::Rect2d r = corner(p);
    const cv::Rect2d margin(r.x - inset / 2, r.y - inset / 2, r.width + inset, r.height + inset);
    const size_t n = data.CountIn(margin);
    if (n < best) {
      best = n;
      f.legend = r;
    }
  }
  // A big legend that would hide data anyway goes outside.
  if (best > 0 && (lw > 0.4 * a.width || lh > 0.4 * a.height)) {
    return DoLayoutLinePlot(plot, c, s, LegendPlace::kOutsideRight);
  }
  return out;
}

void DrawSeries(Canvas& c, const PlotFrame& f, const Series& s, size_t index) {
  const Color color = s.color.value_or(PaletteColor(index));
  const std::vector<Vec2> p = ToPixels(f, s);
  if (s.line) {
    for (const auto& run : DrawnRuns(p, f.area)) c.Polyline(run, color, s.line_width_pt, s.dashed);
  }
  if (!s.markers) return;
  const Marker marker = s.marker.value_or(PaletteMarker(index));
  if (marker == Marker::kNone) return;
  const size_t drawable = static_cast<size_t>(
      std::count_if(p.begin(), p.end(), [](const Vec2& q) { return Usable(q); }));
  // Markers on a line are thinned so dense series stay readable; a scatter shows every point.
  const size_t stride =
      s.line ? std::max<size_t>(1, (drawable + kMaxMarkersPerSeries - 1) / kMaxMarkersPerSeries)
             : 1;
  size_t k = 0;
  for (const Vec2& q : p) {
    if (!Usable(q)) continue;
    if (k++ % stride == 0 && Inside(q, f.area)) c.DrawMarker(q, marker, color, kMarkerPt);
  }
}

void DrawLegend(Canvas& c, const LinePlot& plot, const Legend& l, const cv::Rect2d& box) {
  if (l.entries.empty()) return;
  const ImageSize& s = c.size();
  c.Rect(box, kWhite, 0.5, true);
  c.Rect(box, kLegendBorder, 0.5, false);
  const double pad = s.Px(kLegendPadPt), sample = s.Px(kLegendSamplePt);
  const double centering = DigitCentering(c, l.pt);
  for (size_t row = 0; row < l.entries.size(); ++row) {
    const size_t i = l.entries[row];
    const Series& ser = plot.series[i];
    const Color color = ser.color.value_or(PaletteColor(i));
    const double y = box.y + pad + l.row_h * (static_cast<double>(row) + 0.5);
    const double x0 = box.x + pad;
    if (ser.line) {
      c.Line({x0, y}, {x0 + sample, y}, color, ser.line_width_pt, ser.dashed);
    }
    const Marker marker = ser.marker.value_or(PaletteMarker(i));
    if (ser.markers && marker != Marker::kNone) {
      c.DrawMarker({x0 + sample / 2.0, y}, marker, color, kMarkerPt);
    }
    c.Text(l.labels[row], {x0 + sample + s.Px(kGapPt) * 1.5, y + centering}, l.pt, kBlack,
           Align::kLeft, VAlign::kMiddle);
  }
}

// ---------------------------------------------------------------------------------------------
// Heat maps.

// Cell edges around ascending centres: midpoints, the outer ones half a spacing out.
std::vector<double> CellEdges(const std::vector<double>& centres) {
  const size_t n = centres.size();
  std::vector<double> e;
  if (n == 0) return e;
  if (n == 1) return {centres[0] - 0.5, centres[0] + 0.5};
  e.push_back(centres[0] - (centres[1] - centres[0]) / 2.0);
  for (size_t i = 1; i < n; ++i) e.push_back((centres[i - 1] + centres[i]) / 2.0);
  e.push_back(centres[n - 1] + (centres[n - 1] - centres[n - 2]) / 2.0);
  return e;
}

Range CellRange(const std::vector<double>& edges, const AxisSpec& spec) {
  Range r;
  if (!edges.empty()) {
    r.lo = edges.front();
    r.hi = edges.back();
  }
  if (spec.min && std::isfinite(*spec.min)) r.lo = *spec.min;
  if (spec.max && std::isfinite(*spec.max)) r.hi = *spec.max;
  if (r.lo > r.hi) std::swap(r.lo, r.hi);
  if (!(r.hi > r.lo)) {
    r.lo -= 0.5;
    r.hi += 0.5;
  }
  return r;
}

// Ticks at the cell centres, every k-th labelled with k as small as keeps the labels apart.
std::vector<Tick> CentreTicks(const std::vector<double>& centres, Range r, const TickFit& fits) {
  std::vector<double> shown;
  for (double v : centres) {
    if (v >= r.lo - 1e-12 * std::abs(r.lo) && v <= r.hi + 1e-12 * std::abs(r.hi)) {
      shown.push_back(v);
    }
  }
  std::vector<Tick> ticks;
  ticks.reserve(shown.size());
  for (double v : shown) ticks.push_back({v, "", true});
  LabelLinear(ticks);
  if (shown.size() <= 1 || fits(ticks)) return ticks;
  // Crowded: label the centres at multiples of a nice step, if there are at least two...
  double spacing = kInf;
  for (size_t i = 1; i < shown.size(); ++i) spacing = std::min(spacing, shown[i] - shown[i - 1]);
  const double span = shown.back() - shown.front(), tolerance = 1e-6 * spacing;
  const int e0 = static_cast<int>(std::floor(std::log10(std::max(spacing, 1e-300))));
  bool too_few = false;
  for (int e = e0;
       !too_few && e <= e0 + static_cast<int>(std::ceil(std::log10(span / spacing))) + 1; ++e) {
    for (double mult : {1.0, 2.0, 5.0}) {
      const double step = mult * std::pow(10.0, e);
      if (step < spacing * (1 - 1e-9)) continue;
      for (Tick& t : ticks) {
        t.major = std::abs(t.value - std::round(t.value / step) * step) <= tolerance;
      }
      LabelLinear(ticks);
      if (Majors(ticks) < 2) {
        too_few = true;
        break;
      }
      if (fits(ticks)) return ticks;
    }
  }
  // ... else every k-th centre.
  for (size_t stride : {2, 3, 4, 5, 10, 20, 25, 50, 100, 200, 500, 1000}) {
    for (size_t i = 0; i < ticks.size(); ++i) ticks[i].major = i % stride == 0;
    LabelLinear(ticks);
    if (fits(ticks) || Majors(ticks) <= 1) break;
  }
  return ticks;
}

// Unlabelled ticks at cell centres only where the cells are at least 4 pt apart.
void DropDenseMinors(std::vector<Tick>& ticks, double length_px, double min_px) {
  if (ticks.empty() || length_px / static_cast<double>(ticks.size()) >= min_px) return;
  ticks.erase(std::remove_if(ticks.begin(), ticks.end(), [](const Tick& t) { return !t.major; }),
              ticks.end());
}

struct HeatLayout {
  PlotFrame frame;
  AxesDrawing axes;
  std::vector<Tick> z_ticks;
  double z_lo = 0.0, z_hi = 1.0, z_label_pt = kAxisLabelPt;
  double z_label_x = 0.0;
  double category_row_h = 0.0;  // categorical maps: the height of a legend row
};

double WidestCategory(const Canvas& c, const HeatMap& map) {
  double w = 0.0;
  for (const HeatCategory& k : map.categories) {
    w = std::max(w, Extent(c, k.label, kTickLabelPt).width);
  }
  return w;
}

void CheckHeatMap(const HeatMap& map) {
  if (map.z.size() != map.xs.size() * map.ys.size()) {
    throw std::invalid_argument("heat map '" + map.title + "' has " + std::to_string(map.z.size()) +
                                " z values for " + std::to_string(map.ys.size()) + " x " +
                                std::to_string(map.xs.size()) + " cells");
  }
  const auto check_names = [&](const std::vector<std::string>& names,
                               const std::vector<double>& centres, const char* axis) {
    if (names.empty()) return;
    bool counting = names.size() == centres.size();
    for (size_t i = 0; counting && i < centres.size(); ++i) {
      counting = centres[i] == static_cast<double>(i);
    }
    if (!counting) {
      throw std::invalid_argument("heat map '" + map.title + "' names its " + axis + " cells (" +
                                  std::to_string(names.size()) +
                                  " names) but their centres are not 0, 1, ..., n - 1");
    }
  };
  check_names(map.x_names, map.xs, "x");
  check_names(map.y_names, map.ys, "y");
}

// The ticks of a heat map's axis: its names where it has them (every one labelled), else the
// cell centres' numbers (CentreTicks).
std::vector<Tick> HeatTicks(const std::vector<double>& centres,
                            const std::vector<std::string>& names, Range r, const TickFit& fits) {
  if (names.empty()) return CentreTicks(centres, r, fits);
  std::vector<Tick> ticks;
  ticks.reserve(names.size());
  for (size_t i = 0; i < names.size(); ++i) ticks.push_back({centres[i], names[i], true});
  return ticks;
}

// A cell's value as its annotation: 3 significant digits, trailing zeros kept (1.00, 0.0500);
// a whole number below a million as it is (36).
std::string CellText(double z) {
  char buf[32];
  // A count (a whole number, as a query's count(*) gives) as it is.
  if (z == std::floor(z) && std::abs(z) < 1e6) {
    std::snprintf(buf, sizeof buf, "%.0f", z);
    return buf;
  }
  std::snprintf(buf, sizeof buf, "%#.3g", z);
  std::string s = buf;
  if (s.find('e') == std::string::npos && s.back() == '.') s.pop_back();
  return s;
}

// The value of every cell of a map of numbers, centred in it, at the tick labels' size or, where
// that is too wide, down to 60 % of it; left out where it does not fit even then.
void AnnotateCells(Canvas& c, const HeatMap& map, const PlotFrame& f, double z_lo, double z_hi,
                   const std::vector<double>& x_edges, const std::vector<double>& y_edges) {
  const double pad = c.size().Px(1.5);
  for (size_t iy = 0; iy < map.ys.size(); ++iy) {
    for (size_t ix = 0; ix < map.xs.size(); ++ix) {
      const double z = map.z[iy * map.xs.size() + ix];
      if (!std::isfinite(z)) continue;
      const Vec2 lo = f.ToPixel(std::max(x_edges[ix], f.x_min), std::max(y_edges[iy], f.y_min));
      const Vec2 hi =
          f.ToPixel(std::min(x_edges[ix + 1], f.x_max), std::min(y_edges[iy + 1], f.y_max));
      const double w = hi.x() - lo.x() - 2 * pad, h = lo.y() - hi.y() - 2 * pad;
      if (w <= 0 || h <= 0) continue;
      const std::string text = CellText(z);
      double pt = kTickLabelPt;
      while (pt >= 0.6 * kTickLabelPt &&
             (Extent(c, text, pt).width > w || Extent(c, text, pt).height > h)) {
        pt -= 0.05 * kTickLabelPt;
      }
      if (pt < 0.6 * kTickLabelPt) continue;
      const double t = std::clamp((z - z_lo) / (z_hi - z_lo), 0.0, 1.0);
      // Viridis is dark below about 0.55 of its range and light above.
      const Color ink = t < 0.55 ? kWhite : kBlack;
      c.Text(text, {(lo.x() + hi.x()) / 2.0, (lo.y() + hi.y()) / 2.0 + DigitCentering(c, pt)}, pt,
             ink, Align::kCenter, VAlign::kMiddle);
    }
  }
}

// `upright`: the x tick labels read upwards (for names that do not fit side by side).
HeatLayout DoLayoutHeatMap(const HeatMap& map, const Canvas& c, const ImageSize& s, bool upright) {
  const double width = s.width_px(), height = s.height_px(), m = s.Px(kOuterMarginPt);
  const double gap = s.Px(kGapPt), tick = s.Px(kTickLenPt);
  HeatLayout out;
  out.axes.title = map.title;
  out.axes.x_label = map.x.label;
  out.axes.y_label = map.y.label;
  out.axes.grid = false;
  out.axes.texts = FitTexts(c, s, map.title, map.x.label, map.y.label);
  out.axes.x_ticks_upright = upright;
  if (upright) {
    double widest = 0.0;
    for (const std::string& name : map.x_names) {
      widest = std::max(widest, Extent(c, name, kTickLabelPt).width);
    }
    out.axes.texts.x_tick_h = widest;
  }
  const Texts& t = out.axes.texts;
  std::tie(out.z_lo, out.z_hi) = HeatMapRange(map);

  const std::vector<double> x_edges = CellEdges(map.xs), y_edges = CellEdges(map.ys);
  const Range xr = CellRange(x_edges, map.x), yr = CellRange(y_edges, map.y);
  const double top = TopMargin(c, t), bottom = BottomMargin(c, t);
  const double area_h = std::max(1.0, height - top - bottom);
  FitYLabel(c, out.axes.texts, map.y.label, area_h);
  out.z_label_pt = FitPt(c, map.z_label, kAxisLabelPt, area_h + t.tick_h);
  const double z_label_h = Extent(c, map.z_label, out.z_label_pt).height;
  const auto y_pos = [&](double v) { return (v - yr.lo) / (yr.hi - yr.lo) * area_h; };
  out.axes.y_ticks =
      HeatTicks(map.ys, map.y_names, yr, SpacedLabels(c, kTickLabelPt, false, y_pos, s.Px(2.0)));
  const bool categorical = !map.categories.empty();
  const auto z_pos = [&](double v) { return (v - out.z_lo) / (out.z_hi - out.z_lo) * area_h; };
  if (!categorical) {
    out.z_ticks =
        LinearTicks(out.z_lo, out.z_hi, 8, SpacedLabels(c, kTickLabelPt, false, z_pos, s.Px(3.0)));
  }
  // A categorical map's legend: one row per category, a swatch and its label.
  const double z_widest =
      categorical ? WidestCategory(c, map) : WidestLabel(c, out.z_ticks, kTickLabelPt);
  out.category_row_h = Extent(c, "0", kTickLabelPt).height + s.Px(2.0);
  double left = LeftMargin(c, t, WidestLabel(c, out.axes.y_ticks, kTickLabelPt));
  double right = m + (z_label_h > 0 ? z_label_h + gap : 0.0) + z_widest + gap + tick +
                 s.Px(kColorBarWidthPt) + s.Px(kColorBarGapPt);
  const double left0 = left, right0 = right;
  for (int pass = 0; pass < 3; ++pass) {
    const double area_w = std::max(1.0, width - left - right);
    const auto x_pos = [&](double v) { return (v - xr.lo) / (xr.hi - xr.lo) * area_w; };
    out.axes.x_ticks =
        HeatTicks(map.xs, map.x_names, xr, SpacedLabels(c, kTickLabelPt, true, x_pos, s.Px(6.0)));
    const auto [before, after] =
        upright ? std::pair(t.tick_h / 2.0, t.tick_h / 2.0)
                : LabelOverhang(c, out.axes.x_ticks, kTickLabelPt, x_pos, area_w);
    // The colour bar's gap takes the last label's overhang.
    const double new_left = std::max(left0, m + before);
    const double new_right = std::max(right0, right0 - s.Px(kColorBarGapPt) + after + gap);
    if (new_left == left && new_right == right) break;
    left = new_left;
    right = new_right;
  }
  PlotFrame& f = out.frame;
  f.area = AreaFromMargins(s, left, top, right, bottom);
  DropDenseMinors(out.axes.x_ticks, f.area.width, s.Px(4.0));
  DropDenseMinors(out.axes.y_ticks, f.area.height, s.Px(4.0));
  f.x_min = xr.lo;
  f.x_max = xr.hi;
  f.y_min = yr.lo;
  f.y_max = yr.hi;
  const cv::Rect2d& a = f.area;
  const double bar_x = a.x + a.width + std::round(right - right0 + s.Px(kColorBarGapPt));
  const double bar_h =
      categorical
          ? std::min(a.height, out.category_row_h * static_cast<double>(map.categories.size()))
          : a.height;
  f.color_bar = cv::Rect2d(bar_x, a.y, std::round(s.Px(kColorBarWidthPt)), bar_h);
  out.z_label_x = bar_x + f.color_bar.width + tick + gap + z_widest + gap;
  return out;
}

// A heat map's layout: its x names side by side where they fit with room between them, else
// reading upwards.
HeatLayout DoLayoutHeatMap(const HeatMap& map, const Canvas& c, const ImageSize& s) {
  CheckHeatMap(map);
  HeatLayout flat = DoLayoutHeatMap(map, c, s, false);
  if (map.x_names.size() < 2) return flat;
  const double pitch =
      flat.frame.area.width * (map.xs[1] - map.xs[0]) / (flat.frame.x_max - flat.frame.x_min);
  double need = 0.0;
  for (size_t i = 1; i < map.x_names.size(); ++i) {
    need = std::max(need, (Extent(c, map.x_names[i - 1], kTickLabelPt).width +
                           Extent(c, map.x_names[i], kTickLabelPt).width) /
                                  2.0 +
                              s.Px(6.0));
  }
  return need <= pitch ? flat : DoLayoutHeatMap(map, c, s, true);
}

// The legend of a categorical map: a swatch per category, top down, with its label beside it.
void DrawCategoryLegend(Canvas& c, const HeatMap& map, const HeatLayout& l) {
  const ImageSize& s = c.size();
  const cv::Rect2d& bar = l.frame.color_bar;
  const double tick = s.Px(kTickLenPt), gap = s.Px(kGapPt);
  const double centering = DigitCentering(c, kTickLabelPt);
  const double inset = std::max(1.0, s.Px(1.0));
  for (size_t i = 0; i < map.categories.size(); ++i) {
    const double top = bar.y + l.category_row_h * static_cast<double>(i);
    if (top + l.category_row_h > bar.y + bar.height + 0.5) break;  // no room for more rows
    const cv::Rect2d swatch(bar.x, top + inset, bar.width, l.category_row_h - 2 * inset);
    c.Rect(swatch, map.categories[i].color, kFrameWidthPt, true);
    c.Rect(swatch, kAxis, kFrameWidthPt, false);
    c.Text(map.categories[i].label,
           {bar.x + bar.width + tick + gap, top + l.category_row_h / 2.0 + centering}, kTickLabelPt,
           kBlack, Align::kLeft, VAlign::kMiddle);
  }
}

void DrawColorBar(Canvas& c, const HeatLayout& l) {
  const ImageSize& s = c.size();
  c.FillGradient(PixelRect(l.frame.color_bar, c.image()), ViridisStops());
  c.Rect(l.frame.color_bar, kAxis, kFrameWidthPt, false);
  const double tick = s.Px(kTickLenPt), gap = s.Px(kGapPt);
  const double right = l.frame.color_bar.x + l.frame.color_bar.width;
  const double bottom = l.frame.color_bar.y + l.frame.color_bar.height;
  const double centering = DigitCentering(c, kTickLabelPt);
  for (const Tick& t : l.z_ticks) {
    const double y = bottom - (t.value - l.z_lo) / (l.z_hi - l.z_lo) * l.frame.color_bar.height;
    c.Line({right, y}, {right + tick, y}, kAxis, kFrameWidthPt);
    c.Text(t.label, {right + tick + gap, y + centering}, kTickLabelPt, kBlack, Align::kLeft,
           VAlign::kMiddle);
  }
}

}  // namespace

// -----------------------------------------------------------------------------------------------

std::string FormatTickLabel(double v, bool exponent) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (v == 0.0) return "0";
  const auto reads_back = [v](const char* text) {
    return std::abs(std::strtod(text, nullptr) - v) <= 1e-9 * std::abs(v);
  };
  const auto strip_zeros = [](std::string s) {
    if (s.find('.') == std::string::npos) return s;
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
    return s;
  };
  char buf[64];
  if (!exponent) {
    for (int d = 0; d <= 12; ++d) {
      std::snprintf(buf, sizeof buf, "%.*f", d, v);
      if (reads_back(buf)) break;
    }
    std::string s = strip_zeros(buf);
    return s == "-0" ? "0" : s;
  }
  for (int d = 0; d <= 12; ++d) {
    std::snprintf(buf, sizeof buf, "%.*e", d, v);
    if (reads_back(buf)) break;
  }
  const std::string s = buf;
  const size_t e = s.find('e');
  return strip_zeros(s.substr(0, e)) + "e" + std::to_string(std::atoi(s.c_str() + e + 1));
}

std::vector<Tick> AxisTicks(double lo, double hi, bool log, int max_major) {
  const TickFit any = [](const std::vector<Tick>&) { return true; };
  if (log) return LogTicks(lo, hi, max_major, any);
  return LinearTicks(lo, hi, max_major, any);
}

Vec2 PlotFrame::ToPixel(double x, double y) const {
  const double tx = Fwd(x, x_log), ty = Fwd(y, y_log);
  const double x0 = Fwd(x_min, x_log), x1 = Fwd(x_max, x_log);
  const double y0 = Fwd(y_min, y_log), y1 = Fwd(y_max, y_log);
  return Vec2(area.x + (tx - x0) / (x1 - x0) * area.width,
              area.y + area.height - (ty - y0) / (y1 - y0) * area.height);
}

PlotFrame LayoutLinePlot(const LinePlot& plot, const ImageSize& size) {
  return DoLayoutLinePlot(plot, MeasureCanvas(size), size, plot.legend).frame;
}

Canvas RenderLinePlot(const LinePlot& plot, const ImageSize& size) {
  Canvas c(size);
  const LineLayout l = DoLayoutLinePlot(plot, c, size, plot.legend);
  const PlotFrame& f = l.frame;
  DrawGrid(c, f, l.axes);
  // Series are clipped segment by segment; what their stroke width puts past the frame is cut off
  // by the canvas's clip to the area.
  c.BeginClip(PixelRect(f.area, c.image()));
  for (size_t i = 0; i < plot.series.size(); ++i) DrawSeries(c, f, plot.series[i], i);
  c.EndClip();
  DrawAxes(c, f, l.axes);
  DrawLegend(c, plot, l.legend, f.legend);
  return c;
}

std::pair<double, double> HeatMapRange(const HeatMap& map) {
  double lo = kInf, hi = -kInf;
  for (double v : map.z) {
    if (!std::isfinite(v)) continue;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  if (lo > hi) {
    lo = 0.0;
    hi = 1.0;
  }
  if (map.z_min && std::isfinite(*map.z_min)) lo = *map.z_min;
  if (map.z_max && std::isfinite(*map.z_max)) hi = *map.z_max;
  if (lo > hi) std::swap(lo, hi);
  if (!(hi > lo)) {
    const double half = lo != 0.0 ? std::abs(lo) * 0.1 : 0.5;
    lo -= half;
    hi += half;
  }
  return {lo, hi};
}

PlotFrame LayoutHeatMap(const HeatMap& map, const ImageSize& size) {
  return DoLayoutHeatMap(map, MeasureCanvas(size), size).frame;
}

Canvas RenderHeatMap(const HeatMap& map, const ImageSize& size) {
  Canvas c(size);
  const HeatLayout l = DoLayoutHeatMap(map, c, size);
  const PlotFrame& f = l.frame;
  const cv::Rect inner = PixelRect(f.area, c.image());
  const std::vector<double> x_edges = CellEdges(map.xs), y_edges = CellEdges(map.ys);
  const bool categorical = !map.categories.empty();
  const auto px = [&](double x) {
    return static_cast<int>(std::lround(f.ToPixel(x, f.y_min).x()));
  };
  const auto py = [&](double y) {
    return static_cast<int>(std::lround(f.ToPixel(f.x_min, y).y()));
  };
  for (size_t iy = 0; iy < map.ys.size(); ++iy) {
    const int top = py(y_edges[iy + 1]), bottom = py(y_edges[iy]);
    for (size_t ix = 0; ix < map.xs.size(); ++ix) {
      const int left = px(x_edges[ix]), right = px(x_edges[ix + 1]);
      const cv::Rect cell = cv::Rect(left, top, right - left, bottom - top) & inner;
      if (cell.empty()) continue;
      const double z = map.z[iy * map.xs.size() + ix];
      const bool known_category =
          z >= 0.0 && z < static_cast<double>(map.categories.size()) && z == std::floor(z);
      if (std::isnan(z) || (categorical && !known_category)) {
        c.Hatch(cell, kMissingFill, kMissingHatch, c.size().Px(4.0));
      } else if (categorical) {
        c.FillPixels(cell, map.categories[static_cast<size_t>(z)].color);
      } else {
        c.FillPixels(cell, Viridis((z - l.z_lo) / (l.z_hi - l.z_lo)));
      }
    }
  }
  if (map.annotate && !categorical) AnnotateCells(c, map, f, l.z_lo, l.z_hi, x_edges, y_edges);
  DrawAxes(c, f, l.axes);
  if (categorical) {
    DrawCategoryLegend(c, map, l);
  } else {
    DrawColorBar(c, l);
  }
  if (!map.z_label.empty()) {
    const double lw = Extent(c, map.z_label, l.z_label_pt).width;
    const double m = c.size().Px(kOuterMarginPt), h = c.size().height_px();
    const double y = std::clamp(f.area.y + f.area.height / 2.0, m + lw / 2.0,
                                std::max(m + lw / 2.0, h - m - lw / 2.0));
    c.Text(map.z_label, {l.z_label_x, y}, l.z_label_pt, kBlack, Align::kLeft, VAlign::kMiddle,
           90.0);
  }
  return c;
}

std::vector<Color> DistinctColors(size_t n) {
  if (n <= Palette().size()) return {Palette().begin(), Palette().begin() + static_cast<long>(n)};
  // Paul Tol's "muted" scheme, without its pale grey for bad data.
  static const std::vector<Color> kMuted = {
      {204, 102, 119}, {51, 34, 136},  {221, 204, 119}, {17, 119, 51},  {136, 204, 238},
      {136, 34, 85},   {68, 170, 153}, {153, 153, 51},  {170, 68, 153},
  };
  if (n <= kMuted.size()) return {kMuted.begin(), kMuted.begin() + static_cast<long>(n)};
  // Evenly spaced hues, alternately bright and dark so that neighbours differ in lightness too.
  std::vector<Color> colors;
  colors.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    const double hue = 360.0 * static_cast<double>(i) / static_cast<double>(n);
    const double value = i % 2 == 0 ? 0.85 : 0.55, saturation = 0.8;
    const double chroma = value * saturation, h = hue / 60.0;
    const double x = chroma * (1.0 - std::abs(std::fmod(h, 2.0) - 1.0)), m = value - chroma;
    double r = 0, g = 0, b = 0;
    if (h < 1) {
      r = chroma, g = x;
    } else if (h < 2) {
      r = x, g = chroma;
    } else if (h < 3) {
      g = chroma, b = x;
    } else if (h < 4) {
      g = x, b = chroma;
    } else if (h < 5) {
      r = x, b = chroma;
    } else {
      r = chroma, b = x;
    }
    const auto byte = [m](double v) { return static_cast<uint8_t>(std::lround(255.0 * (v + m))); };
    colors.push_back({byte(r), byte(g), byte(b)});
  }
  return colors;
}

const std::vector<Color>& ViridisStops() {
  // matplotlib's viridis at t = 0, 1/9, ..., 1.
  static const std::vector<Color> kStops = {
      {68, 1, 84},    {72, 40, 120},  {62, 73, 137},  {49, 104, 142}, {38, 130, 142},
      {31, 158, 137}, {53, 183, 121}, {110, 206, 88}, {181, 222, 43}, {253, 231, 37}};
  return kStops;
}

Color Viridis(double t) {
  return Interpolate(ViridisStops(), t);
}

Canvas RenderMessage(const std::string& title, const std::string& message, const ImageSize& size) {
  Canvas c(size);
  LinePlot empty;
  empty.title = title;
  const LineLayout l = DoLayoutLinePlot(empty, c, size, LegendPlace::kBest);
  AxesDrawing axes = l.axes;
  axes.x_ticks.clear();
  axes.y_ticks.clear();
  DrawAxes(c, l.frame, axes);
  const cv::Rect2d& a = l.frame.area;
  const double pt = FitPt(c, message, kAxisLabelPt, a.width - 2 * c.size().Px(kLegendPadPt));
  c.Text(message, {a.x + a.width / 2.0, a.y + a.height / 2.0}, pt, kMessage, Align::kCenter,
         VAlign::kMiddle);
  return c;
}

}  // namespace ladder::reports
