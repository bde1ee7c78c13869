// ALG1's velocity law (paper section 3; MODEL.md section 3), shared with ALG2, which is defined
// as an extension of it. Header-only so both plugins compute bit-identical vectors.
#ifndef LADDER_PLUGINS_ALG1_LAW_H_
#define LADDER_PLUGINS_ALG1_LAW_H_

#include <cmath>

#include "ladder/plugin.h"

namespace ladder::alg1 {

/// ALG1's target velocity for robot R whose partner is Q, before the arrival rule:
/// towards g_R at speed v if d_R >= d_Q, else v (d_R / d_Q)^s, zero if d_R = 0.
/// `speed` receives the commanded speed (exactly v for the robot farther from its goal).
inline Vec2 Velocity(const Vec2& p_r, const Vec2& g_r, const Vec2& p_q, const Vec2& g_q, double s,
                     double v, double* speed) {
  const Vec2 to_goal = g_r - p_r;
  const double d_r = to_goal.norm();
  if (d_r == 0.0) {
    *speed = 0.0;
    return Vec2::Zero();
  }
  const double d_q = (g_q - p_q).norm();
  *speed = d_r >= d_q ? v : v * std::pow(d_r / d_q, s);
  return to_goal * (*speed / d_r);
}

/// Arrival rule (MODEL.md section 3, a choice the paper leaves open): never command a step
/// longer than the remaining distance d_R; without it a robot at full speed oscillates around
/// its goal and small tolerances never terminate.
inline Vec2 ApplyArrivalRule(const Vec2& out, double d_r, double dt) {
  const double length = out.norm();
  if (length * dt > d_r) return out * (d_r / (dt * length));
  return out;
}

}  // namespace ladder::alg1

#endif  // LADDER_PLUGINS_ALG1_LAW_H_
