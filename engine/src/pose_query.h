// The host's answers to whole-pose queries of a scene (ladder_pose_query, plugin ABI 1.7): the
// payload at a pose with every robot centred on its attachment point, checked with the engine's
// own collision geometry (docs/scenes.md, "Collisions").
#ifndef LADDER_ENGINE_POSE_QUERY_H_
#define LADDER_ENGINE_POSE_QUERY_H_

#include <cstddef>
#include <optional>
#include <vector>

#include "ladder/plugin_abi.h"
#include "scene_model.h"

namespace ladder {

/// Pose queries of one scene, for one thread (one run, one solve): it keeps its own scratch, so a
/// query allocates nothing. Non-copyable: the C view points at this object.
class PoseQuery {
 public:
  explicit PoseQuery(const Scene& scene);
  PoseQuery(const PoseQuery&) = delete;
  PoseQuery& operator=(const PoseQuery&) = delete;

  /// The first part that collides at `pose` (robot i < n, the payload n), or nothing when free.
  std::optional<size_t> Collision(const Pose& pose);
  /// The state's clearance: 0 in contact or collision, +infinity in the empty plane.
  double Clearance(const Pose& pose);

  /// The C view a plugin receives; lives as long as this object.
  const ladder_pose_query* c() const { return &c_; }

 private:
  void Place(const Pose& pose);

  const Scene& scene_;
  std::vector<Vec2> placed_;
  // The last pose checked and its answer: a planner asks for a pose's collision and then its
  // clearance, and the clearance needs that check again.
  bool has_last_ = false;
  Pose last_;
  std::optional<size_t> last_hit_;
  ladder_pose_query c_{};
};

}  // namespace ladder

#endif  // LADDER_ENGINE_POSE_QUERY_H_
