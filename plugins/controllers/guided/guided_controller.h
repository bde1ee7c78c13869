// The `guided` controller (README.md): every robot plans the same path of payload poses from the
// scene's start to its goal round the obstacles (guided_planner.h) at its first step, then, each
// step and on its own, finds where the payload is along it and carries its attachment point
// towards the pose a look-ahead further on, at the speed that brings every attachment point there
// together, plus a pull towards its attachment point that keeps its spring small.
#ifndef LADDER_GUIDED_CONTROLLER_H_
#define LADDER_GUIDED_CONTROLLER_H_

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "guided_planner.h"
#include "ladder/plugin.h"

namespace ladder::guided {

class GuidedController {
 public:
  static constexpr const char* kName = "guided";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription =
      "any scene: every robot plans the same obstacle-free path of payload poses (A* on an "
      "(x, y, theta) lattice with the host's pose query, shortcut) and follows it alone";
  static constexpr ParamSpec kParams[] = {
      DoubleParam("grid_step", 0.1, 0.01, 10.0,
                  "x, y step of the planning lattice, in payload diameters"),
      IntParam("angles", 64, 4, 1024, "theta directions of the planning lattice"),
      DoubleParam("margin", 0.1, 0.0, 10.0,
                  "clearance every checked pose of the path keeps, in payload diameters"),
      DoubleParam("min_margin", 0.025, 0.001, 10.0,
                  "where no path keeps margin, it is halved and the search repeated, down to "
                  "this least margin (in payload diameters; at least margin: no retry)"),
      DoubleParam("look_ahead", 0.1, 0.001, 100.0,
                  "how far along the path ahead of the payload's place it steers to, in payload "
                  "diameters"),
      IntParam("max_nodes", 200000, 1, 100000000,
               "the most lattice nodes the search expands before it gives up"),
      DoubleParam("spring_gain", 0.5, 0.0, 100.0,
                  "pull towards the own attachment point: gain * spring (per time unit)")};
  static constexpr uint32_t kSceneSupport =
      LADDER_SCENE_MANY_ROBOTS | LADDER_SCENE_UNEQUAL_ROBOTS | LADDER_SCENE_OBSTACLES;

  explicit GuidedController(const ParamValues& params)
      : grid_step_(params.Double("grid_step")),
        angles_(static_cast<int>(params.Int("angles"))),
        margin_(params.Double("margin")),
        min_margin_(params.Double("min_margin")),
        look_ahead_(params.Double("look_ahead")),
        max_nodes_(params.Int("max_nodes")),
        spring_gain_(params.Double("spring_gain")) {}

  Vec2 Compute(const SceneObservation& o) {
    if (!planned_) {
      const SceneView scene = o.scene();
      SceneFacts facts;
      for (size_t i = 0; i < scene.robot_count(); ++i) {
        facts.carrier.attachment.push_back(scene.attachment(i));
        facts.carrier.max_speed.push_back(scene.robot(i).max_speed);
        facts.carrier.radius.push_back(scene.robot(i).radius);
      }
      facts.carrier.reference_length = scene.reference_length();
      facts.start = scene.start_pose();
      facts.goal = scene.goal_pose();
      facts.free_plane = scene.obstacle_count() == 0 && !scene.has_bounds();
      facts.box = SearchBox(scene);
      facts.dt = scene.dt();
      if (scene.has_pose_query()) {
        const PoseGeometry geometry{
            [&scene](const Pose& p) { return scene.PoseCollision(p).has_value(); },
            [&scene](const Pose& p) { return scene.PoseClearance(p); }};
        Prepare(facts, &geometry);
      } else {
        Prepare(facts, nullptr);
      }
    }
    return Follow(o.self(), o.payload(), o.spring());
  }

  /// What the plan is made of: the scene as every robot knows it.
  struct SceneFacts {
    Carrier carrier;
    Pose start, goal;
    bool free_plane = true;  ///< neither obstacles nor bounds
    Box box;                 ///< the search box (SearchBox)
    double dt = 1.0;
  };

  /// The first step's plan, from the scene's start pose; `geometry` is the host's pose query, or
  /// null when the host answers none. @throws std::runtime_error when the scene has obstacles or
  /// bounds and there is no pose query, or when no path is found.
  void Prepare(const SceneFacts& facts, const PoseGeometry* geometry) {
    carrier_ = facts.carrier;
    dt_ = facts.dt;
    centroid_ = Centroid(carrier_);
    arms_.clear();
    for (const Vec2& q : carrier_.attachment) arms_.emplace_back(q - centroid_);
    if (facts.free_plane) {
      plan_ = StraightPlan(carrier_, facts.start, facts.goal);
    } else {
      if (geometry == nullptr) {
        throw std::runtime_error(
            "controller 'guided' plans round the scene's obstacles and bounds with the host's "
            "pose query, which needs a ladder of plugin ABI 1.7 or later that fills it; this host "
            "answers no pose queries");
      }
      const double ell = carrier_.reference_length;
      PlannerOptions options;
      options.grid_step = grid_step_ * ell;
      options.angles = angles_;
      options.max_nodes = max_nodes_;
      // A scene far larger than the payload: at most 1000 lattice steps along either side.
      const Vec2 size = facts.box.max - facts.box.min;
      options.grid_step = std::max(options.grid_step, std::max(size.x(), size.y()) / 1000.0);
      const std::vector<double> margins = Margins(margin_, min_margin_);
      for (double m : margins) {
        options.margin = m * ell;
        plan_ = PlanPath(carrier_, *geometry, options, facts.box, facts.start, facts.goal);
        margin_used_ = m;
        if (plan_.found) break;
      }
      if (!plan_.found) {
        std::string tried;
        for (double m : margins) tried += (tried.empty() ? "" : ", ") + ShortNumber(m);
        throw std::runtime_error("controller 'guided' found no path: " + plan_.message +
                                 "; margins tried, in " + "payload diameters: " + tried +
                                 (margins.size() > 1
                                      ? " (controller.margin halved down to controller.min_margin)"
                                      : " (lower controller.min_margin to let it retry)"));
      }
    }
    // The follower cuts the path's corners by about half its look-ahead: within the margin the
    // path keeps.
    look_ = margin_used_ > 0.0 ? std::min(look_ahead_, 2.0 * margin_used_) : look_ahead_;
    path_ = GuidedPath(carrier_, plan_.waypoints);
    progress_ = 0;
    planned_ = true;
  }

  /// One step of robot `self` after Prepare: the payload at `payload`, its own spring `spring`.
  Vec2 Follow(size_t self, const Pose& payload, const Vec2& spring) {
    const CentredPose now = FromHostPose(centroid_, payload);
    const double ell = carrier_.reference_length;
    double fastest = 0.0;
    for (double v : carrier_.max_speed) fastest = std::max(fastest, v);
    progress_ = path_.Project(now, progress_, 2.0 * look_ * ell + 2.0 * fastest * dt_);
    const CentredPose target = path_.Ahead(progress_, look_ * ell);
    // The rigid motion from now to target: every attachment point's velocity is the centre's
    // translation plus the rotation term, scaled so that all arrive together, the slowest robot
    // (in time) at its max speed, and none in less than one step.
    const Vec2 shift = target.centre - now.centre;
    const double turn = WrapAngle(target.theta - now.theta);
    double tau = dt_;
    Vec2 own = Vec2::Zero();
    for (size_t i = 0; i < carrier_.attachment.size(); ++i) {
      const Vec2 arm = PointAt(arms_, now, i) - now.centre;
      const Vec2 u = shift + turn * Vec2(-arm.y(), arm.x());
      tau = std::max(tau, u.norm() / carrier_.max_speed[i]);
      if (i == self) own = u;
    }
    Vec2 command = own / tau + spring_gain_ * spring;
    const double v = carrier_.max_speed[self];
    const double speed = command.norm();
    if (speed > v) command *= v / speed;
    return command;
  }

  /// The margins the search tries in turn (payload diameters): `margin`, then halved while above
  /// `least`, the last try at `least` itself; only `margin` when it is at most `least`.
  static std::vector<double> Margins(double margin, double least) {
    std::vector<double> out = {margin};
    while (out.back() > least) out.push_back(std::max(least, out.back() / 2.0));
    return out;
  }

  bool planned() const { return planned_; }
  /// The margin the plan keeps (payload diameters) and the look-ahead the following uses.
  double margin_used() const { return margin_used_; }
  double look_ahead_used() const { return look_; }
  /// The plan every robot computes at its first step (for tests).
  const Plan& plan() const { return plan_; }
  const GuidedPath& path() const { return path_; }

 private:
  double grid_step_;
  int angles_;
  double margin_;
  double min_margin_;
  double look_ahead_;
  long long max_nodes_;
  double spring_gain_;

  bool planned_ = false;
  double margin_used_ = 0.0;
  double look_ = 0.0;
  Carrier carrier_;
  double dt_ = 1.0;
  Vec2 centroid_ = Vec2::Zero();
  std::vector<Vec2> arms_;
  Plan plan_;
  GuidedPath path_;
  size_t progress_ = 0;
};

}  // namespace ladder::guided

#endif  // LADDER_GUIDED_CONTROLLER_H_
