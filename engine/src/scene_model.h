// The scene model (docs/scenes.md): a rigid payload with n >= 2 attachment points, one robot per
// point with its own capabilities, start and goal, and static obstacles with optional workspace
// bounds. The paper's instance is the scene of two equal robots carrying a segment in the empty
// plane; SceneOfInstance makes it, and such a scene runs through the paper's ABI exactly as before.
#ifndef LADDER_ENGINE_SCENE_MODEL_H_
#define LADDER_ENGINE_SCENE_MODEL_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "instance.h"
#include "ladder/plugin.h"
#include "plugin_registry.h"

namespace ladder {

/// A scene as the engine holds it.
struct Scene {
  std::vector<Vec2> attachment;  ///< q_i in the payload's frame
  std::vector<RobotSpec> robots;
  std::vector<Vec2> start;  ///< robot i's start
  std::vector<Vec2> goal;   ///< robot i's goal
  Pose start_pose, goal_pose;
  double reference_length = 0.0;  ///< l_ref: the payload's diameter (l for a segment)
  std::vector<std::vector<Vec2>> obstacles;
  bool has_bounds = false;
  Vec2 bounds_min = Vec2::Zero(), bounds_max = Vec2::Zero();
  double dt = 1.0;
  /// Overlap up to this depth (world units) is contact, not collision.
  double contact_tolerance = 1e-9;

  size_t robot_count() const { return attachment.size(); }
  /// The LADDER_SCENE_* bits a plugin must declare to run in this scene (0: the paper's scene).
  uint32_t Needs() const;
};

/// How a config's [scene] describes a scene (docs/scenes.md); BuildScene makes the Scene. Every
/// list is as the config gives it; the checks that need several keys are BuildScene's.
struct SceneSpec {
  bool given = false;         ///< the config has [scene]
  std::vector<Vec2> payload;  ///< attachment points (payload, or the regular polygon's)
  bool has_start_pose = false, has_goal_pose = false;
  Pose start_pose, goal_pose;  ///< theta in radians
  std::vector<Vec2> start_points, goal_points;
  double max_speed = 1.0, robot_radius = 10.0, max_accel = HUGE_VAL;
  std::vector<double> max_speeds, robot_radii, max_accels;  ///< per robot, when given
  std::vector<std::vector<Vec2>> obstacles;
  bool has_bounds = false;
  Vec2 bounds_min = Vec2::Zero(), bounds_max = Vec2::Zero();
  double contact_tolerance = 1e-9;
  std::string file;         ///< the scene file, as the config names it ("" for none)
  std::string file_sha256;  ///< its SHA-256 (hex) as read
  std::string location;     ///< "file:line:column" of [scene], for messages
  /// scene.template (docs/scenes.md, "The scene library"): the template's name ("" for none) and
  /// its keys' values in its declaration order (an int key's exact value in template_integers).
  std::string template_name;
  std::vector<double> template_numbers;
  std::vector<int64_t> template_integers;

  bool has_payload() const { return !payload.empty(); }
  bool has_template() const { return !template_name.empty(); }
};

/// The relative tolerance of the rigidity check of start and goal points: each point may be this
/// far, in units of l_ref, from the best rigid fit of the payload.
inline constexpr double kRigidityRelTolerance = 1e-6;

/// The scene a config poses: from [scene] alone when it gives a payload, else the paper's
/// `instance` (built from [instance]) with [scene]'s obstacles and bounds. Checks what no single
/// key can: start and goal points congruent with the payload (kRigidityRelTolerance), per-robot
/// lists of n entries, the start and goal free of collisions, bounds that enclose something.
/// @throws InputError saying what is wrong (the caller adds where).
Scene BuildScene(const SceneSpec& spec, const Instance* instance, double dt);

/// The scene of one of the paper's instances: robot 0 is A, robot 1 is B, the segment's ends at
/// (-l/2, 0) and (l/2, 0), both robots with the instance's speed and radius, no obstacles.
Scene SceneOfInstance(const Instance& instance);
/// The same with robot A's and robot B's speeds as `spec` gives them (instance.max_speed_a,
/// max_speed_b): robots of different capabilities where they differ.
Scene SceneOfInstance(const Instance& instance, const InstanceSpec& spec);

/// The names of LADDER_SCENE_* bits, joined by ", ": "more than two robots, ...".
std::string SceneNeedsText(uint32_t bits);

/// The names of LADDER_REQUIRES_* bits, joined as SceneNeedsText does: "every robot's max
/// acceleration".
std::string SceneRequiresText(uint32_t bits);

/// Why `plugin` cannot run in `scene`, or nothing when it can: a plugin without scene functions
/// runs only the paper's scene; one with them, any scene whose needs (Scene::Needs) it declares
/// and which gives everything it requires (LADDER_REQUIRES_*: e.g. every robot's finite max
/// acceleration). `role` names it in the sentence ("controller 'alg1'").
std::optional<std::string> WhyPluginCannotRun(const PluginInfo& plugin, const Scene& scene,
                                              const std::string& role);

/// The C view of a scene (ladder_scene) and the arrays it points into. Non-copyable: the view
/// points into itself.
class SceneC {
 public:
  explicit SceneC(const Scene& scene);
  SceneC(const SceneC&) = delete;
  SceneC& operator=(const SceneC&) = delete;
  const ladder_scene& c() const { return c_; }

 private:
  std::vector<ladder_vec2> attachment_, start_, goal_, vertices_;
  std::vector<ladder_robot_spec> robots_;
  std::vector<ladder_polygon> polygons_;
  ladder_scene c_{};
};

/// Signed distance from `p` to the nearest obstacle or bound (negative inside an obstacle or out of
/// the bounds); +infinity when the scene has neither.
double SceneDistance(const Scene& scene, const Vec2& p);

/// How far from `origin` along `direction` (normalised here) the ray first meets an obstacle's edge
/// or a bound, or `max_distance` when nothing is nearer. A zero direction gives 0 when `origin` is
/// on an edge and `max_distance` otherwise.
double SceneRay(const Scene& scene, const Vec2& origin, const Vec2& direction, double max_distance);

/// The part of a state that collides: robot i's disc (i < n) or the payload (n), with what it
/// meets ("obstacle 2", "the workspace bounds").
struct Collision {
  size_t part = 0;
  std::string with;
};

/// What FindCollision finds, without the text: the part (robot i < n, or the payload n) and the
/// obstacle it meets (its index, or -1 for the workspace bounds). Allocates nothing.
struct CollisionIndex {
  size_t part = 0;
  int64_t obstacle = -1;
};
std::optional<CollisionIndex> FindCollisionIndex(const Scene& scene,
                                                 const std::vector<Vec2>& positions,
                                                 const std::vector<Vec2>& attachment);

/// The first part of the state (robots in order, then the payload) that overlaps an obstacle's
/// interior or leaves the bounds by more than the scene's contact tolerance: a robot disc of radius
/// r_i about positions[i]; the payload, the segment (n = 2) or the polygon (n >= 3) through
/// `attachment` (docs/scenes.md, "Collisions"). Nothing for a free state.
std::optional<Collision> FindCollision(const Scene& scene, const std::vector<Vec2>& positions,
                                       const std::vector<Vec2>& attachment);

/// The smallest distance between any robot disc or the payload and any obstacle or bound; 0 in
/// contact or collision, +infinity in the empty plane.
double Clearance(const Scene& scene, const std::vector<Vec2>& positions,
                 const std::vector<Vec2>& attachment);

/// The SHA-256 (hex) of a canonical form of the scene: every number of it as its exact bits
/// (attachment points, robots, starts, goals, obstacles, bounds, contact tolerance, dt). Two runs
/// with the same hash posed the same problem, whatever config gave it.
std::string SceneSha256(const Scene& scene);

/// The scene as JSON, for the results DB's table `scenes` (docs/results-db.md): attachment, robots
/// (max_speed, max_accel or null when unbounded, radius), start, goal, obstacles, bounds (null
/// without), reference_length, contact_tolerance, dt.
std::string SceneJson(const Scene& scene);

/// Clearance of a state FindCollision found free (it skips that check; the run loop has made it).
double ClearanceOfFreeState(const Scene& scene, const std::vector<Vec2>& positions,
                            const std::vector<Vec2>& attachment);

/// "robot 3" or "the payload".
std::string PartName(const Scene& scene, size_t part);

}  // namespace ladder

#endif  // LADDER_ENGINE_SCENE_MODEL_H_
