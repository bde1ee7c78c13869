// A small, general plotting layer on the Canvas: line plots of x/y series (linear or log axes,
// gaps at non-finite points, a legend placed away from the data), heat maps on a viridis scale
// with a colour bar or of categories with a legend, and a placeholder figure for missing data.
// Everything is laid out from text sizes in points, so figures stay legible and unclipped at any
// reasonable size and DPI.
#ifndef LADDER_REPORTS_PLOT_H_
#define LADDER_REPORTS_PLOT_H_

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "canvas.h"

namespace ladder::reports {

/// Font sizes and lengths of the plots, in points (they scale with the DPI).
inline constexpr double kTitlePt = 13.0;
inline constexpr double kAxisLabelPt = 11.0;
inline constexpr double kTickLabelPt = 9.0;
inline constexpr double kLegendPt = 9.0;
inline constexpr double kMarkerPt = 5.0;
/// At most about this many markers are drawn on a series' line (dense series are thinned).
inline constexpr size_t kMaxMarkersPerSeries = 30;

struct AxisSpec {
  std::string label;
  bool log = false;                ///< log10 axis (non-positive values are skipped, not drawn)
  std::optional<double> min, max;  ///< fixed range; otherwise from the data with a small margin
};

struct Series {
  std::string label;                          ///< legend text ("" = not in the legend)
  std::vector<double> x, y;                   ///< same length; NaN/inf points break the line (gap)
  std::optional<Color> color = std::nullopt;  ///< default PaletteColor(index of the series)
  std::optional<Marker> marker = std::nullopt;  ///< default PaletteMarker(index) (with markers)
  double line_width_pt = 1.5;
  bool dashed = false;
  bool line = true;  ///< draw the connecting line
  /// Draw markers: on a line, thinned to at most ~30 per series so dense series stay readable;
  /// without a line (a scatter), one per point.
  bool markers = true;
};

enum class LegendPlace { kBest, kUpperRight, kUpperLeft, kLowerRight, kLowerLeft, kOutsideRight };

struct LinePlot {
  std::string title;
  AxisSpec x, y;
  std::vector<Series> series;
  /// kBest: the inside corner covering the fewest data points. An inside legend too big for the
  /// plot area goes outside to the right, as does a kBest one over 40% of the area's width or
  /// height that would cover data in every corner.
  LegendPlace legend = LegendPlace::kBest;
};

/// Where data lands on the image: the plot area (pixels) and the axis ranges after layout.
struct PlotFrame {
  cv::Rect2d area;
  double x_min = 0, x_max = 1, y_min = 0, y_max = 1;  ///< data units (log axis: values, not log10)
  bool x_log = false, y_log = false;
  /// Pixel of a data point (y grows upwards); NaN coordinates for a non-positive value on a log
  /// axis. Points outside the ranges map outside `area`.
  Vec2 ToPixel(double x, double y) const;
  cv::Rect2d legend;     ///< the legend box in pixels (empty if no legend)
  cv::Rect2d color_bar;  ///< heat maps: the colour bar in pixels (empty otherwise)
};

/// A tick of an axis: its value (data units), its label ("" for a minor tick) and whether major.
struct Tick {
  double value = 0;
  std::string label;
  bool major = true;
};

/// "Nice" ticks over [lo, hi] (data units; for a log axis lo > 0): 1/2/5 x 10^k steps with at
/// most `max_major` majors on a linear axis; decades with minor ticks at 2..9 on a log axis.
std::vector<Tick> AxisTicks(double lo, double hi, bool log, int max_major = 8);

/// A tick label: the shortest decimal that reads back as `v` (to 1e-9 relative), without trailing
/// zeros; exponent form ("1.5e6", "1e-3") when `exponent` is set. Not ladder::FormatNumber, which
/// is exact to the last bit (0.1 + 0.2 would read 0.30000000000000004).
std::string FormatTickLabel(double v, bool exponent = false);

/// Throws std::invalid_argument if a series' x and y differ in length.
PlotFrame LayoutLinePlot(const LinePlot& plot, const ImageSize& size);
Canvas RenderLinePlot(const LinePlot& plot, const ImageSize& size);  // uses LayoutLinePlot

/// A category of a categorical heat map: its legend label and its colour.
struct HeatCategory {
  std::string label;
  Color color;
};

/// The colour of a "tie" category (several values equally good): a mid grey, apart from every
/// colour of DistinctColors and from the light hatch of missing cells.
inline constexpr Color kTieColor{120, 120, 120};

/// `n` colours for `n` lines or categories, all different from each other and from black, white
/// and grey: Okabe and Ito's seven (Palette()) up to 7, Paul Tol's nine "muted" ones up to 9 (both
/// safe for the common colour-vision deficiencies), beyond that evenly spaced hues in two
/// brightnesses (distinct up to 20 at least, no longer colour-blind safe).
std::vector<Color> DistinctColors(size_t n);

struct HeatMap {
  std::string title;
  AxisSpec x, y;  ///< x and y labels (log ignored); min/max, if set, crop the cells shown
  /// Cell centres, ascending (need not be evenly spaced; cells span the midpoints).
  std::vector<double> xs, ys;
  /// Non-empty: the axis is one of names, xs (ys) are 0, 1, ..., n - 1 and each column (row) is
  /// labelled with its name instead of a number.
  std::vector<std::string> x_names, y_names;
  /// ys.size() * xs.size(), row-major by y then x; NaN = missing (drawn as a light grey hatch).
  std::vector<double> z;
  std::string z_label;                 ///< colour bar (or category legend) label
  std::optional<double> z_min, z_max;  ///< colour range; otherwise the data's
  /// Non-empty: a categorical map. z holds indices into `categories` (NaN or out of range =
  /// missing); each cell takes its category's colour, and a legend of the categories replaces the
  /// colour bar (z_min, z_max are not used).
  std::vector<HeatCategory> categories;
  /// Each cell of a map of numbers also shows its value (3 significant digits), in black or white
  /// as its colour needs; where it does not fit even at a smaller size, it is left out.
  bool annotate = false;
};

/// The colour range a heat map uses (z_min/z_max, else the finite data's; widened if empty).
std::pair<double, double> HeatMapRange(const HeatMap& map);

/// Throws std::invalid_argument if z.size() != xs.size() * ys.size().
PlotFrame LayoutHeatMap(const HeatMap& map, const ImageSize& size);
Canvas RenderHeatMap(const HeatMap& map, const ImageSize& size);

/// t in [0, 1] (clamped) -> matplotlib's viridis: perceptually uniform, colour-blind safe,
/// lightness increasing. Interpolated linearly between ten control points (ViridisStops()).
Color Viridis(double t);
/// Viridis's ten control points, at t = 0, 1/9, ..., 1.
const std::vector<Color>& ViridisStops();

/// A figure whose data is missing: title and a centred message (e.g. "no data: no runs of alg1
/// with L = 200") in the same frame as a line plot.
Canvas RenderMessage(const std::string& title, const std::string& message, const ImageSize& size);

}  // namespace ladder::reports

#endif  // LADDER_REPORTS_PLOT_H_
