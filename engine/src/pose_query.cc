#include "pose_query.h"

#include <cmath>
#include <cstdint>

namespace ladder {

PoseQuery::PoseQuery(const Scene& scene) : scene_(scene), placed_(scene.robot_count()) {
  c_.struct_size = sizeof(ladder_pose_query);
  c_.context = this;
  c_.collision = [](void* context, ladder_pose pose) -> int32_t {
    const std::optional<size_t> part = static_cast<PoseQuery*>(context)->Collision(FromC(pose));
    return part ? static_cast<int32_t>(*part) : -1;
  };
  c_.clearance = [](void* context, ladder_pose pose) {
    return static_cast<PoseQuery*>(context)->Clearance(FromC(pose));
  };
}

void PoseQuery::Place(const Pose& pose) {
  // ladder::Place's arithmetic, the cosine and sine once for every point.
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  for (size_t i = 0; i < placed_.size(); ++i) {
    const Vec2& q = scene_.attachment[i];
    placed_[i] = pose.position + Vec2(c * q.x() - s * q.y(), s * q.x() + c * q.y());
  }
}

std::optional<size_t> PoseQuery::Collision(const Pose& pose) {
  // A pose that is not a number is no state at all: it collides (as the payload), so a planner
  // can never call it free.
  if (!std::isfinite(pose.position.x()) || !std::isfinite(pose.position.y()) ||
      !std::isfinite(pose.theta)) {
    return scene_.robot_count();
  }
  if (has_last_ && pose.position == last_.position && pose.theta == last_.theta) return last_hit_;
  Place(pose);
  const std::optional<CollisionIndex> hit = FindCollisionIndex(scene_, placed_, placed_);
  has_last_ = true;
  last_ = pose;
  last_hit_ = hit ? std::optional<size_t>(hit->part) : std::nullopt;
  return last_hit_;
}

double PoseQuery::Clearance(const Pose& pose) {
  // Collision leaves placed_ at `pose` (placed there now, or by the call it remembers).
  if (Collision(pose)) return 0.0;
  return ClearanceOfFreeState(scene_, placed_, placed_);
}

}  // namespace ladder
