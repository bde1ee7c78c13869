#include "viewer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace ladder::reports {
namespace {

// The canvas' width in pixels; its height follows the scene's aspect, within these bounds.
constexpr int kCanvasWidth = 800, kMinCanvasHeight = 240, kMaxCanvasHeight = 600;
constexpr int kPaddingPx = 12;
// How long the whole motion plays at 1x, in seconds (ladder render's default length).
constexpr double kSecondsAt1x = 10.0;
// Significant digits of the embedded numbers: positions and times, sigma.
constexpr int kDigits = 6, kSigmaDigits = 4;

void Number(std::string& out, double v, int digits = kDigits) {
  if (!std::isfinite(v)) {
    out += "null";
    return;
  }
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, v);
  out += buffer;
}

// The samples a viewer keeps of `count`: every k-th and the last, at most kMaxViewerSamples.
std::vector<size_t> Kept(size_t count) {
  const size_t stride =
      count > kMaxViewerSamples ? (count + kMaxViewerSamples - 2) / (kMaxViewerSamples - 1) : 1;
  std::vector<size_t> kept;
  for (size_t k = 0; k < count; k += stride) kept.push_back(k);
  if (!kept.empty() && kept.back() + 1 != count) kept.push_back(count - 1);
  return kept;
}

// [x0, y0, x1, y1, ...] of the kept samples.
void FlatPoints(std::string& out, const std::vector<Vec2>& points,
                const std::vector<size_t>& kept) {
  out += '[';
  for (size_t j = 0; j < kept.size(); ++j) {
    if (j > 0) out += ',';
    Number(out, points[kept[j]].x());
    out += ',';
    Number(out, points[kept[j]].y());
  }
  out += ']';
}

void FlatPoints(std::string& out, const std::vector<Vec2>& points) {
  std::vector<size_t> all(points.size());
  for (size_t k = 0; k < all.size(); ++k) all[k] = k;
  FlatPoints(out, points, all);
}

// A motion as {"t": [...], "p": [[robot 0's points], ...], "e": attachments or null, "s": sigma
// per robot or null}.
std::string MotionJson(const Motion& m) {
  const std::vector<size_t> kept = Kept(m.size());
  std::string out = "{\"t\":[";
  for (size_t j = 0; j < kept.size(); ++j) {
    if (j > 0) out += ',';
    Number(out, m.t[kept[j]]);
  }
  out += "],\"p\":[";
  for (size_t i = 0; i < m.robot_count(); ++i) {
    if (i > 0) out += ',';
    FlatPoints(out, m.robots[i], kept);
  }
  out += "],\"e\":";
  if (m.attachments.empty()) {
    out += "null";
  } else {
    out += '[';
    for (size_t i = 0; i < m.attachments.size(); ++i) {
      if (i > 0) out += ',';
      FlatPoints(out, m.attachments[i], kept);
    }
    out += ']';
  }
  out += ",\"s\":";
  if (m.sigma.empty()) {
    out += "null";
  } else {
    out += '[';
    for (size_t i = 0; i < m.sigma.size(); ++i) {
      if (i > 0) out += ',';
      out += '[';
      for (size_t j = 0; j < kept.size(); ++j) {
        if (j > 0) out += ',';
        Number(out, m.sigma[i][kept[j]], kSigmaDigits);
      }
      out += ']';
    }
    out += ']';
  }
  out += '}';
  return out;
}

// A JSON string that is also safe inside a <script> element (no '<', '>' or '&' as such).
std::string JsonString(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (u < 0x20 || c == '<' || c == '>' || c == '&') {
      char buffer[8];
      std::snprintf(buffer, sizeof buffer, "\\u%04x", u);
      out += buffer;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string HtmlText(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (c == '&') {
      out += "&amp;";
    } else if (c == '<') {
      out += "&lt;";
    } else if (c == '>') {
      out += "&gt;";
    } else if (c == '"') {
      out += "&quot;";
    } else {
      out += c;
    }
  }
  return out;
}

std::string Hex(const Color& c) {
  char buffer[8];
  std::snprintf(buffer, sizeof buffer, "#%02x%02x%02x", c.r, c.g, c.b);
  return buffer;
}

std::string RobotName(size_t robot, size_t count) {
  if (count == 2) return robot == 0 ? "A" : "B";
  return std::to_string(robot);
}

// The world's box the viewer shows: every robot's disk and payload point over the whole motion
// and its overlay, the goals, the obstacles and the bounds (as the picture's scale is chosen).
struct Box {
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  void Grow(const Vec2& p, double r) {
    if (!std::isfinite(p.x()) || !std::isfinite(p.y())) return;
    x0 = std::min(x0, p.x() - r), x1 = std::max(x1, p.x() + r);
    y0 = std::min(y0, p.y() - r), y1 = std::max(y1, p.y() + r);
  }
};

Box SceneBox(const TrajectoryView& v) {
  Box box;
  const auto grow_motion = [&](const Motion& m) {
    for (size_t i = 0; i < m.robot_count(); ++i) {
      for (const Vec2& p : m.robots[i]) box.Grow(p, v.robot_radii[i]);
    }
    for (const std::vector<Vec2>& points : m.attachments) {
      for (const Vec2& p : points) box.Grow(p, 0.0);
    }
  };
  grow_motion(v.motion);
  if (v.overlay) grow_motion(*v.overlay);
  for (size_t i = 0; i < v.goals.size(); ++i) box.Grow(v.goals[i], v.robot_radii[i]);
  for (const std::vector<Vec2>& obstacle : v.obstacles) {
    for (const Vec2& p : obstacle) box.Grow(p, 0.0);
  }
  if (v.bounds) {
    box.Grow(v.bounds->first, 0.0);
    box.Grow(v.bounds->second, 0.0);
  }
  if (!(box.x1 >= box.x0)) box = Box{0.0, 0.0, 1.0, 1.0};
  return box;
}

void Check(const TrajectoryView& v, const std::string& id) {
  if (id.empty() ||
      id.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_") !=
          std::string::npos) {
    throw std::invalid_argument("a viewer's id is letters, digits, '-' and '_', not '" + id + "'");
  }
  CheckTrajectoryView(v);
}

const char* const kStyle =
    ".ladder-viewer canvas{width:100%;height:auto;border:1px solid #ddd;background:#fff}\n"
    ".lv-controls{display:flex;align-items:center;gap:.6em;margin:.3em 0;font-size:.9em}\n"
    ".lv-controls .lv-slider{flex:1}\n"
    ".lv-play{min-width:5em}\n"
    ".lv-readout,.lv-legend{font-size:.85em;color:#333;font-family:monospace}\n"
    ".lv-readout span{margin-right:1.2em}\n"
    ".lv-legend span{margin-right:1em}\n"
    ".lv-details{margin-top:.3em} .lv-details summary{cursor:pointer;font-size:.9em}\n";

// The script shared by the viewers of a page. It reads each viewer's data, fits the scene's box
// into the canvas (equal scale on both axes, y up) and draws the state at the playhead.
const char* const kScript = R"js(
(function () {
  'use strict';
  var viewers = window.ladderViewers = window.ladderViewers || {};
  var style = document.createElement('style');
  style.textContent = STYLE;
  document.head.appendChild(style);
  function rgba(hex, alpha) {
    var v = parseInt(hex.slice(1), 16);
    return 'rgba(' + (v >> 16) + ',' + ((v >> 8) & 255) + ',' + (v & 255) + ',' + alpha + ')';
  }
  function setup(root) {
    var data = JSON.parse(root.querySelector('script.lv-data').textContent);
    var canvas = root.querySelector('canvas'), ctx = canvas.getContext('2d');
    var button = root.querySelector('.lv-play'), slider = root.querySelector('.lv-slider');
    var speedInput = root.querySelector('.lv-speed'), timeOut = root.querySelector('.lv-time');
    var sigmaOut = root.querySelectorAll('.lv-sigma');
    var m = data.motion, g = data.ghost, n = data.n, t = m.t, count = t.length;
    var t0 = t[0], t1 = t[count - 1];
    var rate = t1 > t0 ? (t1 - t0) / data.seconds : 1;  // motion time per second at 1x
    var W = canvas.width, H = canvas.height, pad = data.pad, b = data.box;
    var scale = Math.min((W - 2 * pad) / Math.max(b[2] - b[0], 1e-9),
                         (H - 2 * pad) / Math.max(b[3] - b[1], 1e-9));
    var cx = (b[0] + b[2]) / 2, cy = (b[1] + b[3]) / 2;
    function X(x) { return W / 2 + (x - cx) * scale; }
    function Y(y) { return H / 2 - (y - cy) * scale; }
    var st = {index: 0, time: t0, playing: false, speed: Number(speedInput.value) || 1,
              last: 0, robots: [], ghost: null};
    // The last sample at or before `time`.
    function indexAt(time) {
      var lo = 0, hi = count - 1;
      if (time >= t[hi]) return hi;
      while (lo < hi) {
        var mid = (lo + hi + 1) >> 1;
        if (t[mid] <= time) lo = mid; else hi = mid - 1;
      }
      return lo;
    }
    // Robot i at sample k, and the payload's point i (the attachment point, else the robot).
    function at(motion, i, k) { return [motion.p[i][2 * k], motion.p[i][2 * k + 1]]; }
    function end(motion, i, k) {
      var e = motion.e || motion.p;
      return [e[i][2 * k], e[i][2 * k + 1]];
    }
    // The ghost's robots and payload points at `time`, between its samples (held at its ends).
    function ghostAt(time) {
      var gt = g.t, last = gt.length - 1, k = 0, f = 0;
      if (time >= gt[last]) {
        k = last;
      } else if (time > gt[0]) {
        var lo = 0, hi = last;
        while (hi - lo > 1) {
          var mid = (lo + hi) >> 1;
          if (gt[mid] <= time) lo = mid; else hi = mid;
        }
        k = lo;
        f = (time - gt[lo]) / (gt[hi] - gt[lo]);
      }
      var k1 = Math.min(k + 1, last), robots = [], ends = [];
      function lerp(a, c) { return [a[0] + (c[0] - a[0]) * f, a[1] + (c[1] - a[1]) * f]; }
      for (var i = 0; i < n; ++i) {
        robots.push(lerp(at(g, i, k), at(g, i, k1)));
        ends.push(lerp(end(g, i, k), end(g, i, k1)));
      }
      return {robots: robots, ends: ends};
    }
    function path(points, upto) {
      ctx.beginPath();
      for (var k = 0; k <= upto; ++k) {
        var x = X(points[2 * k]), y = Y(points[2 * k + 1]);
        if (k === 0) ctx.moveTo(x, y); else ctx.lineTo(x, y);
      }
      ctx.stroke();
    }
    function polygon(points, close) {
      ctx.beginPath();
      for (var k = 0; k < points.length; ++k) {
        if (k === 0) ctx.moveTo(X(points[k][0]), Y(points[k][1]));
        else ctx.lineTo(X(points[k][0]), Y(points[k][1]));
      }
      if (close) ctx.closePath();
    }
    function payload(points) {
      polygon(points, points.length > 2);
      ctx.stroke();
    }
    function disk(p, r, fill, stroke, dash) {
      ctx.beginPath();
      ctx.arc(X(p[0]), Y(p[1]), Math.max(r * scale, 1), 0, 2 * Math.PI);
      if (fill) { ctx.fillStyle = fill; ctx.fill(); }
      if (stroke) { ctx.setLineDash(dash || []); ctx.strokeStyle = stroke; ctx.stroke(); }
      ctx.setLineDash([]);
    }
    function draw() {
      var k = st.index, i;
      ctx.setLineDash([]);
      ctx.fillStyle = '#ffffff';
      ctx.fillRect(0, 0, W, H);
      ctx.lineJoin = 'round';
      // The obstacles and the bounds, under everything.
      ctx.lineWidth = 1;
      for (i = 0; i < data.obstacles.length; ++i) {
        var o = data.obstacles[i], pts = [];
        for (var j = 0; j < o.length; j += 2) pts.push([o[j], o[j + 1]]);
        polygon(pts, true);
        ctx.fillStyle = data.obstacle_fill;
        ctx.fill();
        ctx.strokeStyle = data.obstacle_edge;
        ctx.stroke();
      }
      if (data.bounds) {
        var bd = data.bounds;
        ctx.lineWidth = 2;
        ctx.strokeStyle = data.obstacle_edge;
        ctx.strokeRect(X(bd[0]), Y(bd[3]), (bd[2] - bd[0]) * scale, (bd[3] - bd[1]) * scale);
      }
      // Goals (filled light) and starts (outlined).
      ctx.lineWidth = 1;
      for (i = 0; i < n; ++i) {
        var goal = [data.goals[2 * i], data.goals[2 * i + 1]];
        disk(goal, data.radii[i], rgba(data.colors[i], 0.33), data.colors[i]);
        disk(at(m, i, 0), data.radii[i], null, data.colors[i]);
      }
      // The ghost: its whole paths dashed, its payload and robots at the playhead's time.
      st.ghost = null;
      if (g) {
        ctx.lineWidth = 1;
        ctx.strokeStyle = '#9a9a9a';
        ctx.setLineDash([6, 4]);
        for (i = 0; i < n; ++i) path(g.p[i], g.t.length - 1);
        var ghost = ghostAt(t[k]);
        ctx.lineWidth = 2;
        ctx.strokeStyle = '#808080';
        payload(ghost.ends);
        ctx.setLineDash([]);
        ctx.lineWidth = 1.5;
        st.ghost = [];
        for (i = 0; i < n; ++i) {
          disk(ghost.robots[i], data.radii[i], rgba(data.colors[i], 0.25), '#707070', [4, 3]);
          st.ghost.push([X(ghost.robots[i][0]), Y(ghost.robots[i][1])]);
        }
      }
      // The paths so far, the payload and the robots at the sample.
      ctx.lineWidth = 1.5;
      for (i = 0; i < n; ++i) {
        ctx.strokeStyle = data.colors[i];
        path(m.p[i], k);
      }
      var ends = [];
      for (i = 0; i < n; ++i) ends.push(end(m, i, k));
      ctx.lineWidth = 2.5;
      ctx.strokeStyle = '#000000';
      payload(ends);
      st.robots = [];
      ctx.lineWidth = 1;
      for (i = 0; i < n; ++i) {
        var p = at(m, i, k);
        disk(p, data.radii[i], data.colors[i], null);
        st.robots.push([X(p[0]), Y(p[1])]);
      }
      // The part in collision, at the motion's last sample.
      if (data.collision !== null && k === count - 1) {
        ctx.lineWidth = 2.5;
        ctx.strokeStyle = data.collision_color;
        if (data.collision < n) {
          disk(at(m, data.collision, k), data.radii[data.collision] + 2 / scale, null,
               data.collision_color);
        } else {
          payload(ends);
        }
      }
    }
    function show() {
      var k = st.index;
      slider.value = String(k);
      timeOut.textContent = 't = ' + t[k].toFixed(1) + ' of ' + t1.toFixed(1);
      for (var i = 0; i < sigmaOut.length; ++i) {
        var r = Number(sigmaOut[i].getAttribute('data-robot'));
        var s = m.s ? m.s[r][k] : null;
        sigmaOut[i].textContent = 'sigma_' + data.names[r] + ' = ' +
            (s === null || s === undefined ? '-' : s.toFixed(2) + ' %');
      }
      button.textContent = st.playing ? 'Pause' : 'Play';
      button.setAttribute('aria-pressed', st.playing ? 'true' : 'false');
      root.setAttribute('data-frame', String(k));
      root.setAttribute('data-time', String(t[k]));
      root.setAttribute('data-playing', st.playing ? 'true' : 'false');
      draw();
    }
    function tick(now) {
      if (!st.playing) return;
      st.time += Math.max(0, now - st.last) / 1000 * st.speed * rate;
      st.last = now;
      if (st.time >= t1) {
        st.time = t1;
        st.playing = false;
      }
      st.index = indexAt(st.time);
      show();
      if (st.playing) window.requestAnimationFrame(tick);
    }
    function play() {
      if (st.playing) return;
      if (st.index >= count - 1) {  // from the start again
        st.index = 0;
        st.time = t0;
      }
      st.playing = true;
      st.last = window.performance.now();
      show();
      window.requestAnimationFrame(tick);
    }
    function pause() {
      st.playing = false;
      show();
    }
    function seek(k) {
      st.index = Math.max(0, Math.min(count - 1, Math.round(k)));
      st.time = t[st.index];
      st.last = window.performance.now();
      show();
    }
    button.addEventListener('click', function () { if (st.playing) pause(); else play(); });
    slider.addEventListener('input', function () { seek(Number(slider.value)); });
    speedInput.addEventListener('change', function () {
      st.speed = Number(speedInput.value) || 1;
    });
    viewers[root.id] = {
      get index() { return st.index; },
      get time() { return t[st.index]; },
      get playhead() { return st.time; },
      get playing() { return st.playing; },
      get speed() { return st.speed; },
      rate: rate,
      samples: count,
      scale: scale,
      data: data,
      robots: function () { return st.robots.map(function (p) { return p.slice(); }); },
      ghost: function () { return st.ghost && st.ghost.map(function (p) { return p.slice(); }); },
      toCanvas: function (x, y) { return [X(x), Y(y)]; },
      play: play,
      pause: pause,
      seek: seek
    };
    show();
  }
  function start() {
    var all = document.querySelectorAll('.ladder-viewer');
    for (var i = 0; i < all.length; ++i) {
      if (viewers[all[i].id]) continue;
      try {
        setup(all[i]);
      } catch (e) {
        all[i].setAttribute('data-error', String(e));
        throw e;
      }
    }
  }
  if (document.readyState === 'loading') document.addEventListener('DOMContentLoaded', start);
  else start();
})();
)js";

}  // namespace

std::string ViewerScript() {
  // The style as a JS string: the script adds it to the page's head.
  std::string script = kScript;
  const std::string marker = "STYLE";
  script.replace(script.find(marker), marker.size(), JsonString(kStyle));
  return "<script>" + script + "</script>\n";
}

std::string ViewerFigure(const TrajectoryView& view, const std::string& id, bool with_script) {
  return (with_script ? ViewerScript() : std::string()) +
         "<details class=\"lv-details\"><summary>Play the motion</summary>\n" +
         ViewerHtml(view, id) + "</details>";
}

std::string ViewerHtml(const TrajectoryView& v, const std::string& id) {
  Check(v, id);
  const size_t n = v.motion.robot_count();
  const Box box = SceneBox(v);
  const double box_w = std::max(box.x1 - box.x0, 1e-9), box_h = std::max(box.y1 - box.y0, 1e-9);
  const int height =
      std::clamp(static_cast<int>(std::lround((kCanvasWidth - 2 * kPaddingPx) * box_h / box_w)) +
                     2 * kPaddingPx,
                 kMinCanvasHeight, kMaxCanvasHeight);
  // The data.
  std::string json = "{\"n\":" + std::to_string(n) + ",\"seconds\":";
  Number(json, kSecondsAt1x);
  json += ",\"pad\":" + std::to_string(kPaddingPx) + ",\"box\":[";
  Number(json, box.x0);
  json += ',';
  Number(json, box.y0);
  json += ',';
  Number(json, box.x1);
  json += ',';
  Number(json, box.y1);
  json += "],\"names\":[";
  for (size_t i = 0; i < n; ++i) json += (i > 0 ? "," : "") + JsonString(RobotName(i, n));
  json += "],\"colors\":[";
  for (size_t i = 0; i < n; ++i) json += (i > 0 ? ",\"" : "\"") + Hex(RobotColor(i)) + "\"";
  json += "],\"radii\":[";
  for (size_t i = 0; i < n; ++i) {
    if (i > 0) json += ',';
    Number(json, v.robot_radii[i]);
  }
  json += "],\"goals\":";
  FlatPoints(json, v.goals);
  json += ",\"obstacles\":[";
  for (size_t i = 0; i < v.obstacles.size(); ++i) {
    if (i > 0) json += ',';
    FlatPoints(json, v.obstacles[i]);
  }
  json += "],\"bounds\":";
  if (v.bounds) {
    json += '[';
    Number(json, v.bounds->first.x());
    json += ',';
    Number(json, v.bounds->first.y());
    json += ',';
    Number(json, v.bounds->second.x());
    json += ',';
    Number(json, v.bounds->second.y());
    json += ']';
  } else {
    json += "null";
  }
  json += ",\"collision\":" + (v.collision_part ? std::to_string(*v.collision_part) : "null");
  json += ",\"collision_color\":\"" + Hex(kCollisionColor) + "\",\"obstacle_fill\":\"" +
          Hex(kObstacleColor) + "\",\"obstacle_edge\":\"" + Hex(kObstacleEdgeColor) + "\"";
  json += ",\"motion\":" + MotionJson(v.motion);
  json += ",\"ghost\":" + (v.overlay ? MotionJson(*v.overlay) : std::string("null")) + "}";

  const size_t samples = Kept(v.motion.size()).size();
  std::string h = "<div class=\"ladder-viewer\" id=\"" + id +
                  "\" data-frame=\"0\" data-playing=\"false\">\n<canvas width=\"" +
                  std::to_string(kCanvasWidth) + "\" height=\"" + std::to_string(height) +
                  "\" role=\"img\" aria-label=\"" +
                  HtmlText(v.title.empty() ? "the motion" : v.title) + " (animated)\"></canvas>\n";
  h += "<div class=\"lv-controls\"><button type=\"button\" class=\"lv-play\" "
       "aria-pressed=\"false\">Play</button><input type=\"range\" class=\"lv-slider\" min=\"0\" "
       "max=\"" +
       std::to_string(samples - 1) +
       "\" step=\"1\" value=\"0\" aria-label=\"sample\"><label>speed <select class=\"lv-speed\">";
  for (const char* speed : {"0.25", "0.5", "1", "2", "4", "8"}) {
    h += std::string("<option value=\"") + speed + "\"" +
         (std::string(speed) == "1" ? " selected" : "") + ">" + speed + "x</option>";
  }
  h += "</select></label></div>\n<div class=\"lv-readout\"><span class=\"lv-time\">t = ";
  char t0[32];
  std::snprintf(t0, sizeof t0, "%.1f", v.motion.t.front());
  h += t0;
  h += "</span>";
  if (!v.motion.sigma.empty()) {
    for (size_t i = 0; i < n; ++i) {
      h += "<span class=\"lv-sigma\" data-robot=\"" + std::to_string(i) +
           "\" style=\"color:" + Hex(RobotColor(i)) + "\">sigma_" + RobotName(i, n) + "</span>";
    }
  }
  h += "</div>\n<div class=\"lv-legend\">";
  for (size_t i = 0; i < n; ++i) {
    h += "<span style=\"color:" + Hex(RobotColor(i)) + "\">&#9679; " + "robot " + RobotName(i, n) +
         "</span>";
  }
  h += "<span>&#9675; start, light: goal</span>";
  if (v.overlay) {
    h += "<span style=\"color:#707070\">- - " + HtmlText(v.overlay_label) + " (ghost)</span>";
  }
  h += "<span>1x plays the motion in " + std::to_string(static_cast<int>(kSecondsAt1x)) +
       " s</span></div>\n";
  // '<' and '>' never occur in the numbers; the strings are escaped (JsonString), so the data
  // cannot close its script element.
  h += "<script type=\"application/json\" class=\"lv-data\">" + json + "</script>\n</div>\n";
  return h;
}

}  // namespace ladder::reports
