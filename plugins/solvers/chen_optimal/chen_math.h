// The time-optimal motion of Chen, Suzuki and Yamashita (1997) for two robots carrying a ladder
// whose speeds are 0 or v at every moment (paper section 2; docs/reference-solver.md).
//
// Everything here works in the paper's frame and in ladder units: the ladder has length 1, the
// speed is 1, robot B goes from (0, 0) to (L, 0), robot A is B + (cos theta, sin theta), and the
// ladder turns counterclockwise from theta = a to theta = b > a. Clockwise motions are handled by
// the caller by mirroring the plane (y -> -y). A time T here is T * l / v in world units.
#ifndef LADDER_PLUGINS_CHEN_MATH_H_
#define LADDER_PLUGINS_CHEN_MATH_H_

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "ladder/plugin.h"

namespace ladder::chen {

/// F(phi, k), E(phi, k) and D(phi, k) = (F - E) / k^2 for any phi and 0 <= k < 1 (and for
/// k >= 1 where k |sin(phi)| <= 1 and |phi| <= pi/2), with the
/// modulus k (not m = k^2), reducing phi by multiples of pi (each adds twice the complete
/// integral). @throws std::domain_error if GSL reports an error.
double EllipticF(double phi, double k);
double EllipticE(double phi, double k);
double EllipticD(double phi, double k);

/// Theorem 1, case 2: the lower bound L/v is attained iff 0 < a < b < pi and
/// tan(b/2) <= tan(a/2) e^{2L}.
bool Theorem1Holds(double a, double b, double L);

/// Left-hand sides of equations (12) and (13) minus their right-hand sides (L, 0), in the form
/// that avoids cancellation: (F - E)/c = c D and the difference of square roots rationalised.
/// NaN when c >= 1 and the motion would reach theta' = 0 between a and b (no such motion).
Eigen::Vector2d Theorem2Residual(double c, double delta, double a, double b, double L);

/// Equation (14) with v = 1: t = (F(b + delta, c) - F(a + delta, c)) / 2 (NaN as above).
double Theorem2Time(double c, double delta, double a, double b);

/// A solution (c, delta) of (12)-(13) and its time (14).
struct Extremal {
  double c = 0.0;
  double delta = 0.0;
  double time = 0.0;
  double residual = 0.0;  ///< max norm of (12)-(13) at (c, delta)
};

/// Where the root finder starts: the `starts` grid points (c, delta) with the smallest residual,
/// from a grid of the given c values times `delta_count` equally spaced deltas.
struct SearchGrid {
  std::vector<double> c_values = {
      0.02,     0.15,     0.35,     0.55,     0.75,     0.9,      0.97,     0.99,     1 - 1e-3,
      1 - 1e-4, 1 - 1e-5, 1 - 1e-6, 1 - 1e-7, 1 - 1e-8, 1 + 1e-6, 1 + 1e-4, 1 + 1e-2, 1.05,
      1.2,      1.5,      2.0,      3.0,      5.0,      10.0,     30.0};
  int delta_count = 24;
  size_t starts = 12;
  /// Extra starts for c close to 1: 1 - c in linger_gaps, the lingering angle at
  /// linger_positions + 1 places from a to b; the best linger_starts of them are refined.
  std::vector<double> linger_gaps = {1e-3, 1e-5, 1e-7, 1e-9};
  int linger_positions = 8;
  size_t linger_starts = 8;
  /// Extra starts for small c, from the linearisation of the equations about c = 0.
  size_t small_starts = 4;
  /// Evaluate only the grid points whose residual a proven lower bound does not rule out of the
  /// best `starts` (docs/reference-solver.md section 9). The extremals are the same, bit for
  /// bit, as with false, which evaluates every point.
  bool bounded = true;
};

/// Every distinct solution c > 0 that GSL's hybrid solver finds from the grid's starting points,
/// sorted by time (fastest first). For c >= 1 only motions along which c |sin(theta + delta)|
/// stays below 1 (so that theta' > 0 throughout) count.
std::vector<Extremal> FindExtremals(double a, double b, double L, const SearchGrid& grid = {});

/// Samples (t, A, B) in the paper's frame (ladder units).
using FrameSampler = std::function<void(double t, const Vec2& a, const Vec2& b)>;

/// The result of integrating a motion and checking it against the boundary conditions.
struct MotionCheck {
  double end_error = 0.0;     ///< max of |B(T) - (L, 0)|, |A(T) - A'| and |theta(T) - b|
  double speed_error = 0.0;   ///< max over samples of | |B'| - 1 | and | |A'| - 1 |
  double length_error = 0.0;  ///< max over samples of | |A - B| - 1 |, A integrated on its own
  std::string failure;        ///< non-empty if the integrator itself failed
};

/// Integrates equations (9)-(11) (and A's own velocity, B' + theta' (-sin, cos)) from
/// (0, 0, a) for the extremal's time with GSL's rk8pd. Calls `sampler` every `sample_dt` and at
/// the end when it is given (sample_dt > 0).
MotionCheck IntegrateTheorem2(const Extremal& e, double a, double b, double L, double sample_dt,
                              const FrameSampler* sampler);

/// The Theorem 1 motion: B goes straight at speed 1 while A turns about it with
/// theta' = 2 sin(theta) (A's speed is then 1) until theta = b, then both translate.
/// Closed form; checked the same way as Theorem 2 motions.
MotionCheck SampleTheorem1(double a, double b, double L, double sample_dt,
                           const FrameSampler* sampler);

}  // namespace ladder::chen

#endif  // LADDER_PLUGINS_CHEN_MATH_H_
