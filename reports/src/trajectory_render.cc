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
  if (m.robot_count() < 2) {
    throw std::invalid_argument(std::string(what) + " has " + std::to_string(m.robot_count()) +
                                " robots; a payload is carried by at least 2");
  }
  const auto same = [&](const auto& columns) {
    return std::all_of(columns.begin(), columns.end(),
                       [&](const auto& c) { return c.size() == m.size(); });
  };
  if (!same(m.robots) || (!m.attachments.empty() && m.attachments.size() != m.robot_count()) ||
      !same(m.attachments) || (!m.sigma.empty() && m.sigma.size() != m.robot_count()) ||
      !same(m.sigma)) {
    throw std::invalid_argument(std::string(what) + ": its columns have different lengths");
  }
}

// Where the payload's point i is at sample k: the world's attachment point, else the robot.
const Vec2& End(const Motion& m, size_t i, size_t k) {
  return m.attachments.empty() ? m.robots[i][k] : m.attachments[i][k];
}

// The paper's names of its two robots, indices for more.
std::string RobotName(size_t robot, size_t count) {
  if (count == 2) return robot == 0 ? "A" : "B";
  return std::to_string(robot);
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
    for (size_t k = 0; k < m.size(); ++k) {
      for (size_t i = 0; i < m.robot_count(); ++i) {
        grow(m.robots[i][k], v.robot_radii[i]);
        grow(End(m, i, k), 0.0);
      }
    }
  };
  grow_motion(v.motion);
  if (v.overlay) grow_motion(*v.overlay);
  for (size_t i = 0; i < v.goals.size(); ++i) grow(v.goals[i], v.robot_radii[i]);
  for (const std::vector<Vec2>& obstacle : v.obstacles) {
    for (const Vec2& p : obstacle) grow(p, 0.0);
  }
  if (v.bounds) {
    grow(v.bounds->first, 0.0);
    grow(v.bounds->second, 0.0);
  }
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
  const size_t n = v.motion.robot_count();
  if (n == 2) {
    item("path of A", RobotColor(0), false);
    item("path of B", RobotColor(1), false);
  } else {
    // One short stroke per robot's colour, then one label for them all.
    const double part = seg / static_cast<double>(n);
    for (size_t i = 0; i < n; ++i) {
      if (draw) c.Line({x + part * i, y}, {x + part * (i + 1), y}, RobotColor(i), 2.5);
    }
    x += seg + px(4);
    const std::string label = "paths of robots 0-" + std::to_string(n - 1);
    if (draw) c.Text(label, {x, y}, pt, kBlack, Align::kLeft, VAlign::kMiddle);
    x += c.TextSize(label, pt).width + px(14);
  }
  if (v.overlay) item(v.overlay_label, kAxis, true);
  marker("start", false, 10);
  marker("goal", true, 14);
  if (!v.obstacles.empty()) {
    if (draw) {
      c.Rect(cv::Rect2d(x, y - px(4), px(10), px(8)), kObstacleColor, 1.0, true);
      c.Rect(cv::Rect2d(x, y - px(4), px(10), px(8)), kObstacleEdgeColor, 1.0, false);
    }
    x += px(14);
    if (draw) c.Text("obstacle", {x, y}, pt, kBlack, Align::kLeft, VAlign::kMiddle);
    x += c.TextSize("obstacle", pt).width + px(14);
  }
  if (v.collision_part) {
    if (draw) c.Circle({x + px(5), y}, px(4), kCollisionColor, 2.0, false);
    x += px(14);
    if (draw) c.Text("collision", {x, y}, pt, kBlack, Align::kLeft, VAlign::kMiddle);
    x += c.TextSize("collision", pt).width + px(14);
  }
  return x;
}

// A scale bar of the payload's size (the distance between the first ladder ends) and the legend,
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
  // The payload's size: the ladder's length, or the largest distance between two of its points.
  const Motion& m = v.motion;
  double world = 0.0;
  for (size_t i = 0; i < m.robot_count(); ++i) {
    for (size_t j = i + 1; j < m.robot_count(); ++j) {
      world = std::max(world, (End(m, i, 0) - End(m, j, 0)).norm());
    }
  }
  const double length = world * layout.view.scale;
  const double right = size.width_px() - size.Px(12);
  const std::string label =
      Format("%.4g", world) + (m.robot_count() == 2 ? " (ladder)" : " (payload diameter)");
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

// The payload at sample i: the ladder between its two ends, or the polygon through the
// attachment points in order; grey from light (early) to dark (late) unless `color` is given.
void DrawPayload(Canvas& c, const Motion& m, size_t i, const View& view, Color color,
                 double width_pt) {
  const size_t n = m.robot_count();
  if (n == 2) {
    c.Line(view(End(m, 0, i)), view(End(m, 1, i)), color, width_pt);
    return;
  }
  std::vector<Vec2> outline;
  outline.reserve(n + 1);
  for (size_t r = 0; r < n; ++r) outline.push_back(view(End(m, r, i)));
  outline.push_back(outline.front());
  c.Polyline(outline, color, width_pt);
}

Color Shade(double fraction) {
  const auto g = static_cast<uint8_t>(std::lround(215.0 - 185.0 * fraction));
  return {g, g, g};
}

// The obstacles, filled, and the bounds' frame: under everything else.
void DrawWorkspace(Canvas& c, const TrajectoryView& v, const View& view) {
  for (const std::vector<Vec2>& obstacle : v.obstacles) {
    std::vector<Vec2> pixels;
    pixels.reserve(obstacle.size() + 1);
    for (const Vec2& p : obstacle) pixels.push_back(view(p));
    c.FillPolygon(pixels, kObstacleColor);
    pixels.push_back(pixels.front());
    c.Polyline(pixels, kObstacleEdgeColor, 1.0);
  }
  if (v.bounds) {
    const Vec2 lo = view(v.bounds->first), hi = view(v.bounds->second);
    const std::vector<Vec2> frame = {lo, Vec2(hi.x(), lo.y()), hi, Vec2(lo.x(), hi.y()), lo};
    c.Polyline(frame, kObstacleEdgeColor, 2.0);
  }
}

void DrawScene(Canvas& c, const TrajectoryView& v, const Layout& layout, size_t upto, bool frame) {
  const View& view = layout.view;
  const Motion& m = v.motion;
  const size_t robots = m.robot_count();
  DrawWorkspace(c, v, view);
  // Start and goal disks.
  for (size_t robot = 0; robot < robots; ++robot) {
    const double r = v.robot_radii[robot] * view.scale;
    const Vec2& start = m.robots[robot].front();
    const Vec2& goal = v.goals[robot];
    const Color color = RobotColor(robot);
    const Color light{static_cast<uint8_t>((color.r + 2 * 255) / 3),
                      static_cast<uint8_t>((color.g + 2 * 255) / 3),
                      static_cast<uint8_t>((color.b + 2 * 255) / 3)};
    c.Circle(view(goal), r, light, 1.0, true);
    c.Circle(view(goal), r, color, 1.0, false);
    c.Circle(view(start), r, color, 1.0, false);
    c.Text(RobotName(robot, robots), view(start) + Vec2(r + c.size().Px(2), 0), 9, color,
           Align::kLeft, VAlign::kMiddle);
  }
  // Payload snapshots, evenly spaced in time up to `upto`.
  const int n = std::max(2, v.snapshots);
  const double t0 = m.t.front(), t1 = m.t.back();
  size_t next = 0;
  for (int k = 0; k < n; ++k) {
    const double t = t0 + (t1 - t0) * k / (n - 1);
    while (next + 1 < m.size() && m.t[next] < t - 1e-9) ++next;
    if (next > upto) break;
    DrawPayload(c, m, next, view, Shade(static_cast<double>(k) / (n - 1)), 1.0);
  }
  if (v.overlay) {
    const Motion& o = *v.overlay;
    for (size_t robot = 0; robot < robots; ++robot) {
      c.Polyline(Path(o.robots[robot], o.size(), view), kAxis, 1.0, true);
    }
  }
  for (size_t robot = 0; robot < robots; ++robot) {
    c.Polyline(Path(m.robots[robot], upto, view), RobotColor(robot), 1.5);
  }
  if (frame) {
    DrawPayload(c, m, upto, view, kBlack, 2.5);
    for (size_t robot = 0; robot < robots; ++robot) {
      c.Circle(view(m.robots[robot][upto]), v.robot_radii[robot] * view.scale, RobotColor(robot),
               1.0, true);
    }
  }
  // The part that met an obstacle, where it met it (the motion's last state).
  if (v.collision_part && upto + 1 == m.size()) {
    const size_t part = *v.collision_part;
    if (part < robots) {
      const double r = v.robot_radii[part] * view.scale;
      c.Circle(view(m.robots[part][upto]), r + c.size().Px(2), kCollisionColor, 2.0, false);
    } else {
      DrawPayload(c, m, upto, view, kCollisionColor, 2.5);
    }
  }
}

}  // namespace

void CheckTrajectoryView(const TrajectoryView& v) {
  CheckMotion(v.motion, "the motion");
  if (v.overlay) CheckMotion(*v.overlay, "the overlay");
  const size_t n = v.motion.robot_count();
  if (v.goals.size() != n || v.robot_radii.size() != n) {
    throw std::invalid_argument("the view has " + std::to_string(v.goals.size()) + " goals and " +
                                std::to_string(v.robot_radii.size()) + " radii for " +
                                std::to_string(n) + " robots");
  }
  if (v.overlay && v.overlay->robot_count() != n) {
    throw std::invalid_argument("the overlay has another number of robots than the motion");
  }
}

Color RobotColor(size_t robot) {
  // The palette's colours, then the same colours darker (a robot's neighbours in the second round
  // stay apart from the first round's), and so on.
  const Color c = PaletteColor(robot);
  const size_t round = robot / Palette().size();
  if (round == 0) return c;
  const double k = std::pow(0.6, static_cast<double>(round));
  const auto dark = [&](uint8_t v) { return static_cast<uint8_t>(std::lround(v * k)); };
  return {dark(c.r), dark(c.g), dark(c.b)};
}

Canvas RenderTrajectory(const TrajectoryView& v, const ImageSize& size) {
  CheckTrajectoryView(v);
  Canvas c(size);
  const Layout layout = MakeLayout(v, size, c);
  DrawHeader(c, v);
  DrawScene(c, v, layout, v.motion.size() - 1, false);
  DrawFooter(c, v, layout);
  return c;
}

Canvas RenderTrajectoryFrame(const TrajectoryView& v, size_t index, const ImageSize& size) {
  CheckTrajectoryView(v);
  Canvas c(size);
  const size_t i = std::min(index, v.motion.size() - 1);
  const Layout layout = MakeLayout(v, size, c);
  DrawHeader(c, v);
  DrawScene(c, v, layout, i, true);
  std::string stamp = "t = " + Format("%.1f", v.motion.t[i]);
  const std::vector<std::vector<double>>& sigma = v.motion.sigma;
  if (sigma.size() == 2) {
    stamp += "   sigma_A = " + Format("%.2f", sigma[0][i]) +
             " %   sigma_B = " + Format("%.2f", sigma[1][i]) + " %";
  } else if (!sigma.empty()) {
    size_t most = 0;
    for (size_t r = 1; r < sigma.size(); ++r) {
      if (sigma[r][i] > sigma[most][i]) most = r;
    }
    stamp += "   max sigma = " + Format("%.2f", sigma[most][i]) + " % (robot " +
             std::to_string(most) + ")";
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
