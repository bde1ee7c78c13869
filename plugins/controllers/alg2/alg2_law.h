// ALG2 for n robots (docs/model.md section 12; the project's generalisation of the paper's
// two-robot law): every robot computes every robot's ALG1 vector (each against its own lagging
// other), adds at each robot a rotation term from the payload's remaining rotation, and scales
// the whole set so that the robot nearest its own limit moves at its full speed. Header-only, so
// that the plugin and its test run the same code.
#ifndef LADDER_PLUGINS_ALG2_LAW_H_
#define LADDER_PLUGINS_ALG2_LAW_H_

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <vector>

#include "alg1_law.h"
#include "ladder/plugin.h"

namespace ladder::alg2 {

/// What the law keeps from one step to the next, so that a step allocates nothing after the
/// first of its robot count.
struct Scratch {
  std::vector<double> distance, commanded;
  std::vector<Vec2> alg1, arm;
};

/// The payload's remaining rotation in (-pi, pi]: the angle of the rotation that best maps the
/// robots' positions about their centroid onto their goals about theirs (least squares, as a
/// rigid fit), atan2(sum cross(p_j - c, g_j - c_g), sum dot(p_j - c, g_j - c_g)). For two robots
/// it is the angle from p_R - p_Q to g_R - g_Q, the paper's beta - alpha. Writes the arms p_j - c.
inline double RemainingRotation(const Vec2* position, const Vec2* goal, size_t n,
                                std::vector<Vec2>& arm) {
  Vec2 c = Vec2::Zero(), cg = Vec2::Zero();
  for (size_t j = 0; j < n; ++j) {
    c += position[j];
    cg += goal[j];
  }
  c /= static_cast<double>(n);
  cg /= static_cast<double>(n);
  double cross = 0.0, dot = 0.0;
  for (size_t j = 0; j < n; ++j) {
    arm[j] = position[j] - c;
    const Vec2 to = goal[j] - cg;
    cross += arm[j].x() * to.y() - arm[j].y() * to.x();
    dot += arm[j].dot(to);
  }
  if (cross == 0.0 && dot == 0.0) return 0.0;
  const double delta = std::atan2(cross, dot);
  return delta <= -std::numbers::pi ? std::numbers::pi : delta;
}

/// Robot `self`'s ALG2 command among n >= 2 robots at `position`, with goals `goal` and speeds
/// `speed`:
///   u_j   ALG1's vector of robot j against its lagging other (alg1::LaggingOther);
///   r_j = c * Delta * perp(p_j - c) / rho, Delta the remaining rotation, c the centroid, rho the
///         largest |p_j - c| (the farthest robot's term has length c |Delta|, as both robots'
///         have in the paper);
///   w_j = u_j + r_j, all divided by a = max_j |w_j| / v_j (times v when all speeds are equal),
///         so the robot nearest its limit moves at its full speed;
/// then the arrival rule. With c = 0 it is ALG1 of n robots bit for bit. For two robots it is the
/// paper's ALG2 to rounding (the plugin runs the two-robot code there).
inline Vec2 Command(size_t self, const Vec2* position, const Vec2* goal, const double* speed,
                    size_t n, double dt, const alg1::SlowDown& slow_down, double c,
                    Scratch& scratch) {
  scratch.distance.resize(n);
  scratch.commanded.resize(n);
  scratch.alg1.resize(n);
  scratch.arm.resize(n);
  for (size_t j = 0; j < n; ++j) scratch.distance[j] = (goal[j] - position[j]).norm();
  // The lagging other of every robot from the two longest times to goal: the lowest index among
  // the longest, and the lowest among the rest (alg1::LaggingOther's choice for each robot).
  const auto distance = [&](size_t j) { return scratch.distance[j]; };
  const auto speed_of = [&](size_t j) { return speed[j]; };
  const size_t first = alg1::LaggingOther(n, n, distance, speed_of).index;  // self n: none left out
  const size_t second = alg1::LaggingOther(n, first, distance, speed_of).index;
  for (size_t j = 0; j < n; ++j) {
    const size_t other = j == first ? second : first;
    scratch.alg1[j] =
        alg1::Velocity(goal[j] - position[j], scratch.distance[j], scratch.distance[other],
                       speed[j], speed[other], slow_down, &scratch.commanded[j]);
  }
  double rho = 0.0;
  const double delta = c == 0.0 ? 0.0 : RemainingRotation(position, goal, n, scratch.arm);
  if (c != 0.0) {
    for (size_t j = 0; j < n; ++j) rho = std::max(rho, scratch.arm[j].norm());
  }
  const double gain = c == 0.0 || rho == 0.0 ? 0.0 : c * delta / rho;
  const auto w = [&](size_t j) {
    const Vec2& a = scratch.arm[j];
    return Vec2(scratch.alg1[j] + gain * Vec2(-a.y(), a.x()));
  };
  bool equal = true;
  for (size_t j = 0; j < n; ++j) equal = equal && speed[j] == speed[self];
  double a = 0.0;
  for (size_t j = 0; j < n; ++j) {
    const double part = gain == 0.0 ? scratch.commanded[j] : w(j).norm();
    a = std::max(a, equal ? part : part / speed[j]);
  }
  if (a == 0.0) return Vec2::Zero();
  const Vec2 out = gain == 0.0 ? scratch.alg1[self] : w(self);
  return alg1::ApplyArrivalRule(equal ? Vec2(out * (speed[self] / a)) : Vec2(out / a),
                                scratch.distance[self], dt);
}

}  // namespace ladder::alg2

#endif  // LADDER_PLUGINS_ALG2_LAW_H_
