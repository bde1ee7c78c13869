#include "scene_templates.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "error.h"
#include "instance.h"
#include "scene_model.h"
#include "text.h"

namespace ladder {
namespace {

constexpr double kPi = 3.141592653589793238462643383279502884;
// 2^53 - 1: the largest seed; a double holds every integer up to it exactly, and the next one
// above (2^53) too, so that a seed beyond the range is refused.
constexpr long long kMaxSeed = 9007199254740991LL;

// The payload's extent, turned by theta: its attachment points' bounding box.
struct Extent {
  Vec2 min = Vec2::Zero(), max = Vec2::Zero();
  double width() const { return max.x() - min.x(); }
  double height() const { return max.y() - min.y(); }
};

Extent ExtentAt(const std::vector<Vec2>& payload, double theta) {
  Extent e;
  bool first = true;
  for (const Vec2& q : payload) {
    const Vec2 p = Place(Pose{Vec2::Zero(), theta}, q);
    if (first) {
      e.min = e.max = p;
      first = false;
    } else {
      e.min = e.min.cwiseMin(p);
      e.max = e.max.cwiseMax(p);
    }
  }
  return e;
}

// The pose at theta that puts the centre of the payload's bounding box at `centre`.
Pose Centred(const std::vector<Vec2>& payload, double theta, const Vec2& centre) {
  const Extent e = ExtentAt(payload, theta);
  return Pose{centre - 0.5 * (e.min + e.max), theta};
}

std::vector<Vec2> Rectangle(double x0, double y0, double x1, double y1) {
  return {Vec2(x0, y0), Vec2(x1, y0), Vec2(x1, y1), Vec2(x0, y1)};
}

// The value of a length key, or `derived` when it is 0.
double OrDerived(double value, double derived) {
  return value > 0.0 ? value : derived;
}

[[noreturn]] void Refuse(const char* name, const std::string& what) {
  throw InputError(std::string("scene template '") + name + "': " + what);
}

// --- corridor-corner -------------------------------------------------------------------------

SceneTemplateOutput CorridorCorner(const SceneTemplateInput& in) {
  const double d = PayloadDiameter(in.payload);
  const double r = in.robot_radius;
  const double a = in.numbers[0];
  const double b = in.numbers[1];
  const double length_a = OrDerived(in.numbers[2], d + 2.0 * r + b);
  const double length_b = OrDerived(in.numbers[3], d + 2.0 * r + a);
  const double margin = 0.01 * d;
  const Extent along_x = ExtentAt(in.payload, 0.0);
  const Extent along_y = ExtentAt(in.payload, 0.5 * kPi);
  if (along_x.height() + 2.0 * r > a) {
    Refuse("corridor-corner", "the payload lying along leg A needs width_a >= " +
                                  FormatNumber(along_x.height() + 2.0 * r) +
                                  " (its extent across the leg plus both robots' radii), but "
                                  "width_a = " +
                                  FormatNumber(a) + "; widen leg A");
  }
  if (along_y.width() + 2.0 * r > b) {
    Refuse("corridor-corner", "the payload lying along leg B needs width_b >= " +
                                  FormatNumber(along_y.width() + 2.0 * r) +
                                  " (its extent across the leg plus both robots' radii), but "
                                  "width_b = " +
                                  FormatNumber(b) + "; widen leg B");
  }
  SceneTemplateOutput out;
  out.bounds_min = Vec2(-length_a, 0.0);
  out.bounds_max = Vec2(b, a + length_b);
  out.obstacles = {Rectangle(-length_a, a, 0.0, a + length_b)};
  out.start =
      Centred(in.payload, 0.0, Vec2(-length_a + r + margin + 0.5 * along_x.width(), 0.5 * a));
  out.goal = Centred(in.payload, 0.5 * kPi,
                     Vec2(0.5 * b, a + length_b - r - margin - 0.5 * along_y.height()));
  return out;
}

// --- doorway ---------------------------------------------------------------------------------

SceneTemplateOutput Doorway(const SceneTemplateInput& in) {
  const double d = PayloadDiameter(in.payload);
  const double r = in.robot_radius;
  const Extent along_x = ExtentAt(in.payload, 0.0);
  const double door = OrDerived(in.numbers[0], along_x.height() + 2.0 * r + 0.1 * d);
  const double wall = OrDerived(in.numbers[1], 0.1 * d);
  const double width = OrDerived(in.numbers[2], 2.0 * (1.25 * d + 2.0 * r) + wall);
  const double height = OrDerived(in.numbers[3], 1.5 * (d + 2.0 * r));
  if (!(door < height)) {
    Refuse("doorway", "door_width = " + FormatNumber(door) +
                          " leaves no wall in a room of room_height = " + FormatNumber(height) +
                          "; give a narrower door or a higher room");
  }
  if (!(wall < width)) {
    Refuse("doorway", "wall_thickness = " + FormatNumber(wall) +
                          " leaves no room in a room of room_width = " + FormatNumber(width) +
                          "; give a thinner wall or a wider room");
  }
  const double x0 = 0.5 * (width - wall);
  const double x1 = 0.5 * (width + wall);
  const double y0 = 0.5 * (height - door);
  const double y1 = 0.5 * (height + door);
  SceneTemplateOutput out;
  out.bounds_min = Vec2::Zero();
  out.bounds_max = Vec2(width, height);
  out.obstacles = {Rectangle(x0, 0.0, x1, y0), Rectangle(x0, y1, x1, height)};
  out.start = Centred(in.payload, 0.5 * kPi, Vec2(0.5 * x0, 0.5 * height));
  out.goal = Centred(in.payload, 0.5 * kPi, Vec2(0.5 * (x1 + width), 0.5 * height));
  return out;
}

// --- two-rooms -------------------------------------------------------------------------------

SceneTemplateOutput TwoRooms(const SceneTemplateInput& in) {
  const double d = PayloadDiameter(in.payload);
  const double r = in.robot_radius;
  const Extent along_x = ExtentAt(in.payload, 0.0);
  const double room_w = OrDerived(in.numbers[0], 1.5 * (d + 2.0 * r));
  const double room_h = OrDerived(in.numbers[1], 2.0 * (d + 2.0 * r));
  const double length = OrDerived(in.numbers[2], d);
  const double corridor = OrDerived(in.numbers[3], along_x.height() + 2.0 * r + 0.2 * d);
  if (!(corridor < room_h)) {
    Refuse("two-rooms", "corridor_width = " + FormatNumber(corridor) +
                            " is not narrower than the rooms (room_height = " +
                            FormatNumber(room_h) + "); give a narrower corridor or higher rooms");
  }
  const double y0 = 0.5 * (room_h - corridor);
  const double y1 = 0.5 * (room_h + corridor);
  SceneTemplateOutput out;
  out.bounds_min = Vec2::Zero();
  out.bounds_max = Vec2(2.0 * room_w + length, room_h);
  out.obstacles = {Rectangle(room_w, 0.0, room_w + length, y0),
                   Rectangle(room_w, y1, room_w + length, room_h)};
  out.start = Centred(in.payload, 0.5 * kPi, Vec2(0.5 * room_w, 0.5 * room_h));
  out.goal = Centred(in.payload, 0.5 * kPi, Vec2(1.5 * room_w + length, 0.5 * room_h));
  return out;
}

// --- random-polygons -------------------------------------------------------------------------

// The scene of one obstacle and the payload's robots, for the rejection test.
Scene ProbeScene(const SceneTemplateInput& in, std::vector<Vec2> obstacle) {
  Scene scene;
  scene.attachment = in.payload;
  scene.robots.assign(in.payload.size(), RobotSpec{1.0, HUGE_VAL, in.robot_radius});
  scene.obstacles = {std::move(obstacle)};
  return scene;
}

std::vector<Vec2> Placed(const Pose& pose, const std::vector<Vec2>& payload) {
  std::vector<Vec2> out;
  out.reserve(payload.size());
  for (const Vec2& q : payload) out.push_back(Place(pose, q));
  return out;
}

SceneTemplateOutput RandomPolygons(const SceneTemplateInput& in) {
  const double d = PayloadDiameter(in.payload);
  const double r = in.robot_radius;
  const uint64_t seed = static_cast<uint64_t>(in.integers[0]);
  const int64_t count = in.integers[1];
  const double size_min = OrDerived(in.numbers[2], 0.1 * d);
  const double size_max = OrDerived(in.numbers[3], std::max(size_min, 0.3 * d));
  const double width = OrDerived(in.numbers[4], 5.0 * (d + 2.0 * r));
  const double height = OrDerived(in.numbers[5], 2.5 * (d + 2.0 * r));
  if (size_min > size_max) {
    Refuse("random-polygons", "size_min = " + FormatNumber(size_min) +
                                  " is larger than size_max = " + FormatNumber(size_max) +
                                  "; give size_min <= size_max");
  }
  if (!(2.0 * size_max < std::min(width, height))) {
    Refuse("random-polygons", "polygons of size_max = " + FormatNumber(size_max) +
                                  " (circumradius) do not fit a field of " + FormatNumber(width) +
                                  " by " + FormatNumber(height) +
                                  "; give smaller polygons or a larger field");
  }
  const Extent along_x = ExtentAt(in.payload, 0.0);
  const double margin = 0.05 * d;  // from the bounds
  const double clear = 0.25 * d;   // from the polygons
  SceneTemplateOutput out;
  out.bounds_min = Vec2::Zero();
  out.bounds_max = Vec2(width, height);
  out.start = Centred(in.payload, 0.0, Vec2(r + margin + 0.5 * along_x.width(), 0.5 * height));
  out.goal =
      Centred(in.payload, 0.0, Vec2(width - r - margin - 0.5 * along_x.width(), 0.5 * height));
  const std::vector<Vec2> start = Placed(out.start, in.payload);
  const std::vector<Vec2> goal = Placed(out.goal, in.payload);
  std::mt19937_64 rng(seed);
  auto unit = [&rng] { return UnitDouble(rng()); };
  const int64_t attempts = 100 * count + 100;
  for (int64_t attempt = 0;
       attempt < attempts && static_cast<int64_t>(out.obstacles.size()) < count; ++attempt) {
    const int sides = 3 + static_cast<int>(rng() % 6);  // 3 to 8 vertices
    const double radius = size_min + unit() * (size_max - size_min);
    const Vec2 centre(radius + unit() * (width - 2.0 * radius),
                      radius + unit() * (height - 2.0 * radius));
    const double phase = unit() * 2.0 * kPi;
    // Vertices on a circle, one in each of `sides` equal sectors (away from the sector's ends):
    // a convex polygon, its angles distinct.
    std::vector<Vec2> polygon;
    for (int i = 0; i < sides; ++i) {
      const double angle = phase + (i + 0.1 + 0.8 * unit()) * 2.0 * kPi / sides;
      polygon.emplace_back(centre + radius * Vec2(std::cos(angle), std::sin(angle)));
    }
    const Scene probe = ProbeScene(in, polygon);
    if (Clearance(probe, start, start) < clear || Clearance(probe, goal, goal) < clear) continue;
    out.obstacles.push_back(std::move(polygon));
  }
  if (static_cast<int64_t>(out.obstacles.size()) < count) {
    Refuse("random-polygons", "placed only " + std::to_string(out.obstacles.size()) +
                                  " of count = " + std::to_string(count) +
                                  " polygons clear of the start and goal in " +
                                  std::to_string(attempts) +
                                  " draws; give fewer or smaller polygons, or a larger field");
  }
  return out;
}

// --- maze ------------------------------------------------------------------------------------

SceneTemplateOutput Maze(const SceneTemplateInput& in) {
  const double d = PayloadDiameter(in.payload);
  const double r = in.robot_radius;
  const int64_t rows = in.integers[0];
  const int64_t columns = in.integers[1];
  const double wall = OrDerived(in.numbers[3], 0.05 * d);
  const double cell = OrDerived(in.numbers[2], 1.1 * d + 2.0 * r + wall);
  const uint64_t seed = static_cast<uint64_t>(in.integers[4]);
  if (!(wall < cell)) {
    Refuse("maze", "wall_thickness = " + FormatNumber(wall) + " leaves nothing of a cell of " +
                       "cell_size = " + FormatNumber(cell) +
                       "; give thinner walls or larger cells");
  }
  const auto n_rows = static_cast<size_t>(rows);
  const auto n_columns = static_cast<size_t>(columns);
  // east[i][j]: the wall between cell (i, j) and (i, j + 1); north[i][j]: between (i, j) and
  // (i + 1, j). Row 0 is the bottom, column 0 the left.
  std::vector<std::vector<bool>> east(n_rows, std::vector<bool>(n_columns, true));
  std::vector<std::vector<bool>> north(n_rows, std::vector<bool>(n_columns, true));
  std::vector<std::vector<bool>> visited(n_rows, std::vector<bool>(n_columns, false));
  std::mt19937_64 rng(seed);
  std::vector<std::pair<size_t, size_t>> stack = {{0, 0}};
  visited[0][0] = true;
  while (!stack.empty()) {
    const auto [i, j] = stack.back();
    // The unvisited neighbours in a fixed order: left, right, below, above.
    std::vector<std::pair<size_t, size_t>> next;
    if (j > 0 && !visited[i][j - 1]) next.emplace_back(i, j - 1);
    if (j + 1 < n_columns && !visited[i][j + 1]) next.emplace_back(i, j + 1);
    if (i > 0 && !visited[i - 1][j]) next.emplace_back(i - 1, j);
    if (i + 1 < n_rows && !visited[i + 1][j]) next.emplace_back(i + 1, j);
    if (next.empty()) {
      stack.pop_back();
      continue;
    }
    const auto [ni, nj] = next[rng() % next.size()];
    if (ni == i) {
      east[i][std::min(j, nj)] = false;
    } else {
      north[std::min(i, ni)][j] = false;
    }
    visited[ni][nj] = true;
    stack.emplace_back(ni, nj);
  }
  const double w = static_cast<double>(columns) * cell;
  const double h = static_cast<double>(rows) * cell;
  const double half = 0.5 * wall;
  SceneTemplateOutput out;
  out.bounds_min = Vec2::Zero();
  out.bounds_max = Vec2(w, h);
  for (size_t i = 0; i < n_rows; ++i) {
    for (size_t j = 0; j < n_columns; ++j) {
      const double x0 = static_cast<double>(j) * cell;
      const double y0 = static_cast<double>(i) * cell;
      if (j + 1 < n_columns && east[i][j]) {
        out.obstacles.push_back(Rectangle(x0 + cell - half, std::max(0.0, y0 - half),
                                          x0 + cell + half, std::min(h, y0 + cell + half)));
      }
      if (i + 1 < n_rows && north[i][j]) {
        out.obstacles.push_back(Rectangle(std::max(0.0, x0 - half), y0 + cell - half,
                                          std::min(w, x0 + cell + half), y0 + cell + half));
      }
    }
  }
  out.start = Centred(in.payload, 0.0, Vec2(0.5 * cell, 0.5 * cell));
  out.goal = Centred(in.payload, 0.0, Vec2(w - 0.5 * cell, h - 0.5 * cell));
  return out;
}

}  // namespace

const std::vector<SceneTemplate>& SceneTemplates() {
  constexpr double kMin = kMinMagnitude;
  constexpr double kMax = kMaxMagnitude;
  static const std::vector<SceneTemplate> templates = {
      {"corridor-corner",
       "a right-angled corner of two corridors: leg A along x, leg B along y, the inner corner at "
       "(0, width_a)",
       {DoubleParam("width_a", 100.0, kMin, kMax,
                    "corridor-corner: leg A's width, its free region y in [0, width_a]"),
        DoubleParam("width_b", 100.0, kMin, kMax,
                    "corridor-corner: leg B's width, its free region x in [0, width_b]"),
        DoubleParam("length_a", 0.0, 0.0, kMax,
                    "corridor-corner: leg A's length left of the corner, x from -length_a (0: "
                    "derived, diameter + 2 r + width_b)"),
        DoubleParam("length_b", 0.0, 0.0, kMax,
                    "corridor-corner: leg B's length above leg A, y up to width_a + length_b (0: "
                    "derived, diameter + 2 r + width_a)")},
       CorridorCorner},
      {"doorway",
       "a room split by a wall across it with a door narrower than the payload: start and goal "
       "parallel to the wall, one on each side",
       {DoubleParam("door_width", 0.0, 0.0, kMax,
                    "doorway: the door's width (0: derived, the payload's extent across its x "
                    "axis + 2 r + diameter / 10)"),
        DoubleParam("wall_thickness", 0.0, 0.0, kMax,
                    "doorway: the wall's thickness (0: derived, diameter / 10)"),
        DoubleParam("room_width", 0.0, 0.0, kMax,
                    "doorway: the room's width across the wall (0: derived, 2 (1.25 diameter + "
                    "2 r) + wall_thickness)"),
        DoubleParam("room_height", 0.0, 0.0, kMax,
                    "doorway: the room's height along the wall (0: derived, 1.5 (diameter + "
                    "2 r))")},
       Doorway},
      {"two-rooms",
       "two rooms joined by a corridor; start in the left room, goal in the right, both across the "
       "corridor",
       {DoubleParam("room_width", 0.0, 0.0, kMax,
                    "two-rooms: each room's width (0: derived, 1.5 (diameter + 2 r))"),
        DoubleParam("room_height", 0.0, 0.0, kMax,
                    "two-rooms: each room's height (0: derived, 2 (diameter + 2 r))"),
        DoubleParam("corridor_length", 0.0, 0.0, kMax,
                    "two-rooms: the corridor's length between the rooms (0: derived, the "
                    "diameter)"),
        DoubleParam("corridor_width", 0.0, 0.0, kMax,
                    "two-rooms: the corridor's width (0: derived, the payload's extent across "
                    "its x axis + 2 r + diameter / 5)")},
       TwoRooms},
      {"random-polygons",
       "a seeded field of random convex polygons, none near the start (left) or the goal (right)",
       {IntParam("seed", 1, 0, kMaxSeed,
                 "random-polygons: the seed of std::mt19937_64, the same field on every platform"),
        IntParam("count", 12, 0, 10000, "random-polygons: how many polygons"),
        DoubleParam("size_min", 0.0, 0.0, kMax,
                    "random-polygons: the smallest circumradius (0: derived, diameter / 10)"),
        DoubleParam("size_max", 0.0, 0.0, kMax,
                    "random-polygons: the largest circumradius (0: derived, 0.3 diameter)"),
        DoubleParam("width", 0.0, 0.0, kMax,
                    "random-polygons: the field's width, x in [0, width] (0: derived, 5 "
                    "(diameter + 2 r))"),
        DoubleParam("height", 0.0, 0.0, kMax,
                    "random-polygons: the field's height, y in [0, height] (0: derived, 2.5 "
                    "(diameter + 2 r))")},
       RandomPolygons},
      {"maze",
       "a maze of rows x columns cells made by a seeded depth-first search; start in the bottom "
       "left cell, goal in the top right",
       {IntParam("rows", 3, 1, 64, "maze: the number of rows of cells"),
        IntParam("columns", 4, 1, 64, "maze: the number of columns of cells"),
        DoubleParam("cell_size", 0.0, 0.0, kMax,
                    "maze: a cell's side (0: derived, 1.1 diameter + 2 r + wall_thickness, room "
                    "to turn in)"),
        DoubleParam("wall_thickness", 0.0, 0.0, kMax,
                    "maze: the walls' thickness (0: derived, diameter / 20)"),
        IntParam("seed", 1, 0, kMaxSeed,
                 "maze: the seed of std::mt19937_64, the same maze on every platform")},
       Maze},
  };
  return templates;
}

const SceneTemplate* FindSceneTemplate(std::string_view name) {
  for (const SceneTemplate& t : SceneTemplates()) {
    if (name == t.name) return &t;
  }
  return nullptr;
}

std::string SceneTemplateNames() {
  std::string out;
  for (const SceneTemplate& t : SceneTemplates())
    out += (out.empty() ? "" : ", ") + std::string(t.name);
  return out;
}

std::string SceneTemplatesDeclaring(std::string_view key) {
  std::string out;
  for (const SceneTemplate& t : SceneTemplates()) {
    for (const ParamSpec& k : t.keys) {
      if (key == k.spec.name) out += (out.empty() ? "" : " and ") + std::string(t.name);
    }
  }
  return out;
}

const std::vector<std::string>& SceneTemplateKeyNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const SceneTemplate& t : SceneTemplates()) {
      for (const ParamSpec& k : t.keys) {
        if (std::find(out.begin(), out.end(), k.spec.name) == out.end())
          out.emplace_back(k.spec.name);
      }
    }
    return out;
  }();
  return names;
}

Scene BuildTemplateScene(const SceneSpec& spec, const InstanceSpec* instance, double dt) {
  const SceneTemplate* t = FindSceneTemplate(spec.template_name);
  if (t == nullptr) throw std::logic_error("no scene template " + spec.template_name);
  SceneSpec s = spec;
  if (!s.has_payload()) {
    if (instance == nullptr) throw std::logic_error("a scene template without a payload");
    // The paper's segment and robots, as SceneOfInstance makes them.
    const double half = 0.5 * instance->ladder_length;
    s.payload = {Vec2(-half, 0.0), Vec2(half, 0.0)};
    s.max_speed = instance->max_speed;
    s.max_speeds = {instance->speed_a(), instance->speed_b()};
    s.robot_radius = instance->robot_radius;
    s.robot_radii.clear();
    s.max_accel = HUGE_VAL;
    s.max_accels.clear();
  }
  SceneTemplateInput in;
  in.payload = s.payload;
  in.robot_radius = s.robot_radius;
  if (!s.robot_radii.empty()) {
    in.robot_radius = 0.0;
    for (double r : s.robot_radii) in.robot_radius = std::max(in.robot_radius, r);
  }
  in.numbers = s.template_numbers;
  in.integers = s.template_integers;
  // The payload's diameter is checked by BuildScene; a template needs a finite, positive one.
  const double diameter = PayloadDiameter(in.payload);
  if (!(diameter >= kMinMagnitude && diameter <= kMaxMagnitude)) return BuildScene(s, nullptr, dt);
  const SceneTemplateOutput made = t->generate(in);
  s.obstacles = made.obstacles;
  s.obstacles.insert(s.obstacles.end(), spec.obstacles.begin(), spec.obstacles.end());
  if (!spec.has_bounds) {
    s.has_bounds = true;
    s.bounds_min = made.bounds_min;
    s.bounds_max = made.bounds_max;
  }
  if (!spec.has_start_pose && spec.start_points.empty()) {
    s.has_start_pose = true;
    s.start_pose = made.start;
  }
  if (!spec.has_goal_pose && spec.goal_points.empty()) {
    s.has_goal_pose = true;
    s.goal_pose = made.goal;
  }
  try {
    return BuildScene(s, nullptr, dt);
  } catch (const InputError& e) {
    throw InputError(std::string("scene template '") + t->name + "': " + e.what());
  }
}

double PayloadDiameter(const std::vector<Vec2>& payload) {
  double d = 0.0;
  for (size_t i = 0; i < payload.size(); ++i) {
    for (size_t j = i + 1; j < payload.size(); ++j)
      d = std::max(d, (payload[i] - payload[j]).norm());
  }
  return d;
}

double UnitDouble(uint64_t raw) {
  return static_cast<double>(raw >> 11) * 0x1.0p-53;
}

}  // namespace ladder
