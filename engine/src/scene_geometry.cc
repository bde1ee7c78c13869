#include "scene_geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace ladder {
namespace {

double Cross(const Vec2& a, const Vec2& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// The orientation of c against the line a -> b: > 0 left, < 0 right, 0 on it.
double Orientation(const Vec2& a, const Vec2& b, const Vec2& c) {
  return Cross(b - a, c - a);
}

// Whether c, known to be on the line through a and b, lies on the closed segment [a, b].
bool WithinBox(const Vec2& a, const Vec2& b, const Vec2& c) {
  return std::min(a.x(), b.x()) <= c.x() && c.x() <= std::max(a.x(), b.x()) &&
         std::min(a.y(), b.y()) <= c.y() && c.y() <= std::max(a.y(), b.y());
}

// Whether the closed segments [a, b] and [c, d] have a point in common.
bool SegmentsMeet(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double o1 = Orientation(a, b, c), o2 = Orientation(a, b, d);
  const double o3 = Orientation(c, d, a), o4 = Orientation(c, d, b);
  if (((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0))) {
    return true;
  }
  return (o1 == 0 && WithinBox(a, b, c)) || (o2 == 0 && WithinBox(a, b, d)) ||
         (o3 == 0 && WithinBox(c, d, a)) || (o4 == 0 && WithinBox(c, d, b));
}

std::string Index(size_t i) {
  return std::to_string(i);
}

}  // namespace

double RigidityError(const std::vector<Vec2>& body, const std::vector<Vec2>& points) {
  const Pose pose = RigidFit(body, points);
  double worst = 0.0;
  for (size_t i = 0; i < body.size(); ++i) {
    worst = std::max(worst, (Place(pose, body[i]) - points[i]).norm());
  }
  return worst;
}

double TwiceSignedArea(const std::vector<Vec2>& polygon) {
  double sum = 0.0;
  for (size_t i = 0; i < polygon.size(); ++i) {
    sum += Cross(polygon[i], polygon[(i + 1) % polygon.size()]);
  }
  return sum;
}

std::optional<std::string> WhyNotSimple(const std::vector<Vec2>& polygon) {
  const size_t n = polygon.size();
  if (n < 3) {
    return "a polygon needs at least 3 vertices, not " + std::to_string(n);
  }
  for (size_t i = 0; i < n; ++i) {
    if (!polygon[i].allFinite()) return "vertex " + Index(i) + " is not a finite point";
  }
  for (size_t i = 0; i < n; ++i) {
    if (polygon[i] == polygon[(i + 1) % n]) {
      return "vertices " + Index(i) + " and " + Index((i + 1) % n) + " are the same point";
    }
  }
  if (TwiceSignedArea(polygon) == 0.0) return "its area is zero";
  auto edge = [&](size_t i, size_t end) { return polygon[(i + end) % n]; };
  for (size_t i = 0; i < n; ++i) {
    // Neighbouring edges share a vertex; they may meet nowhere else, so the far end of either
    // must not lie on the other (the edges then fold back along one line).
    const size_t next = (i + 1) % n;
    const Vec2 a = edge(i, 0), shared = edge(i, 1), c = edge(next, 1);
    if (Orientation(a, shared, c) == 0.0 && (WithinBox(a, shared, c) || WithinBox(shared, c, a))) {
      return "edges " + Index(i) + " and " + Index(next) + " fold back along one line";
    }
    // Edges that share no vertex must not meet at all.
    for (size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // edge n-1 ends where edge 0 starts
      if (SegmentsMeet(edge(i, 0), edge(i, 1), edge(j, 0), edge(j, 1))) {
        return "edges " + Index(i) + " and " + Index(j) + " cross or touch";
      }
    }
  }
  return std::nullopt;
}

double DistanceToSegment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double length2 = ab.squaredNorm();
  if (length2 == 0.0) return (p - a).norm();
  const double t = std::clamp((p - a).dot(ab) / length2, 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

double DistanceBetweenSegments(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  if (SegmentsMeet(a, b, c, d)) return 0.0;
  return std::min({DistanceToSegment(a, c, d), DistanceToSegment(b, c, d),
                   DistanceToSegment(c, a, b), DistanceToSegment(d, a, b)});
}

bool Inside(const Vec2& p, const std::vector<Vec2>& polygon) {
  bool inside = false;
  for (size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    const Vec2 &u = polygon[i], &v = polygon[j];
    if ((u.y() > p.y()) != (v.y() > p.y()) &&
        p.x() < (v.x() - u.x()) * (p.y() - u.y()) / (v.y() - u.y()) + u.x()) {
      inside = !inside;
    }
  }
  return inside;
}

double SignedDistance(const Vec2& p, const std::vector<Vec2>& polygon) {
  double d = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < polygon.size(); ++i) {
    d = std::min(d, DistanceToSegment(p, polygon[i], polygon[(i + 1) % polygon.size()]));
  }
  return Inside(p, polygon) ? -d : d;
}

bool DiscOverlaps(const Vec2& centre, double radius, const std::vector<Vec2>& polygon,
                  double tolerance) {
  // The overlap's depth is radius - (signed distance of the centre), inside or out.
  return SignedDistance(centre, polygon) < radius - tolerance;
}

}  // namespace ladder
