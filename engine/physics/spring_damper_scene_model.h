// The spring-damper world's physics in a scene of n >= 2 robots (docs/spring-damper.md, "Scenes of
// n robots"): the two-robot Model (spring_damper_model.h) generalised from a rod with two ends to
// a rigid payload with n attachment points. That Model is left as it is (the paper's runs and the
// robot emulator step it); this class is the scene's.
//
// The payload: mass m, attachment points q_i in its frame, centre of mass at their centroid
// q_bar = (1/n) sum_i q_i, moment of inertia about it
//   I = (m / (3 n)) sum_i |q_i - q_bar|^2,
// the mass shared equally among the n spokes from the centroid to the attachment points, each
// share spread uniformly along its spoke. For n = 2 the two spokes make the uniform rod of the
// two-robot model, I = m l^2 / 12. State: centre of mass c, angle theta, velocities c', omega.
// With a_i = q_i - q_bar, d = (cos theta, sin theta) and d_perp = (-sin theta, cos theta), point i
// is at P_i = c + a_ix d + a_iy d_perp and moves at P_i' = c' + omega (a_ix d_perp - a_iy d).
// Robot i (position p_i, velocity u_i) is joined to it by a spring (k_s) and a damper (b): the
// force on the payload at P_i is
//   F_i = -k_s (P_i - p_i) - b (P_i' - u_i),
// the robot senses f_i = -F_i, and
//   m c'' = sum_i F_i,   I theta'' = sum_i (P_i - c) x F_i.
// Robot i takes w_i = v_i + k_a f_i once per control step, limited to its own maximum speed v_i
// (alone, or all robots scaled together with shared_speed_limit), and its velocity moves towards
// w_i at no more than its own acceleration limit a_i (the scene's, or max_acceleration when the
// scene gives none). Integrated with GSL's rk8pd over each control step, as the two-robot Model is.
//
// Two properties of the arithmetic, both tested: for a segment's two ends every operation is the
// two-robot Model's, so the paper's instance posed as a scene gives that Model's numbers (the
// adaptive integrator would otherwise turn a difference of one rounding into one of about its
// tolerance); and every sum over the robots is taken in an order of their attachment points, so
// relabelling the robots changes no bit.
#ifndef LADDER_PLUGINS_SPRING_DAMPER_SCENE_MODEL_H_
#define LADDER_PLUGINS_SPRING_DAMPER_SCENE_MODEL_H_

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "ladder/plugin.h"
#include "spring_damper_model.h"

namespace ladder::spring_damper {

class SceneModel {
 public:
  explicit SceneModel(const Parameters& p) : p_(p) {
    if (!(p.mass > 0 && p.stiffness >= 0 && p.damping >= 0 && p.admittance >= 0 &&
          p.max_acceleration > 0 && p.substep > 0 && p.tolerance > 0)) {
      throw std::invalid_argument(
          "spring_damper: mass, max_acceleration, substep and tolerance "
          "must be positive; stiffness, damping, admittance >= 0");
    }
  }
  SceneModel(const SceneModel&) = delete;
  SceneModel& operator=(const SceneModel&) = delete;
  ~SceneModel() {
    if (driver_ != nullptr) gsl_odeiv2_driver_free(driver_);
  }

  /// The payload at rest at the scene's start pose, robot i at rest at its start.
  /// @throws std::invalid_argument for fewer than 2 robots, coincident attachment points, a
  /// non-positive speed or acceleration limit or a non-positive dt.
  void Reset(const SceneView& scene) {
    if (driver_ != nullptr) gsl_odeiv2_driver_free(driver_);
    driver_ = nullptr;  // until this reset succeeds, Step refuses
    const size_t n = scene.robot_count();
    if (n < 2) {
      throw std::invalid_argument("spring_damper: a scene needs at least 2 robots, not " +
                                  std::to_string(n));
    }
    dt_ = scene.dt();
    if (!(dt_ > 0) || !std::isfinite(dt_)) {
      throw std::invalid_argument("spring_damper: the scene's dt must be positive");
    }
    // The robots in a canonical order, by their attachment points: every sum over the robots is
    // taken in it, so that relabelling the robots changes no bit of the motion.
    order_.resize(n);
    for (size_t i = 0; i < n; ++i) order_[i] = i;
    std::stable_sort(order_.begin(), order_.end(), [&](size_t a, size_t b) {
      const Vec2 qa = scene.attachment(a), qb = scene.attachment(b);
      return qa.x() < qb.x() || (qa.x() == qb.x() && qa.y() < qb.y());
    });
    Vec2 centroid = Vec2::Zero();
    for (const size_t i : order_) centroid += scene.attachment(i);
    centroid_ = centroid / static_cast<double>(n);
    arm_.resize(n);
    max_speed_.resize(n);
    max_accel_.resize(n);
    double spread = 0.0;
    for (const size_t i : order_) {
      arm_[i] = scene.attachment(i) - centroid_;
      spread += arm_[i].squaredNorm();
    }
    for (size_t i = 0; i < n; ++i) {
      const RobotSpec robot = scene.robot(i);
      max_speed_[i] = robot.max_speed;
      max_accel_[i] = std::isfinite(robot.max_accel) ? robot.max_accel : p_.max_acceleration;
      if (!(max_speed_[i] > 0) || !(max_accel_[i] > 0)) {
        throw std::invalid_argument("spring_damper: robot " + std::to_string(i) +
                                    " needs a positive maximum speed and acceleration");
      }
    }
    if (n == 2) {
      // The two spokes are the rod of length l: I = m l^2 / 12, computed as the two-robot Model
      // computes it (the general form below is the same number up to rounding).
      const double length = (scene.attachment(1) - scene.attachment(0)).norm();
      inertia_ = p_.mass * length * length / 12.0;
    } else {
      inertia_ = p_.mass * spread / (3.0 * static_cast<double>(n));
    }
    if (!(inertia_ > 0) || !std::isfinite(inertia_)) {
      throw std::invalid_argument(
          "spring_damper: the payload's attachment points coincide, so it has no inertia");
    }
    const Pose start = scene.start_pose();
    payload_.center = ladder::Place(start, centroid_);
    payload_.angle = start.theta;
    payload_.velocity = Vec2::Zero();
    payload_.angular_velocity = 0.0;
    robot_.resize(n);
    robot_velocity_.assign(n, Vec2::Zero());
    for (size_t i = 0; i < n; ++i) robot_[i] = scene.start(i);
    target_.assign(n, Vec2::Zero());
    ramp_start_.assign(n, Vec2::Zero());
    ramp_from_.assign(n, Vec2::Zero());
    ramp_accel_.assign(n, Vec2::Zero());
    ramp_time_.assign(n, 0.0);
    time_ = 0.0;
    step_start_ = 0.0;
    system_ = gsl_odeiv2_system{&SceneModel::Derivatives, nullptr, 6, this};
    driver_ = gsl_odeiv2_driver_alloc_y_new(&system_, gsl_odeiv2_step_rk8pd, p_.substep * dt_,
                                            p_.tolerance, p_.tolerance);
    if (driver_ == nullptr) throw std::runtime_error("spring_damper: GSL could not allocate");
    gsl_odeiv2_driver_set_hmax(driver_, p_.substep * dt_);
  }

  /// One control step; commands[i] is robot i's commanded velocity.
  /// @throws std::invalid_argument for a wrong number of commands, std::runtime_error when the
  /// integrator fails.
  void Step(const SceneCommands& commands) {
    const size_t n = robot_.size();
    if (driver_ == nullptr) throw std::logic_error("spring_damper: Step before Reset");
    if (commands.size() != n) {
      throw std::invalid_argument("spring_damper: " + std::to_string(commands.size()) +
                                  " commands for " + std::to_string(n) + " robots");
    }
    // What each robot asks of its drive for this step: command plus admittance, limited.
    for (size_t i = 0; i < n; ++i) target_[i] = commands[i] + p_.admittance * Sensed(i);
    if (p_.shared_speed_limit) {
      // Every robot scaled by the one factor that brings the fastest, relative to its own limit,
      // down to that limit.
      double scale = 1.0;
      for (size_t i = 0; i < n; ++i) {
        const double speed = target_[i].norm();
        if (speed > max_speed_[i]) scale = std::min(scale, max_speed_[i] / speed);
      }
      if (scale != 1.0) {
        for (size_t i = 0; i < n; ++i) target_[i] *= scale;
      }
    } else {
      for (size_t i = 0; i < n; ++i) {
        const double speed = target_[i].norm();
        if (speed > max_speed_[i]) target_[i] *= max_speed_[i] / speed;
      }
    }
    // The robots' motion over the step: towards w at their acceleration limit, then steady.
    for (size_t i = 0; i < n; ++i) {
      ramp_start_[i] = robot_[i];
      ramp_from_[i] = robot_velocity_[i];
      const Vec2 change = target_[i] - robot_velocity_[i];
      const double needed = change.norm() / max_accel_[i];
      ramp_time_[i] = needed;
      ramp_accel_[i] = needed > 0 ? Vec2(change / needed) : Vec2::Zero();
    }
    step_start_ = time_;
    gsl_odeiv2_driver_reset(driver_);  // the robots' motion has a kink at each control step
    double y[6] = {payload_.center.x(),   payload_.center.y(),   payload_.angle,
                   payload_.velocity.x(), payload_.velocity.y(), payload_.angular_velocity};
    double t = time_;
    const int status = gsl_odeiv2_driver_apply(driver_, &t, time_ + dt_, y);
    if (status != GSL_SUCCESS) {
      throw std::runtime_error(std::string("spring_damper: the integrator failed (") +
                               gsl_strerror(status) + "); lower substep or stiffness");
    }
    time_ += dt_;
    payload_.center = Vec2(y[0], y[1]);
    payload_.angle = y[2];
    payload_.velocity = Vec2(y[3], y[4]);
    payload_.angular_velocity = y[5];
    for (size_t i = 0; i < n; ++i) {
      robot_[i] = RobotPosition(i, dt_);
      robot_velocity_[i] = RobotVelocity(i, dt_);
    }
    if (!payload_.center.allFinite() || !std::isfinite(payload_.angle)) {
      throw std::runtime_error("spring_damper: the payload's state is not finite");
    }
  }

  size_t robot_count() const { return robot_.size(); }
  double time() const { return time_; }
  double inertia() const { return inertia_; }
  /// The payload's centre of mass (the centroid of its attachment points), angle and rates.
  const Ladder& payload() const { return payload_; }
  Ladder& mutable_payload() { return payload_; }  ///< for tests: set an initial motion
  const Vec2& robot(size_t i) const { return robot_[i]; }
  const Vec2& robot_velocity(size_t i) const { return robot_velocity_[i]; }

  /// The payload's pose: its frame's origin and angle.
  Pose pose() const {
    const Vec2 d(std::cos(payload_.angle), std::sin(payload_.angle));
    const Vec2 perp(-std::sin(payload_.angle), std::cos(payload_.angle));
    return Pose{payload_.center - (centroid_.x() * d + centroid_.y() * perp), payload_.angle};
  }
  /// Where the payload's attachment point i is.
  Vec2 Attachment(size_t i) const { return PointOf(payload_, i); }
  /// The force robot i senses from its spring and damper.
  Vec2 Sensed(size_t i) const { return -PointForce(payload_, i, robot_[i], robot_velocity_[i]); }
  /// Kinetic energy of the payload plus the springs' potential energy.
  double Energy() const {
    double e = 0.5 * p_.mass * payload_.velocity.squaredNorm() +
               0.5 * inertia_ * payload_.angular_velocity * payload_.angular_velocity;
    for (const size_t i : order_) {
      e += 0.5 * p_.stiffness * (Attachment(i) - robot_[i]).squaredNorm();
    }
    return e;
  }

  void Report(SceneState& state) const {
    for (size_t i = 0; i < robot_.size(); ++i) {
      state.SetRobot(i, robot_[i], Attachment(i), Sensed(i));
    }
    state.SetPayload(pose());
  }

 private:
  // Point i of the payload, c + a_x d + a_y d_perp with d = (cos theta, sin theta), and its
  // velocity c' + omega (a_x d_perp - a_y d), a = q_i - q_bar. Written so that for a segment's ends
  // (a_y = 0, a_x = -+l/2) every operation is the two-robot Model's, and the numbers its own.
  Vec2 PointOf(const Ladder& l, size_t i) const {
    const Vec2 d(std::cos(l.angle), std::sin(l.angle));
    const Vec2 perp(-std::sin(l.angle), std::cos(l.angle));
    return l.center + (arm_[i].x() * d + arm_[i].y() * perp);
  }
  Vec2 PointVelocity(const Ladder& l, size_t i) const {
    const Vec2 d(std::cos(l.angle), std::sin(l.angle));
    const Vec2 perp(-std::sin(l.angle), std::cos(l.angle));
    return l.velocity +
           ((arm_[i].x() * l.angular_velocity) * perp - (arm_[i].y() * l.angular_velocity) * d);
  }
  // The force on the payload at point i from robot i's spring and damper.
  Vec2 PointForce(const Ladder& l, size_t i, const Vec2& robot, const Vec2& robot_velocity) const {
    return -p_.stiffness * (PointOf(l, i) - robot) -
           p_.damping * (PointVelocity(l, i) - robot_velocity);
  }
  // Robot i's position and velocity `s` into the current step.
  Vec2 RobotPosition(size_t i, double s) const {
    const double a = std::min(s, ramp_time_[i]);
    const Vec2 at_ramp_end = ramp_start_[i] + ramp_from_[i] * a + 0.5 * ramp_accel_[i] * a * a;
    return at_ramp_end + RobotVelocity(i, a) * (s - a);
  }
  Vec2 RobotVelocity(size_t i, double s) const {
    return ramp_from_[i] + ramp_accel_[i] * std::min(s, ramp_time_[i]);
  }

  static int Derivatives(double t, const double y[], double dydt[], void* self) {
    const SceneModel& m = *static_cast<const SceneModel*>(self);
    Ladder l;
    l.center = Vec2(y[0], y[1]);
    l.angle = y[2];
    l.velocity = Vec2(y[3], y[4]);
    l.angular_velocity = y[5];
    const double s = t - m.step_start_;
    Vec2 force = Vec2::Zero();
    double torque = 0.0;
    for (const size_t i : m.order_) {
      const Vec2 f = m.PointForce(l, i, m.RobotPosition(i, s), m.RobotVelocity(i, s));
      const Vec2 arm = m.PointOf(l, i) - l.center;
      force += f;
      torque += arm.x() * f.y() - arm.y() * f.x();
    }
    dydt[0] = y[3];
    dydt[1] = y[4];
    dydt[2] = y[5];
    dydt[3] = force.x() / m.p_.mass;
    dydt[4] = force.y() / m.p_.mass;
    dydt[5] = torque / m.inertia_;
    return GSL_SUCCESS;
  }

  Parameters p_;
  double dt_ = 1.0, inertia_ = 1.0, time_ = 0.0, step_start_ = 0.0;
  Vec2 centroid_ = Vec2::Zero();  ///< q_bar, in the payload's frame
  std::vector<Vec2> arm_;         ///< q_i - q_bar, in the payload's frame
  std::vector<size_t> order_;     ///< the robots by their attachment points: the order of sums
  std::vector<double> max_speed_, max_accel_;
  Ladder payload_;
  std::vector<Vec2> robot_, robot_velocity_, target_;
  std::vector<Vec2> ramp_start_, ramp_from_, ramp_accel_;
  std::vector<double> ramp_time_;
  gsl_odeiv2_system system_{};
  gsl_odeiv2_driver* driver_ = nullptr;
};

}  // namespace ladder::spring_damper

#endif  // LADDER_PLUGINS_SPRING_DAMPER_SCENE_MODEL_H_
