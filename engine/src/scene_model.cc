#include "scene_model.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include <nlohmann/json.hpp>

#include "error.h"
#include "instance.h"
#include "plugin_registry.h"
#include "scene_geometry.h"
#include "sha256.h"
#include "text.h"

namespace ladder {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

double Cross(const Vec2& a, const Vec2& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// The signed distance of p from the line through a and b (positive on its left).
double LineDistance(const Vec2& a, const Vec2& b, const Vec2& p) {
  const double length = (b - a).norm();
  return length == 0.0 ? (p - a).norm() : Cross(b - a, p - a) / length;
}

// Whether [a, b] and [c, d] cross by more than `tolerance`: each segment's ends lie on opposite
// sides of the other's line, each farther than the tolerance from it.
bool CrossDeeply(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d, double tolerance) {
  auto opposite = [tolerance](double u, double v) {
    return (u < -tolerance && v > tolerance) || (u > tolerance && v < -tolerance);
  };
  return opposite(LineDistance(c, d, a), LineDistance(c, d, b)) &&
         opposite(LineDistance(a, b, c), LineDistance(a, b, d));
}

// The payload's outline: its edges, as pairs of attachment indices (one edge for a segment).
template <class Visit>
void ForEachPayloadEdge(const std::vector<Vec2>& attachment, Visit visit) {
  const size_t n = attachment.size();
  if (n == 2) {
    visit(attachment[0], attachment[1]);
    return;
  }
  for (size_t i = 0; i < n; ++i) visit(attachment[i], attachment[(i + 1) % n]);
}

template <class Visit>
void ForEachEdge(const std::vector<Vec2>& polygon, Visit visit) {
  for (size_t i = 0; i < polygon.size(); ++i) visit(polygon[i], polygon[(i + 1) % polygon.size()]);
}

// Signed distance of p to the inside of the bounds' box: positive inside, negative outside.
double BoundsDistance(const Scene& scene, const Vec2& p) {
  return std::min({p.x() - scene.bounds_min.x(), scene.bounds_max.x() - p.x(),
                   p.y() - scene.bounds_min.y(), scene.bounds_max.y() - p.y()});
}

bool PayloadMeets(const std::vector<Vec2>& attachment, const std::vector<Vec2>& obstacle,
                  double tolerance) {
  bool meets = false;
  ForEachPayloadEdge(attachment, [&](const Vec2& a, const Vec2& b) {
    ForEachEdge(obstacle, [&](const Vec2& c, const Vec2& d) {
      meets = meets || CrossDeeply(a, b, c, d, tolerance);
    });
  });
  if (meets) return true;
  for (const Vec2& q : attachment) {
    if (SignedDistance(q, obstacle) < -tolerance) return true;
  }
  if (attachment.size() >= 3) {
    for (const Vec2& v : obstacle) {
      if (SignedDistance(v, attachment) < -tolerance) return true;
    }
  }
  return false;
}

}  // namespace

uint32_t Scene::Needs() const {
  uint32_t needs = 0;
  if (robot_count() > 2) needs |= LADDER_SCENE_MANY_ROBOTS;
  for (const RobotSpec& r : robots) {
    const RobotSpec& first = robots.front();
    if (r.max_speed != first.max_speed || r.max_accel != first.max_accel ||
        r.radius != first.radius) {
      needs |= LADDER_SCENE_UNEQUAL_ROBOTS;
    }
  }
  if (!obstacles.empty() || has_bounds) needs |= LADDER_SCENE_OBSTACLES;
  return needs;
}

namespace {

// Robot i's start or goal points: placed by the pose, or as given and checked to be a rigid image
// of the payload. `which` is "start" or "goal".
void PlaceRobots(const SceneSpec& spec, const Scene& scene, bool start, std::vector<Vec2>* points,
                 Pose* pose) {
  const char* which = start ? "start" : "goal";
  const bool has_pose = start ? spec.has_start_pose : spec.has_goal_pose;
  const std::vector<Vec2>& given = start ? spec.start_points : spec.goal_points;
  const size_t n = scene.robot_count();
  if (has_pose && !given.empty()) {
    throw InputError(std::string("[scene] gives both ") + which + " and " + which +
                     "_points; give the payload's " + which + " pose [x, y, theta_deg] or each " +
                     "robot's " + which + " point, not both");
  }
  if (has_pose) {
    *pose = start ? spec.start_pose : spec.goal_pose;
    points->clear();
    for (const Vec2& q : scene.attachment) points->push_back(Place(*pose, q));
    return;
  }
  if (given.empty()) {
    throw InputError(std::string("[scene] gives no ") + which + ": give " + which +
                     " = [x, y, theta_deg] (the payload's pose) or " + which +
                     "_points = [[x, y], ...] (one point per attachment point)");
  }
  if (given.size() != n) {
    throw InputError(std::string("[scene] ") + which + "_points has " +
                     std::to_string(given.size()) + " points but the payload has " +
                     std::to_string(n) + " attachment points; give one point per robot");
  }
  *pose = RigidFit(scene.attachment, given);
  const double allowed = kRigidityRelTolerance * scene.reference_length;
  for (size_t i = 0; i < n; ++i) {
    const double off = (Place(*pose, scene.attachment[i]) - given[i]).norm();
    if (!(off <= allowed)) {
      throw InputError(
          std::string("[scene] ") + which + "_points are not congruent with the payload: point " +
          std::to_string(i) + " " + PointText(given[i]) + " is " + FormatNumber(off) +
          " from the best rigid placement of the payload " +
          PointText(Place(*pose, scene.attachment[i])) + " (allowed: " + FormatNumber(allowed) +
          ", 1e-6 of the payload's diameter); give points of a rigid image of the "
          "payload, or a pose");
    }
  }
  *points = given;
}

// The per-robot values of one capability: the list (n entries) or the scalar for every robot.
std::vector<double> PerRobot(const std::vector<double>& list, double scalar, size_t n,
                             const char* key) {
  if (list.empty()) return std::vector<double>(n, scalar);
  if (list.size() != n) {
    throw InputError(std::string("[scene] ") + key + " has " + std::to_string(list.size()) +
                     " values but the payload has " + std::to_string(n) +
                     " attachment points; give one value per robot");
  }
  return list;
}

// Refuses a state of the scene in collision: robots at `points`, the payload through them.
void CheckFree(const Scene& scene, const std::vector<Vec2>& points, const char* which) {
  if (auto hit = FindCollision(scene, points, points)) {
    throw InputError(std::string("the scene's ") + which +
                     " is in collision: " + PartName(scene, hit->part) + " meets " + hit->with +
                     "; move the payload's " + which + " or the obstacle");
  }
}

}  // namespace

Scene BuildScene(const SceneSpec& spec, const Instance* instance, double dt) {
  Scene scene;
  if (spec.has_payload()) {
    scene.attachment = spec.payload;
    const size_t n = scene.robot_count();
    for (size_t i = 0; i < n; ++i) {
      for (size_t j = i + 1; j < n; ++j) {
        scene.reference_length =
            std::max(scene.reference_length, (scene.attachment[i] - scene.attachment[j]).norm());
      }
    }
    // Within the range a ladder's length has (kMinMagnitude to kMaxMagnitude), so that sigma, the
    // spring law and the extent checks below have a finite, nonzero scale.
    if (!(scene.reference_length >= kMinMagnitude && scene.reference_length <= kMaxMagnitude)) {
      throw InputError(
          "the payload's diameter (the largest distance between two of its points) "
          "is " +
          FormatNumber(scene.reference_length) + ", outside [" + FormatNumber(kMinMagnitude) +
          ", " + FormatNumber(kMaxMagnitude) + "]; rescale the payload's points");
    }
    PlaceRobots(spec, scene, true, &scene.start, &scene.start_pose);
    PlaceRobots(spec, scene, false, &scene.goal, &scene.goal_pose);
    const std::vector<double> speeds = PerRobot(spec.max_speeds, spec.max_speed, n, "max_speeds");
    const std::vector<double> radii =
        PerRobot(spec.robot_radii, spec.robot_radius, n, "robot_radii");
    const std::vector<double> accels = PerRobot(spec.max_accels, spec.max_accel, n, "max_accels");
    for (size_t i = 0; i < n; ++i)
      scene.robots.push_back(RobotSpec{speeds[i], accels[i], radii[i]});
  } else {
    if (instance == nullptr) throw std::logic_error("BuildScene without a payload or an instance");
    scene = SceneOfInstance(*instance);
  }
  scene.dt = dt;
  scene.obstacles = spec.obstacles;
  scene.has_bounds = spec.has_bounds;
  scene.bounds_min = spec.bounds_min;
  scene.bounds_max = spec.bounds_max;
  scene.contact_tolerance = spec.contact_tolerance;
  // The arithmetic of a run stays far from overflow (as ValidateInstance keeps the paper's).
  const double extent = kMaxExtentInLadderLengths * scene.reference_length;
  for (const std::vector<Vec2>* list : {&scene.start, &scene.goal}) {
    for (const Vec2& p : *list) {
      if (!(p.cwiseAbs().maxCoeff() <= extent)) {
        throw InputError("the scene's point " + PointText(p) + " lies beyond " +
                         FormatNumber(kMaxExtentInLadderLengths) +
                         " payload diameters from the origin; move the scene nearer the origin "
                         "or rescale it");
      }
    }
  }
  // Obstacles and bounds too: the collision checks and the pictures work with their differences.
  const auto far = [&](const Vec2& p) { return !(p.cwiseAbs().maxCoeff() <= extent); };
  for (size_t k = 0; k < scene.obstacles.size(); ++k) {
    for (const Vec2& p : scene.obstacles[k]) {
      if (far(p)) {
        throw InputError("scene.obstacles[" + std::to_string(k) + "] has the point " +
                         PointText(p) + ", beyond " + FormatNumber(kMaxExtentInLadderLengths) +
                         " payload diameters from the origin; move the obstacle nearer or "
                         "rescale the scene");
      }
    }
  }
  if (scene.has_bounds && (far(scene.bounds_min) || far(scene.bounds_max))) {
    throw InputError("scene.bounds reach beyond " + FormatNumber(kMaxExtentInLadderLengths) +
                     " payload diameters from the origin; give bounds nearer the scene, or none "
                     "for an unbounded plane");
  }
  for (size_t i = 0; i < scene.robot_count(); ++i) {
    if (!(scene.robots[i].max_speed * dt <= extent)) {
      throw InputError("robot " + std::to_string(i) +
                       "'s step max_speed * dt = " + FormatNumber(scene.robots[i].max_speed * dt) +
                       " crosses more than " + FormatNumber(kMaxExtentInLadderLengths) +
                       " payload diameters; lower the speed or run.dt");
    }
  }
  CheckFree(scene, scene.start, "start");
  CheckFree(scene, scene.goal, "goal");
  return scene;
}

Scene SceneOfInstance(const Instance& instance) {
  Scene scene;
  const double half = 0.5 * instance.ladder_length;
  scene.attachment = {Vec2(-half, 0.0), Vec2(half, 0.0)};
  const RobotSpec robot{instance.max_speed, kInfinity, instance.robot_radius};
  scene.robots = {robot, robot};
  scene.start = {instance.a_start, instance.b_start};
  scene.goal = {instance.a_goal, instance.b_goal};
  scene.start_pose = RigidFit(scene.attachment, scene.start);
  scene.goal_pose = RigidFit(scene.attachment, scene.goal);
  scene.reference_length = instance.ladder_length;
  scene.dt = instance.dt;
  return scene;
}

Scene SceneOfInstance(const Instance& instance, const InstanceSpec& spec) {
  Scene scene = SceneOfInstance(instance);
  scene.robots[0].max_speed = spec.speed_a();
  scene.robots[1].max_speed = spec.speed_b();
  return scene;
}

namespace {

// "a", "a and b", "a, b and c".
std::string JoinAsList(const std::vector<std::string>& names) {
  std::string out;
  for (size_t i = 0; i < names.size(); ++i) {
    out += (i == 0 ? "" : i + 1 == names.size() ? " and " : ", ") + names[i];
  }
  return out;
}

}  // namespace

std::string SceneNeedsText(uint32_t bits) {
  std::vector<std::string> names;
  if ((bits & LADDER_SCENE_MANY_ROBOTS) != 0) names.emplace_back("more than two robots");
  if ((bits & LADDER_SCENE_UNEQUAL_ROBOTS) != 0) {
    names.emplace_back("robots of different capabilities");
  }
  if ((bits & LADDER_SCENE_OBSTACLES) != 0) names.emplace_back("obstacles or workspace bounds");
  return JoinAsList(names);
}

std::string SceneRequiresText(uint32_t bits) {
  std::vector<std::string> names;
  if ((bits & LADDER_REQUIRES_MAX_ACCEL) != 0) names.emplace_back("every robot's max acceleration");
  return JoinAsList(names);
}

std::optional<std::string> WhyPluginCannotRun(const PluginInfo& plugin, const Scene& scene,
                                              const std::string& role) {
  const uint32_t needs = scene.Needs();
  if (!plugin.HasSceneFunctions()) {
    if (needs == 0) return std::nullopt;
    return role + " handles only the paper's scene (two equal robots, a segment, the empty " +
           "plane: it has no scene functions of plugin ABI 1.4), but this scene has " +
           SceneNeedsText(needs) + "; choose a " + KindName(plugin.kind()) +
           " that handles such scenes ('ladder plugins' lists the scenes each handles beyond the "
           "paper's)";
  }
  const uint32_t missing = needs & ~plugin.SceneSupport();
  if (missing != 0) {
    return role + " does not declare that it handles " + SceneNeedsText(missing) +
           ", which this scene has; choose a " + KindName(plugin.kind()) +
           " that does ('ladder plugins' lists the scenes each handles beyond the paper's)";
  }
  const uint32_t requires_bits = plugin.SceneRequires();
  if ((requires_bits & LADDER_REQUIRES_MAX_ACCEL) != 0) {
    std::vector<std::string> lacking;
    for (size_t i = 0; i < scene.robot_count(); ++i) {
      if (!std::isfinite(scene.robots[i].max_accel)) lacking.push_back(std::to_string(i));
    }
    if (!lacking.empty()) {
      const std::string who = lacking.size() == scene.robot_count() ? "no robot has one"
                              : lacking.size() == 1
                                  ? "robot " + lacking.front() + " has none"
                                  : "robots " + JoinAsList(lacking) + " have none";
      return role + " requires " + SceneRequiresText(LADDER_REQUIRES_MAX_ACCEL) + ", but " + who +
             "; give scene.max_accel (one for every robot) or scene.max_accels (one per robot) "
             "in a [scene] with a payload (docs/scenes.md)";
    }
  }
  return std::nullopt;
}

SceneC::SceneC(const Scene& scene) {
  const size_t n = scene.robot_count();
  for (size_t i = 0; i < n; ++i) {
    attachment_.push_back(ToC(scene.attachment[i]));
    start_.push_back(ToC(scene.start[i]));
    goal_.push_back(ToC(scene.goal[i]));
    const RobotSpec& r = scene.robots[i];
    robots_.push_back(ladder_robot_spec{r.max_speed, r.max_accel, r.radius});
  }
  size_t total = 0;
  for (const auto& o : scene.obstacles) total += o.size();
  vertices_.reserve(total);
  for (const auto& o : scene.obstacles) {
    const size_t first = vertices_.size();
    for (const Vec2& v : o) vertices_.push_back(ToC(v));
    polygons_.push_back(ladder_polygon{vertices_.data() + first, static_cast<uint32_t>(o.size())});
  }
  c_.struct_size = sizeof(ladder_scene);
  c_.robot_count = static_cast<uint32_t>(n);
  c_.attachment = attachment_.data();
  c_.robots = robots_.data();
  c_.start = start_.data();
  c_.goal = goal_.data();
  c_.start_pose = ToC(scene.start_pose);
  c_.goal_pose = ToC(scene.goal_pose);
  c_.reference_length = scene.reference_length;
  c_.obstacles = polygons_.empty() ? nullptr : polygons_.data();
  c_.obstacle_count = static_cast<uint32_t>(polygons_.size());
  c_.has_bounds = scene.has_bounds ? 1 : 0;
  c_.bounds_min = ToC(scene.bounds_min);
  c_.bounds_max = ToC(scene.bounds_max);
  c_.dt = scene.dt;
}

double SceneDistance(const Scene& scene, const Vec2& p) {
  double d = scene.has_bounds ? BoundsDistance(scene, p) : kInfinity;
  for (const auto& o : scene.obstacles) d = std::min(d, SignedDistance(p, o));
  return d;
}

double SceneRay(const Scene& scene, const Vec2& origin, const Vec2& direction,
                double max_distance) {
  const double length = direction.norm();
  double best = max_distance;
  auto edge = [&](const Vec2& u, const Vec2& v) {
    if (length == 0.0) {
      if (DistanceToSegment(origin, u, v) == 0.0) best = std::min(best, 0.0);
      return;
    }
    const Vec2 d = direction / length, e = v - u;
    const double denominator = Cross(d, e);
    if (denominator == 0.0) return;  // parallel: a collinear edge is met at its other edges' ends
    const Vec2 w = u - origin;
    const double s = Cross(w, e) / denominator;  // along the ray
    const double t = Cross(w, d) / denominator;  // along the edge
    if (s >= 0.0 && t >= 0.0 && t <= 1.0) best = std::min(best, s);
  };
  for (const auto& o : scene.obstacles) ForEachEdge(o, edge);
  if (scene.has_bounds) {
    const Vec2 lo = scene.bounds_min, hi = scene.bounds_max;
    ForEachEdge({lo, Vec2(hi.x(), lo.y()), hi, Vec2(lo.x(), hi.y())}, edge);
  }
  return best;
}

std::optional<CollisionIndex> FindCollisionIndex(const Scene& scene,
                                                 const std::vector<Vec2>& positions,
                                                 const std::vector<Vec2>& attachment) {
  const double tolerance = scene.contact_tolerance;
  const size_t n = scene.robot_count();
  for (size_t i = 0; i < n; ++i) {
    const double r = scene.robots[i].radius;
    if (scene.has_bounds && BoundsDistance(scene, positions[i]) < r - tolerance) {
      return CollisionIndex{i, -1};
    }
    for (size_t k = 0; k < scene.obstacles.size(); ++k) {
      if (DiscOverlaps(positions[i], r, scene.obstacles[k], tolerance)) {
        return CollisionIndex{i, static_cast<int64_t>(k)};
      }
    }
  }
  if (scene.has_bounds) {
    for (const Vec2& q : attachment) {
      if (BoundsDistance(scene, q) < -tolerance) return CollisionIndex{n, -1};
    }
  }
  for (size_t k = 0; k < scene.obstacles.size(); ++k) {
    if (PayloadMeets(attachment, scene.obstacles[k], tolerance)) {
      return CollisionIndex{n, static_cast<int64_t>(k)};
    }
  }
  return std::nullopt;
}

std::optional<Collision> FindCollision(const Scene& scene, const std::vector<Vec2>& positions,
                                       const std::vector<Vec2>& attachment) {
  const std::optional<CollisionIndex> found = FindCollisionIndex(scene, positions, attachment);
  if (!found) return std::nullopt;
  return Collision{found->part, found->obstacle < 0
                                    ? std::string("the workspace bounds")
                                    : "obstacle " + std::to_string(found->obstacle)};
}

double Clearance(const Scene& scene, const std::vector<Vec2>& positions,
                 const std::vector<Vec2>& attachment) {
  if (FindCollision(scene, positions, attachment)) return 0.0;
  return ClearanceOfFreeState(scene, positions, attachment);
}

double ClearanceOfFreeState(const Scene& scene, const std::vector<Vec2>& positions,
                            const std::vector<Vec2>& attachment) {
  double best = kInfinity;
  for (size_t i = 0; i < scene.robot_count(); ++i) {
    const double r = scene.robots[i].radius;
    if (scene.has_bounds) best = std::min(best, BoundsDistance(scene, positions[i]) - r);
    for (const auto& o : scene.obstacles)
      best = std::min(best, SignedDistance(positions[i], o) - r);
  }
  if (scene.has_bounds) {
    for (const Vec2& q : attachment) best = std::min(best, BoundsDistance(scene, q));
  }
  for (const auto& o : scene.obstacles) {
    ForEachPayloadEdge(attachment, [&](const Vec2& a, const Vec2& b) {
      ForEachEdge(o, [&](const Vec2& c, const Vec2& d) {
        best = std::min(best, DistanceBetweenSegments(a, b, c, d));
      });
    });
  }
  return std::max(best, 0.0);
}

std::string SceneSha256(const Scene& scene) {
  // The numbers' IEEE-754 bytes as they are in memory (little-endian on every machine ladder is
  // built for), each list preceded by its length: exact, and cheap enough for every run.
  std::string bytes = "ladder scene 1";
  auto number = [&](double v) { bytes.append(reinterpret_cast<const char*>(&v), sizeof v); };
  auto count = [&](size_t n) {
    const auto v = static_cast<uint64_t>(n);
    bytes.append(reinterpret_cast<const char*>(&v), sizeof v);
  };
  auto point = [&](const Vec2& p) {
    number(p.x());
    number(p.y());
  };
  count(scene.robot_count());
  for (size_t i = 0; i < scene.robot_count(); ++i) {
    point(scene.attachment[i]);
    number(scene.robots[i].max_speed);
    number(scene.robots[i].max_accel);
    number(scene.robots[i].radius);
    point(scene.start[i]);
    point(scene.goal[i]);
  }
  count(scene.obstacles.size());
  for (const auto& o : scene.obstacles) {
    count(o.size());
    for (const Vec2& v : o) point(v);
  }
  count(scene.has_bounds ? 1 : 0);
  if (scene.has_bounds) {
    point(scene.bounds_min);
    point(scene.bounds_max);
  }
  number(scene.contact_tolerance);
  number(scene.dt);
  return Sha256Hex(bytes);
}

std::string SceneJson(const Scene& scene) {
  using Json = nlohmann::ordered_json;
  auto point = [](const Vec2& p) { return Json::array({p.x(), p.y()}); };
  auto points = [&](const std::vector<Vec2>& list) {
    Json out = Json::array();
    for (const Vec2& p : list) out.push_back(point(p));
    return out;
  };
  Json robots = Json::array();
  for (const RobotSpec& r : scene.robots) {
    robots.push_back({{"max_speed", r.max_speed},
                      {"max_accel", std::isfinite(r.max_accel) ? Json(r.max_accel) : Json()},
                      {"radius", r.radius}});
  }
  Json obstacles = Json::array();
  for (const auto& o : scene.obstacles) obstacles.push_back(points(o));
  Json j;
  j["attachment"] = points(scene.attachment);
  j["robots"] = robots;
  j["start"] = points(scene.start);
  j["goal"] = points(scene.goal);
  j["obstacles"] = obstacles;
  j["bounds"] =
      scene.has_bounds ? Json::array({point(scene.bounds_min), point(scene.bounds_max)}) : Json();
  j["reference_length"] = scene.reference_length;
  j["contact_tolerance"] = scene.contact_tolerance;
  j["dt"] = scene.dt;
  return j.dump();
}

std::string PartName(const Scene& scene, size_t part) {
  return part < scene.robot_count() ? "robot " + std::to_string(part) : "the payload";
}

}  // namespace ladder
