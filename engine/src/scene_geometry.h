// Plane geometry for scenes beyond the paper's (docs/model.md, section 9): poses of a rigid
// payload, the least-squares rigid fit of its attachment points to robot positions, simple
// polygons, distances, and the contact test between a robot disc and a polygonal obstacle. Pure
// functions of their arguments. The payload's own contact tests come with obstacles.
#ifndef LADDER_ENGINE_SCENE_GEOMETRY_H_
#define LADDER_ENGINE_SCENE_GEOMETRY_H_

#include <optional>
#include <string>
#include <vector>

#include "ladder/scene.h"

namespace ladder {

// Pose, Place and RigidFit are in the plugin SDK (ladder/scene.h), for worlds to use.

/// The largest |Place(RigidFit(body, points), body[i]) - points[i]|: how far `points` are from a
/// rigid image of `body` (0 for an exact one, to rounding).
double RigidityError(const std::vector<Vec2>& body, const std::vector<Vec2>& points);

/// Twice the signed area (positive: counter-clockwise), the shoelace sum.
double TwiceSignedArea(const std::vector<Vec2>& polygon);

/// Why `polygon` is not a simple polygon, or nothing if it is one: fewer than 3 vertices, a
/// non-finite coordinate, two equal consecutive vertices, zero area, or two edges that meet
/// other than at the vertex two neighbouring edges share. The sentence names the vertices or
/// edges by their index from 0.
std::optional<std::string> WhyNotSimple(const std::vector<Vec2>& polygon);

/// The distance from p to the closed segment [a, b].
double DistanceToSegment(const Vec2& p, const Vec2& a, const Vec2& b);

/// The distance between the closed segments [a, b] and [c, d]: 0 when they meet.
double DistanceBetweenSegments(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d);

/// Whether p lies strictly inside the simple polygon (even-odd rule; a point on the boundary may
/// count either way, so callers test the boundary with a distance).
bool Inside(const Vec2& p, const std::vector<Vec2>& polygon);

/// The distance from p to the polygon's boundary, negative inside: the signed clearance of a point.
double SignedDistance(const Vec2& p, const std::vector<Vec2>& polygon);

/// Whether a disc of `radius` about `centre` overlaps the polygon's interior by more than
/// `tolerance` (contact within the tolerance is not overlap).
bool DiscOverlaps(const Vec2& centre, double radius, const std::vector<Vec2>& polygon,
                  double tolerance);

}  // namespace ladder

#endif  // LADDER_ENGINE_SCENE_GEOMETRY_H_
