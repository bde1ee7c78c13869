#include "trajectory_render.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace ladder::reports {
namespace {

// World coordinates to pixels: equal scale on both axes, y up, the scene centred in `area`.
struct View {
  double scale = 1.0;
  Vec2 world_center = Vec2::Zero(), pixel_center = Vec2::Zero();
  Vec2 operator()(const Vec2& p) const {
    return Vec2(pixel_center.x() + (p.x() - world_center.x()) * scale,
                pixel_center.y() - (p.y() - world_center.y()) * scale);
  }
};

void CheckMotion(const Motion& m, const char* what) {
  if (m.size() == 0) throw std::invalid_argument(std::string(what) + " has no samples");
  if (m.a.size() != m.size() || m.b.size() != m.size() ||
      (!m.end_a.empty() && (m.end_a.size() != m.size() || m.end_b.size() != m.size())) ||
      (!m.sigma_a.empty() && (m.sigma_a.size() != m.size() || m.sigma_b.size() != m.size()))) {
    throw std::invalid_argument(std::string(what) + ": its columns have different lengths");
  }
}

const Vec2& EndA(const Motion& m, size_t i) {
  return m.end_a.empty() ? m.a[i] : m.end_a[i];
}
const Vec2& EndB(const Motion& m, size_t i) {
  return m.end_b.empty() ? m.b[i] : m.end_b[i];
}

std::string Format(const char* format, double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, v);
  return buffer;
}

constexpr double kTitlePt = 13.0, kNotePt = 9.0, kMinTextPt = 4.0;

// One line of the header: text, size in points and colour.
struct HeaderLine {
  std::string text;
  double pt;
  Color color;
  double gap_pt;  // below the line
};

// `text` split after each ", " and ": " (the places a note reads best broken at), then at spaces.
std::vector<std::string> Chunks(const std::string& text, bool at_spaces) {
  std::vector<std::string> out;
  size_t begin = 0;
  for (size_t i = 0; i < text.size(); ++i) {
    const bool brk =
        at_spaces ? text[i] == ' '
                  : (text[i] == ',' || text[i] == ':') && i + 1 < text.size() && text[i + 1] == ' ';
    if (!brk) continue;
    const size_t end = at_spaces ? i : i + 1;
    if (end > begin) out.push_back(text.substr(begin, end - begin));
    begin = at_spaces ? i + 1 : i + 2;
    if (!at_spaces) i += 1;
  }
  if (begin < text.size()) out.push_back(text.substr(begin));
  return out;
}

// `text` at `pt` in lines no wider than `avail` px: broken after commas and colons, then at
// spaces; a piece still too wide is drawn smaller (down to 4 pt), then cut short with "...".
std::vector<HeaderLine> Wrap(const Canvas& c, const std::string& text, double pt, Color color,
                             double gap_pt, double avail) {
  const auto width = [&](const std::string& t, double p) { return c.TextSize(t, p).width; };
  std::vector<std::string> pieces;
  for (const std::string& chunk : Chunks(text, false)) {
    if (width(chunk, pt) <= avail) {
      pieces.push_back(chunk);
    } else {
      for (const std::string& word : Chunks(chunk, true)) pieces.push_back(word);
    }
  }
  std::vector<std::string> lines;
  for (const std::string& piece : pieces) {
    if (!lines.empty()) {
      const std::string joined = lines.back() + " " + piece;
      if (width(joined, pt) <= avail) {
        lines.back() = joined;
        continue;
      }
    }
    lines.push_back(piece);
  }
  std::vector<HeaderLine> out;
  for (std::string& line : lines) {
    double p = pt;
    for (int i = 0; i < 30 && p > kMinTextPt && width(line, p) > avail; ++i) {
      p = std::max(kMinTextPt, p * std::clamp(avail / width(line, p), 0.5, 0.97));
    }
    if (width(line, p) > avail) {
      while (line.size() > 1 && width(line + "...", p) > avail) line.pop_back();
      line += "...";
    }
    out.push_back({line, p, color, gap_pt});
  }
  return out;
}

// The title and the notes as drawn, each kept inside the image's width less the margins.
std::vector<HeaderLine> HeaderLines(const Canvas& c, const TrajectoryView& v) {
  const ImageSize& size = c.size();
  // Canvas::Text pads its text by about a stroke on each side; keep that inside too.
  const double avail = size.width_px() - 2 * size.Px(10) - size.Px(2);
  std::vector<HeaderLine> out;
  if (!v.title.empty()) out = Wrap(c, v.title, kTitlePt, kBlack, 4.0, avail);
  for (const std::string& note : v.notes) {
    for (HeaderLine& line : Wrap(c, note, kNotePt, kAxis, 3.0, avail)) {
      out.push_back(std::move(line));
    }
  }
  return out;
}

// The layout shared by the picture and its animation frames.
struct Layout {
  View view;
  cv::Rect2d area;
  double title_bottom = 0.0;
};

Layout MakeLayout(const TrajectoryView& v, const ImageSize& size, const Canvas& canvas) {
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  auto grow = [&](const Vec2& p, double r) {
    x0 = std::min(x0, p.x() - r), x1 = std::max(x1, p.x() + r);
    y0 = std::min(y0, p.y() - r), y1 = std::max(y1, p.y() + r);
  };
  auto grow_motion = [&](const Motion& m) {
    for (size_t i = 0; i < m.size(); ++i) {
      grow(m.a[i], v.robot_radius);
      grow(m.b[i], v.robot_radius);
      grow(EndA(m, i), 0.0);
      grow(EndB(m, i), 0.0);
    }
  };
  grow_motion(v.motion);
  if (v.overlay) grow_motion(*v.overlay);
  grow(v.goal_a, v.robot_radius);
  grow(v.goal_b, v.robot_radius);
  Layout layout;
  const double pad = size.Px(10);
  double top = pad;
  for (const HeaderLine& line : HeaderLines(canvas, v)) {
    top += canvas.TextSize(line.text, line.pt).height + size.Px(line.gap_pt);
  }
  layout.title_bottom = top;
  const double legend_h = canvas.TextSize("Ag", 9).height + size.Px(8);
  layout.area = cv::Rect2d(pad, top + size.Px(6), size.width_px() - 2 * pad,
                           size.height_px() - top - size.Px(6) - pad - legend_h);
  const double w = std::max(x1 - x0, 1e-9), h = std::max(y1 - y0, 1e-9);
  layout.view.scale = std::min(layout.area.width / w, layout.area.height / h);
  layout.view.world_center = Vec2((x0 + x1) / 2, (y0 + y1) / 2);
  layout.view.pixel_center =
      Vec2(layout.area.x + layout.area.width / 2, layout.area.y + layout.area.height / 2);
  return layout;
}

void DrawHeader(Canvas& c, const TrajectoryView& v) {
  const ImageSize& size = c.size();
  double y = size.Px(10);
  for (const HeaderLine& line : HeaderLines(c, v)) {
    c.Text(line.text, {size.width_px() / 2.0, y}, line.pt, line.color, Align::kCenter,
           VAlign::kTop);
    y += c.TextSize(line.text, line.pt).height + size.Px(line.gap_pt);
  }
}

// The legend under the picture (paths, the overlay, start and goal) from the left edge, its
// lengths and text scaled by `k` (1: 9 pt text); drawn if `draw`. Returns where it ends.
double FooterLegend(Canvas& c, const TrajectoryView& v, double y, double k, bool draw) {
  const ImageSize& size = c.size();
  const auto px = [&](double pt) { return size.Px(pt * k); };
  const double pt = kNotePt * k, seg = px(22);
  double x = size.Px(12);
  auto item = [&](const std::string& label, Color color, bool dashed) {
    if (draw) c.Line({x, y}, {x + seg, y}, color, 1.5, dashed);
    x += seg + px(4);
    if (draw) c.Text(label, {x, y}, pt, kBlack, Align::kLeft, VAlign::kMiddle);
    x += c.TextSize(label, pt).width + px(14);
  };
  auto marker = [&](const std::string& label, bool filled, double gap_pt) {
    if (draw) c.Circle({x + px(5), y}, px(4), kAxis, 1.0, filled);
    x += px(14);
    if (draw) c.Text(label, {x, y}, pt, kBlack, Align::kLeft, VAlign::kMiddle);
    x += c.TextSize(label, pt).width + px(gap_pt);
  };
  item("path of A", RobotColor(0), false);
  item("path of B", RobotColor(1), false);
  if (v.overlay) item(v.overlay_label, kAxis, true);
  marker("start", false, 10);
  marker("goal", true, 14);
  return x;
}

// A scale bar of one ladder length (the distance between the first ladder ends) and the legend,
// the legend drawn smaller (down to 4 pt) if it would not fit the width at 9 pt.
void DrawFooter(Canvas& c, const TrajectoryView& v, const Layout& layout) {
  const ImageSize& size = c.size();
  const double y = size.height_px() - size.Px(10) - c.TextSize("Ag", kNotePt).height / 2;
  const double avail = size.width_px() - 2 * size.Px(12);
  double k = 1.0;
  for (int i = 0; i < 30 && k > kMinTextPt / kNotePt; ++i) {
    const double used = FooterLegend(c, v, y, k, false) - size.Px(12) - size.Px(14 * k);
    if (used <= avail) break;
    k = std::max(kMinTextPt / kNotePt, k * std::clamp(avail / used, 0.5, 0.97));
  }
  const double x = FooterLegend(c, v, y, k, true);
  // A scale bar of one ladder length at the right, when it fits beside the legend.
  const double world = (EndA(v.motion, 0) - EndB(v.motion, 0)).norm();
  const double length = world * layout.view.scale;
  const double right = size.width_px() - size.Px(12);
  const std::string label = Format("%.4g", world) + " (ladder)";
  const double label_w = c.TextSize(label, kNotePt).width;
  if (length > 0.0 && right - length - size.Px(6) - label_w > x) {
    c.Line({right - length, y}, {right, y}, kBlack, 1.5);
    c.Line({right - length, y - size.Px(3)}, {right - length, y + size.Px(3)}, kBlack, 1.0);
    c.Line({right, y - size.Px(3)}, {right, y + size.Px(3)}, kBlack, 1.0);
    c.Text(label, {right - length - size.Px(6) - label_w, y}, kNotePt, kBlack, Align::kLeft,
           VAlign::kMiddle);
  }
}

std::vector<Vec2> Path(const std::vector<Vec2>& points, size_t upto, const View& view) {
  std::vector<Vec2> out;
  out.reserve(upto + 1);
  for (size_t i = 0; i <= upto && i < points.size(); ++i) out.push_back(view(points[i]));
  return out;
}

// The ladder at sample i, grey from light (early) to dark (late) unless `color` is given.
void DrawLadder(Canvas& c, const Motion& m, size_t i, const View& view, Color color,
                double width_pt) {
  c.Line(view(EndA(m, i)), view(EndB(m, i)), color, width_pt);
}

Color Shade(double fraction) {
  const auto g = static_cast<uint8_t>(std::lround(215.0 - 185.0 * fraction));
  return {g, g, g};
}

void DrawScene(Canvas& c, const TrajectoryView& v, const Layout& layout, size_t upto, bool frame) {
  const View& view = layout.view;
  const Motion& m = v.motion;
  const double r = v.robot_radius * view.scale;
  // Start and goal disks.
  for (int robot = 0; robot < 2; ++robot) {
    const Vec2& start = robot == 0 ? m.a.front() : m.b.front();
    const Vec2& goal = robot == 0 ? v.goal_a : v.goal_b;
    const Color color = RobotColor(robot);
    const Color light{static_cast<uint8_t>((color.r + 2 * 255) / 3),
                      static_cast<uint8_t>((color.g + 2 * 255) / 3),
                      static_cast<uint8_t>((color.b + 2 * 255) / 3)};
    c.Circle(view(goal), r, light, 1.0, true);
    c.Circle(view(goal), r, color, 1.0, false);
    c.Circle(view(start), r, color, 1.0, false);
    c.Text(robot == 0 ? "A" : "B", view(start) + Vec2(r + c.size().Px(2), 0), 9, color,
           Align::kLeft, VAlign::kMiddle);
  }
  // Ladder snapshots, evenly spaced in time up to `upto`.
  const int n = std::max(2, v.snapshots);
  const double t0 = m.t.front(), t1 = m.t.back();
  size_t next = 0;
  for (int k = 0; k < n; ++k) {
    const double t = t0 + (t1 - t0) * k / (n - 1);
    while (next + 1 < m.size() && m.t[next] < t - 1e-9) ++next;
    if (next > upto) break;
    DrawLadder(c, m, next, view, Shade(static_cast<double>(k) / (n - 1)), 1.0);
  }
  if (v.overlay) {
    const Motion& o = *v.overlay;
    c.Polyline(Path(o.a, o.size(), view), kAxis, 1.0, true);
    c.Polyline(Path(o.b, o.size(), view), kAxis, 1.0, true);
  }
  c.Polyline(Path(m.a, upto, view), RobotColor(0), 1.5);
  c.Polyline(Path(m.b, upto, view), RobotColor(1), 1.5);
  if (frame) {
    DrawLadder(c, m, upto, view, kBlack, 2.5);
    for (int robot = 0; robot < 2; ++robot) {
      const Vec2& p = robot == 0 ? m.a[upto] : m.b[upto];
      c.Circle(view(p), r, RobotColor(robot), 1.0, true);
    }
  }
}

}  // namespace

Color RobotColor(int robot) {
  return PaletteColor(robot == 0 ? 0 : 1);
}

Canvas RenderTrajectory(const TrajectoryView& v, const ImageSize& size) {
  CheckMotion(v.motion, "the motion");
  if (v.overlay) CheckMotion(*v.overlay, "the overlay");
  Canvas c(size);
  const Layout layout = MakeLayout(v, size, c);
  DrawHeader(c, v);
  DrawScene(c, v, layout, v.motion.size() - 1, false);
  DrawFooter(c, v, layout);
  return c;
}

Canvas RenderTrajectoryFrame(const TrajectoryView& v, size_t index, const ImageSize& size) {
  CheckMotion(v.motion, "the motion");
  if (v.overlay) CheckMotion(*v.overlay, "the overlay");
  Canvas c(size);
  const size_t i = std::min(index, v.motion.size() - 1);
  const Layout layout = MakeLayout(v, size, c);
  DrawHeader(c, v);
  DrawScene(c, v, layout, i, true);
  std::string stamp = "t = " + Format("%.1f", v.motion.t[i]);
  if (!v.motion.sigma_a.empty()) {
    stamp += "   sigma_A = " + Format("%.2f", v.motion.sigma_a[i]) +
             " %   sigma_B = " + Format("%.2f", v.motion.sigma_b[i]) + " %";
  }
  // The stamp at the top left of the scene, broken and shrunk to stay inside a narrow image.
  double y = layout.area.y + size.Px(4);
  const double x = layout.area.x + size.Px(4);
  for (const HeaderLine& line :
       Wrap(c, stamp, 10, kBlack, 2.0, size.width_px() - x - size.Px(12))) {
    c.Text(line.text, {x, y}, line.pt, line.color, Align::kLeft, VAlign::kTop);
    y += c.TextSize(line.text, line.pt).height + size.Px(line.gap_pt);
  }
  DrawFooter(c, v, layout);
  return c;
}

}  // namespace ladder::reports
