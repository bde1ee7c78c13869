// The minimum-time motion of a rigid payload carried by n robots, each with its own speed bound,
// by direct transcription solved with Ipopt (docs/collocation.md).
//
// The payload's pose (x, y, theta) is the state, at N + 1 nodes of a free final time T; robot i
// sits at p_i = (x, y) + R(theta) q_i. Between consecutive nodes, each robot's chord is bounded:
// |p_i(k + 1) - p_i(k)| <= v_i T / N. A chord is never longer than the arc, so the NLP relaxes the
// continuous problem: its time T_N is at most the optimum T* (for a global optimum of the NLP) and
// at least the lower bound max_i |g_i - s_i| / v_i (the chords of one robot add up to at least its
// straight distance). Through the poses it finds, the payload turning about each interval's fixed
// point at a constant rate, the robots move at constant speeds along arcs: a feasible motion of
// time T_feasible >= T*, longer than the chords only by (dtheta / 2) / sin(dtheta / 2).
// The mesh is refined until (T_feasible - T_N) / T_feasible falls below the tolerance: both times
// then bracket T* that closely, if the NLP's optimum is global. The gap falls as 1 / N^2, so each
// refinement goes straight to the N it predicts (with a margin), warm started from the last
// solution's poses and multipliers.
//
// With accelerations (Problem::accel, docs/collocation.md "Acceleration bounds"), the state is the
// pose and its rate at the nodes, the pose's acceleration constant on each interval, the payload
// at rest at both ends; speeds are bounded at the nodes and accelerations at both ends of every
// interval. The motion the NLP finds is checked densely with a bound on its curvature between the
// samples and slowed down uniformly where it is needed: its time is always a real motion's.
#ifndef LADDER_PLUGINS_SOLVERS_COLLOCATION_COLLOCATION_MATH_H_
#define LADDER_PLUGINS_SOLVERS_COLLOCATION_COLLOCATION_MATH_H_

#include <string>
#include <vector>

#include "ladder/scene.h"

namespace ladder::collocation {

struct Problem {
  std::vector<Vec2> body;     ///< q_i, the attachment points in the payload's frame
  std::vector<double> speed;  ///< v_i > 0
  /// a_i > 0, +infinity for a robot without a bound; empty: no robot has one (speeds only)
  std::vector<double> accel;
  Pose start, goal;  ///< the payload's poses (theta in radians)
};

struct Options {
  int initial_intervals = 16;
  int max_intervals = 512;
  double tolerance = 1e-4;    ///< relative gap (T_feasible - T_N) / T_feasible that ends refining
  int max_iterations = 3000;  ///< Ipopt's, per solve
  double max_seconds = 60.0;  ///< wall-clock budget of the whole solve; spent, refining stops
};

enum class Status { kOptimal, kLocal, kFailed };

struct Result {
  Status status = Status::kFailed;
  double time = 0.0;              ///< T_feasible: the time of the motion found (an upper bound)
  double relaxed_time = 0.0;      ///< T_N of the last mesh
  double lower_bound = 0.0;       ///< max_i |g_i - s_i| / v_i
  int iterations = 0;             ///< Ipopt's, summed over every solve
  int intervals = 0;              ///< N of the last mesh
  bool counterclockwise = true;   ///< the payload's sense of rotation in the motion found
  std::string message;            ///< the mesh, the gap, and Ipopt's reason where a solve failed
  std::vector<Pose> path;         ///< the poses at the last mesh's nodes
  std::vector<double> node_time;  ///< the time at each node of the feasible motion
  /// With accelerations only (empty otherwise): at each node, the velocity of `pivot` and the
  /// payload's rate of turn. Between two nodes the pivot's position and theta are quadratic in
  /// time (constant accelerations), the motion PoseAt follows.
  std::vector<Pose> rate;
  Vec2 pivot = Vec2::Zero();  ///< a point of the payload's frame (its attachment points' centroid)
};

/// Solves `problem`. Never throws for a well-formed problem (at least two points, positive
/// speeds, accelerations either none or one per robot, each positive or +infinity);
/// @throws std::invalid_argument otherwise. With no finite acceleration, the speeds-only problem.
Result Solve(const Problem& problem, const Options& options);

/// The time of the feasible motion through the poses of `path`: between two nodes the payload
/// turns at a constant rate about the point the displacement leaves fixed (Interpolate), so each
/// robot moves at a constant speed along an arc of its chord times ArcPerChord(dtheta); each
/// interval takes its slowest robot's time. `node_time`, if given, gets the time at each node.
double FeasibleTime(const Problem& problem, const std::vector<Pose>& path,
                    std::vector<double>* node_time = nullptr);

/// (dtheta / 2) / sin(dtheta / 2): an arc's length over its chord when it turns by dtheta.
double ArcPerChord(double dtheta);

/// The pose at u in [0, 1] of the constant-rate rotation from `from` to `to` about their fixed
/// point (a straight translation when they have one angle).
Pose Interpolate(const Pose& from, const Pose& to, double u);

const char* StatusName(Status status);

/// The payload's pose at time t (clamped to [0, r.time]) of an accelerated motion (r.rate not
/// empty): constant accelerations of the pivot and of theta between two nodes.
Pose PoseAt(const Result& r, double t);

/// For tests: the largest relative error of the accelerated transcription's exact Jacobian and
/// Hessian of the Lagrangian against central finite differences, at a random point (from `seed`)
/// on `intervals` intervals of `problem` (which must have accelerations).
struct DerivativeErrors {
  double jacobian = 0.0, hessian = 0.0;
};
DerivativeErrors CheckAcceleratedDerivatives(const Problem& problem, int intervals, unsigned seed);

}  // namespace ladder::collocation

#endif  // LADDER_PLUGINS_SOLVERS_COLLOCATION_COLLOCATION_MATH_H_
