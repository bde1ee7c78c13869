// Problem instances: the paper's symmetric family and explicit start/goal points (docs/model.md).
#ifndef LADDER_ENGINE_INSTANCE_H_
#define LADDER_ENGINE_INSTANCE_H_

#include <optional>
#include <string>

#include "ladder/plugin.h"

namespace ladder {

/// How a config describes an instance; turned into an Instance by BuildInstance.
struct InstanceSpec {
  double ladder_length = 100.0;  ///< l
  double robot_radius = 10.0;    ///< r
  double max_speed = 1.0;        ///< v
  /// v_A and v_B where given (instance.max_speed_a, max_speed_b); otherwise max_speed. When they
  /// differ the instance is a scene of robots of different capabilities (SceneOfInstance with the
  /// spec), and the Instance's own max_speed is the faster one's; when both are given alike, it is
  /// theirs.
  std::optional<double> max_speed_a, max_speed_b;
  double speed_a() const { return max_speed_a.value_or(max_speed); }
  double speed_b() const { return max_speed_b.value_or(max_speed); }
  bool unequal_speeds() const { return speed_a() != speed_b(); }
  bool paper_family = true;  ///< true: L and alpha_deg; false: the four explicit points
  /// false: [instance] gives neither the family nor the points, only the ladder and the robots,
  /// which a [scene] template places (docs/scenes.md, "The scene library").
  bool placed = true;
  double L = 0.0;          ///< |BB'| of the family
  double alpha_deg = 0.0;  ///< alpha of the family, degrees; beta = 180 - alpha
  Vec2 a_start = Vec2::Zero();
  Vec2 b_start = Vec2::Zero();
  Vec2 a_goal = Vec2::Zero();
  Vec2 b_goal = Vec2::Zero();
};

/// The paper's family (section 5.2): B = (0,0), B' = (L,0), A = l(cos a, sin a),
/// A' = (L - l cos a, l sin a).
Instance PaperFamilyInstance(double L, double alpha_deg, double ladder_length, double robot_radius,
                             double max_speed, double dt);

/// Builds the instance and checks it (ValidateInstance). @throws InputError
Instance BuildInstance(const InstanceSpec& spec, double dt);

/// "(x, y)" with FormatNumber's shortest round-trip digits, for messages.
std::string PointText(const Vec2& p);

/// Relative tolerance on |AB| = |A'B'| = l for explicit points.
inline constexpr double kLadderLengthRelTolerance = 1e-6;
/// The largest coordinate (and paper-family L), in ladder lengths: beyond it the rounding of the
/// coordinates alone (2.2e-16 of their size) approaches kLadderLengthRelTolerance.
inline constexpr double kMaxExtentInLadderLengths = 1e6;

/// The largest ladder_length, robot_radius, max_speed and dt, and the smallest positive
/// ladder_length, max_speed and dt: within them the products a run forms (a step of
/// max_speed · dt, up to 1e12 of them, squared distances of up to a million ladder lengths,
/// sigma = 100 |x| / ladder_length summed over every step, a distance over max_speed) stay far
/// from overflow, so no run's numbers can become infinite.
inline constexpr double kMaxMagnitude = 1e100;
inline constexpr double kMinMagnitude = 1e-100;

/// @throws InputError if a number is not finite, l, v or dt is not positive, r is negative, a
/// scalar is outside [kMinMagnitude, kMaxMagnitude] (r: at most kMaxMagnitude), a step
/// max_speed · dt crosses more than kMaxExtentInLadderLengths ladder lengths,
/// the robots coincide, or |AB| or |A'B'| differs from l (giving both lengths).
void ValidateInstance(const Instance& instance);

/// The instance seen in the paper's frame (docs/reference-solver.md): labels chosen so that B
/// travels farther, B at the origin, B' on the positive x axis. Angles in degrees in (-180, 180].
struct PaperFrame {
  double L = 0.0;
  double alpha_deg = 0.0;
  double beta_deg = 0.0;
  bool labels_swapped = false;  ///< the instance's A is the paper's B
};
PaperFrame DescribeInstance(const Instance& instance);

/// What a run reports as L, alpha_deg, beta_deg: the family's own parameters (beta = 180 - alpha),
/// or DescribeInstance of explicit points.
PaperFrame DescribeForRecord(const InstanceSpec& spec, const Instance& instance);

}  // namespace ladder

#endif  // LADDER_ENGINE_INSTANCE_H_
