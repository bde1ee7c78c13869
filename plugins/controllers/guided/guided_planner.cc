// The guided controller's planner (guided_planner.h, README.md). Everything here is a pure
// function of its arguments: no RNG, no threads, no iteration over unordered containers (the one
// hash map only looks records up), so every robot computes the same path bit for bit.
#include "guided_planner.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <queue>
#include <sstream>
#include <unordered_map>
#include <utility>

namespace ladder::guided {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

Vec2 Rotate(double theta, const Vec2& v) {
  const double c = std::cos(theta), s = std::sin(theta);
  return Vec2(c * v.x() - s * v.y(), s * v.x() + c * v.y());
}

std::vector<Vec2> ArmsOf(const Carrier& carrier) {
  const Vec2 centroid = Centroid(carrier);
  std::vector<Vec2> arms;
  arms.reserve(carrier.attachment.size());
  for (const Vec2& q : carrier.attachment) arms.emplace_back(q - centroid);
  return arms;
}

CentredPose Lerp(const CentredPose& a, const CentredPose& b, double t) {
  return CentredPose{a.centre + t * (b.centre - a.centre), a.theta + t * (b.theta - a.theta)};
}

// One record of the search: a lattice node, or the start (index 0) or the goal (index 1).
struct Record {
  double g = std::numeric_limits<double>::infinity();
  int32_t parent = -1;
  int32_t ix = -1, iy = -1, ia = -1;
  int8_t free = -1;  // -1 unknown, 0 blocked, 1 free (with the full margin)
  bool closed = false;
};

struct OpenEntry {
  double f;
  double g;
  uint32_t record;
  // std::priority_queue keeps the largest first: the smallest f, then the oldest record.
  bool operator<(const OpenEntry& o) const {
    if (f != o.f) return f > o.f;
    return record > o.record;
  }
};

class Search {
 public:
  Search(const Carrier& carrier, const PoseGeometry& geometry, const PlannerOptions& options,
         const Box& box, const Pose& start, const Pose& goal)
      : carrier_(carrier),
        geometry_(geometry),
        options_(options),
        box_(box),
        centroid_(Centroid(carrier)),
        arms_(ArmsOf(carrier)),
        start_(FromHostPose(centroid_, start)),
        goal_(FromHostPose(centroid_, goal)) {
    for (size_t i = 0; i < arms_.size(); ++i) {
      reach_ = std::max(reach_, arms_[i].norm() + carrier.radius[i]);
    }
    step_ = options.grid_step;
    angle_step_ = kTwoPi / options.angles;
    nx_ = static_cast<int32_t>(std::floor((box.max.x() - box.min.x()) / step_)) + 1;
    ny_ = static_cast<int32_t>(std::floor((box.max.y() - box.min.y()) / step_)) + 1;
    // Sub-samples of an edge are at most the margin apart in the distance any point of the robots
    // or the payload moves, so a pose between two samples that keep the margin keeps half of it;
    // but never closer than a sixteenth of the lattice step.
    spacing_ = std::max(std::min(options.margin, step_ / 2.0), step_ / 16.0);
    margin_start_ = std::min(options.margin, Clearance(start_));
    margin_goal_ = std::min(options.margin, Clearance(goal_));
  }

  Plan Run() {
    Plan plan;
    const double both = std::min(margin_start_, margin_goal_);
    if (options_.try_straight && EdgeCost(start_, goal_, both) >= 0.0) {
      plan.found = true;
      plan.straight = true;
      plan.waypoints = {start_, Unwrapped(start_, goal_)};
      plan.lattice_waypoints = 2;
      return plan;
    }
    records_.resize(2);
    records_[0].g = 0.0;
    std::priority_queue<OpenEntry> open;
    open.push(OpenEntry{Heuristic(start_), 0.0, 0});
    goal_nodes_ = NodesNear(goal_);
    std::sort(goal_nodes_.begin(), goal_nodes_.end());
    const std::vector<uint64_t> start_nodes = NodesNear(start_);
    if (start_nodes.empty()) {
      plan.message = "no lattice node near the start keeps the clearance margin " +
                     ShortNumber(options_.margin) +
                     " (lower controller.margin or controller.grid_step)";
      return plan;
    }
    if (goal_nodes_.empty()) {
      plan.message = "no lattice node near the goal keeps the clearance margin " +
                     ShortNumber(options_.margin) +
                     " (lower controller.margin or controller.grid_step)";
      return plan;
    }
    while (!open.empty()) {
      const OpenEntry e = open.top();
      open.pop();
      Record& r = records_[e.record];
      if (r.closed || e.g > r.g) continue;
      r.closed = true;
      if (e.record == 1) return Reconstruct();
      if (e.record == 0) {
        for (uint64_t id : start_nodes) {
          const uint32_t n = RecordOf(id);
          const CentredPose to = Unwrapped(start_, PoseOf(records_[n]));
          Relax(open, 0, n, EdgeCost(start_, to, margin_start_));
        }
        continue;
      }
      ++expanded_;
      if (expanded_ > options_.max_nodes) {
        plan.message = "the search expanded " + std::to_string(options_.max_nodes) +
                       " lattice nodes (controller.max_nodes) without reaching the goal; raise "
                       "controller.max_nodes or controller.grid_step";
        plan.expanded = expanded_;
        return plan;
      }
      Expand(open, e.record);
    }
    plan.expanded = expanded_;
    plan.message = "the goal cannot be reached from the start: no motion on the lattice (step " +
                   ShortNumber(step_) + ", " + std::to_string(options_.angles) +
                   " angles) keeps the clearance margin " + ShortNumber(options_.margin) +
                   " (every one of " + std::to_string(expanded_) +
                   " reachable nodes was expanded); the goal is walled off, or the passages are "
                   "narrower than the lattice and the margin allow (lower controller.margin or "
                   "controller.grid_step)";
    return plan;
  }

 private:
  double Clearance(const CentredPose& p) const {
    return geometry_.clearance(ToHostPose(centroid_, p));
  }

  bool Free(const CentredPose& p, double margin) const {
    const Pose host = ToHostPose(centroid_, p);
    if (margin > 0.0) return geometry_.clearance(host) >= margin;
    return !geometry_.collides(host);
  }

  // `to` with its theta the nearest to `from`'s (the shorter turn).
  static CentredPose Unwrapped(const CentredPose& from, const CentredPose& to) {
    return CentredPose{to.centre, from.theta + WrapAngle(to.theta - from.theta)};
  }

  // The time to carry the payload from a to b along the straight motion, all robots at their
  // speeds (sum over sub-steps of the slowest robot's time), or -1 when a checked pose after a
  // (b excluded: its own check is the caller's) misses `margin`.
  double EdgeCost(const CentredPose& a, const CentredPose& b, double margin) const {
    const double move = (b.centre - a.centre).norm() + std::abs(b.theta - a.theta) * reach_;
    const int k = std::max(1, static_cast<int>(std::ceil(move / spacing_)));
    double cost = 0.0;
    CentredPose previous = a;
    for (int j = 1; j <= k; ++j) {
      const CentredPose p = j == k ? b : Lerp(a, b, static_cast<double>(j) / k);
      if (j < k && !Free(p, margin)) return -1.0;
      double slowest = 0.0;
      for (size_t i = 0; i < arms_.size(); ++i) {
        const double d = (PointAt(arms_, p, i) - PointAt(arms_, previous, i)).norm();
        slowest = std::max(slowest, d / carrier_.max_speed[i]);
      }
      cost += slowest;
      previous = p;
    }
    return cost;
  }

  double Heuristic(const CentredPose& p) const {
    double h = 0.0;
    for (size_t i = 0; i < arms_.size(); ++i) {
      h = std::max(
          h, (PointAt(arms_, p, i) - PointAt(arms_, goal_, i)).norm() / carrier_.max_speed[i]);
    }
    return h;
  }

  CentredPose PoseOf(const Record& r) const {
    return CentredPose{box_.min + Vec2(r.ix * step_, r.iy * step_), r.ia * angle_step_};
  }

  uint64_t IdOf(int32_t ix, int32_t iy, int32_t ia) const {
    return (static_cast<uint64_t>(ix) * static_cast<uint64_t>(ny_) + static_cast<uint64_t>(iy)) *
               static_cast<uint64_t>(options_.angles) +
           static_cast<uint64_t>(ia);
  }

  uint32_t RecordOf(uint64_t id) {
    const auto [it, inserted] = index_.try_emplace(id, static_cast<uint32_t>(records_.size()));
    if (inserted) {
      Record r;
      const uint64_t na = static_cast<uint64_t>(options_.angles);
      r.ia = static_cast<int32_t>(id % na);
      r.iy = static_cast<int32_t>((id / na) % static_cast<uint64_t>(ny_));
      r.ix = static_cast<int32_t>(id / na / static_cast<uint64_t>(ny_));
      records_.push_back(r);
    }
    return it->second;
  }

  bool NodeFree(uint32_t n) {
    Record& r = records_[n];
    if (r.free < 0) r.free = Free(PoseOf(r), options_.margin) ? 1 : 0;
    return records_[n].free == 1;
  }

  // The free lattice nodes of the cell around p (2 x 2 x 2), or of the cells next to it
  // (4 x 4 x 4) when none of those is free; in id order.
  std::vector<uint64_t> NodesNear(const CentredPose& p) {
    const Vec2 cell = (p.centre - box_.min) / step_;
    const double turn = p.theta - std::floor(p.theta / kTwoPi) * kTwoPi;
    const int32_t x0 = static_cast<int32_t>(std::floor(cell.x()));
    const int32_t y0 = static_cast<int32_t>(std::floor(cell.y()));
    const int32_t a0 = static_cast<int32_t>(std::floor(turn / angle_step_));
    std::vector<uint64_t> out;
    for (int32_t ring = 0; ring <= 1 && out.empty(); ++ring) {
      for (int32_t ix = x0 - ring; ix <= x0 + 1 + ring; ++ix) {
        for (int32_t iy = y0 - ring; iy <= y0 + 1 + ring; ++iy) {
          if (ix < 0 || iy < 0 || ix >= nx_ || iy >= ny_) continue;
          for (int32_t da = -ring; da <= 1 + ring; ++da) {
            const int32_t ia = ((a0 + da) % options_.angles + options_.angles) % options_.angles;
            const uint64_t id = IdOf(ix, iy, ia);
            if (NodeFree(RecordOf(id))) out.push_back(id);
          }
        }
      }
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }

  void Relax(std::priority_queue<OpenEntry>& open, uint32_t from, uint32_t to, double cost) {
    if (cost < 0.0) return;
    const double g = records_[from].g + cost;
    Record& r = records_[to];
    if (r.closed || g >= r.g) return;
    r.g = g;
    r.parent = static_cast<int32_t>(from);
    const double h = to == 1 ? 0.0 : Heuristic(PoseOf(r));
    open.push(OpenEntry{g + h, g, to});
  }

  void Expand(std::priority_queue<OpenEntry>& open, uint32_t n) {
    const Record here = records_[n];
    const CentredPose a = PoseOf(here);
    static constexpr int32_t kMoves[10][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0},  {0, -1, 0},
                                              {1, 1, 0}, {1, -1, 0}, {-1, 1, 0}, {-1, -1, 0},
                                              {0, 0, 1}, {0, 0, -1}};
    for (const auto& m : kMoves) {
      const int32_t ix = here.ix + m[0], iy = here.iy + m[1];
      if (ix < 0 || iy < 0 || ix >= nx_ || iy >= ny_) continue;
      const int32_t ia = ((here.ia + m[2]) % options_.angles + options_.angles) % options_.angles;
      const uint32_t next = RecordOf(IdOf(ix, iy, ia));
      if (records_[next].closed || !NodeFree(next)) continue;
      const CentredPose b{box_.min + Vec2(ix * step_, iy * step_), a.theta + m[2] * angle_step_};
      Relax(open, n, next, EdgeCost(a, b, options_.margin));
    }
    if (std::binary_search(goal_nodes_.begin(), goal_nodes_.end(),
                           IdOf(here.ix, here.iy, here.ia))) {
      Relax(open, n, 1, EdgeCost(a, Unwrapped(a, goal_), margin_goal_));
    }
  }

  Plan Reconstruct() {
    std::vector<uint32_t> chain;
    for (int32_t r = 1; r >= 0; r = records_[static_cast<size_t>(r)].parent) {
      chain.push_back(static_cast<uint32_t>(r));
    }
    std::reverse(chain.begin(), chain.end());
    std::vector<CentredPose> path;
    path.reserve(chain.size());
    path.push_back(start_);
    for (size_t k = 1; k < chain.size(); ++k) {
      const CentredPose p = chain[k] == 1 ? goal_ : PoseOf(records_[chain[k]]);
      path.push_back(Unwrapped(path.back(), p));
    }
    Plan plan;
    plan.found = true;
    plan.expanded = expanded_;
    plan.lattice_waypoints = path.size();
    plan.waypoints = Shortcut(path);
    return plan;
  }

  // Greedy: from each kept corner, the farthest later corner the straight motion reaches free.
  std::vector<CentredPose> Shortcut(const std::vector<CentredPose>& path) const {
    const size_t last = path.size() - 1;
    std::vector<CentredPose> out{path.front()};
    size_t i = 0;
    while (i < last) {
      size_t next = i + 1;
      for (size_t j = last; j > i + 1; --j) {
        double margin = options_.margin;
        if (i == 0) margin = std::min(margin, margin_start_);
        if (j == last) margin = std::min(margin, margin_goal_);
        if (EdgeCost(path[i], path[j], margin) >= 0.0) {
          next = j;
          break;
        }
      }
      out.push_back(path[next]);
      i = next;
    }
    return out;
  }

  const Carrier& carrier_;
  const PoseGeometry& geometry_;
  const PlannerOptions options_;
  const Box box_;
  const Vec2 centroid_;
  const std::vector<Vec2> arms_;
  const CentredPose start_, goal_;
  double reach_ = 0.0;
  double step_ = 1.0, angle_step_ = 1.0, spacing_ = 1.0;
  double margin_start_ = 0.0, margin_goal_ = 0.0;
  int32_t nx_ = 0, ny_ = 0;
  long long expanded_ = 0;
  std::vector<Record> records_;
  std::unordered_map<uint64_t, uint32_t> index_;  // looked up only, never iterated
  std::vector<uint64_t> goal_nodes_;
};

}  // namespace

double WrapAngle(double theta) {
  const double w = std::remainder(theta, kTwoPi);
  return w <= -std::numbers::pi ? w + kTwoPi : w;
}

Vec2 Centroid(const Carrier& carrier) {
  Vec2 c = Vec2::Zero();
  for (const Vec2& q : carrier.attachment) c += q;
  return c / static_cast<double>(carrier.attachment.size());
}

Vec2 PointAt(const std::vector<Vec2>& arms, const CentredPose& pose, size_t i) {
  return pose.centre + Rotate(pose.theta, arms[i]);
}

Pose ToHostPose(const Vec2& centroid, const CentredPose& pose) {
  return Pose{pose.centre - Rotate(pose.theta, centroid), pose.theta};
}

CentredPose FromHostPose(const Vec2& centroid, const Pose& pose) {
  return CentredPose{pose.position + Rotate(pose.theta, centroid), pose.theta};
}

Box SearchBox(const SceneView& scene) {
  const auto [lo, hi] = scene.PlanningBox();
  return Box{lo, hi};
}

Plan PlanPath(const Carrier& carrier, const PoseGeometry& geometry, const PlannerOptions& options,
              const Box& box, const Pose& start, const Pose& goal) {
  return Search(carrier, geometry, options, box, start, goal).Run();
}

Plan StraightPlan(const Carrier& carrier, const Pose& start, const Pose& goal) {
  const Vec2 centroid = Centroid(carrier);
  const CentredPose a = FromHostPose(centroid, start);
  CentredPose b = FromHostPose(centroid, goal);
  b.theta = a.theta + WrapAngle(b.theta - a.theta);
  Plan plan;
  plan.found = true;
  plan.straight = true;
  plan.waypoints = {a, b};
  plan.lattice_waypoints = 2;
  return plan;
}

GuidedPath::GuidedPath(const Carrier& carrier, const std::vector<CentredPose>& waypoints)
    : arms_(ArmsOf(carrier)) {
  if (waypoints.empty()) return;
  double arm = 0.0;
  for (const Vec2& q : arms_) arm = std::max(arm, q.norm());
  const double spacing = carrier.reference_length / 100.0;
  samples_.push_back(waypoints.front());
  u_.push_back(0.0);
  for (size_t w = 1; w < waypoints.size(); ++w) {
    const CentredPose& a = waypoints[w - 1];
    const CentredPose& b = waypoints[w];
    const double move = (b.centre - a.centre).norm() + std::abs(b.theta - a.theta) * arm;
    const int k = std::max(1, static_cast<int>(std::ceil(move / spacing)));
    for (int j = 1; j <= k; ++j) {
      const CentredPose p = j == k ? b : Lerp(a, b, static_cast<double>(j) / k);
      double farthest = 0.0;
      for (size_t i = 0; i < arms_.size(); ++i) {
        farthest =
            std::max(farthest, (PointAt(arms_, p, i) - PointAt(arms_, samples_.back(), i)).norm());
      }
      u_.push_back(u_.back() + farthest);
      samples_.push_back(p);
    }
  }
}

size_t GuidedPath::Project(const CentredPose& pose, size_t from, double window) const {
  std::vector<Vec2>& here = here_;
  here.resize(arms_.size());
  for (size_t i = 0; i < arms_.size(); ++i) here[i] = PointAt(arms_, pose, i);
  size_t best = from;
  double best_distance = std::numeric_limits<double>::infinity();
  for (size_t k = from; k < samples_.size() && u_[k] <= u_[from] + window; ++k) {
    double d = 0.0;
    for (size_t i = 0; i < arms_.size(); ++i) {
      d = std::max(d, (PointAt(arms_, samples_[k], i) - here[i]).norm());
    }
    if (d < best_distance) {
      best_distance = d;
      best = k;
    }
  }
  return best;
}

CentredPose GuidedPath::Ahead(size_t index, double distance) const {
  const double target = u_[index] + distance;
  if (target >= u_.back()) return samples_.back();
  const auto it =
      std::lower_bound(u_.begin() + static_cast<std::ptrdiff_t>(index), u_.end(), target);
  const size_t k = static_cast<size_t>(it - u_.begin());
  if (k == 0) return samples_.front();
  const double span = u_[k] - u_[k - 1];
  const double t = span > 0.0 ? (target - u_[k - 1]) / span : 1.0;
  return Lerp(samples_[k - 1], samples_[k], t);
}

}  // namespace ladder::guided
