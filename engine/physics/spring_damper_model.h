// The spring-damper world's physics (docs/spring-damper.md), apart from the plugin so that it can
// be tested directly. The ladder is a rigid rod (mass m, moment of inertia m l^2 / 12 about its
// centre): centre c, angle theta, velocities c', omega. Each robot R is joined to its ladder end
// e_R by a spring (stiffness k_s) and a damper (b): the force on the end is
//   F_R = -k_s (e_R - p_R) - b (e_R' - u_R),
// and the robot senses f_R = -F_R. A robot is velocity-controlled: once per control step it takes
// the commanded velocity plus its admittance to the sensed force, w_R = v_R + k_a f_R (the paper's
// w = v + k x in physical form), limited to the maximum speed, and its velocity u_R moves towards
// w_R at no more than the maximum acceleration. The ladder follows Newton's laws,
//   m c'' = F_A + F_B,   I theta'' = sum_R (e_R - c) x F_R,
// integrated with GSL's rk8pd over each control step (the robots' motion within the step is known
// exactly: constant acceleration until u_R reaches w_R, then constant velocity).
#ifndef LADDER_PLUGINS_SPRING_DAMPER_MODEL_H_
#define LADDER_PLUGINS_SPRING_DAMPER_MODEL_H_

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "ladder/plugin.h"

namespace ladder::spring_damper {

struct Parameters {
  double mass = 1.0;                ///< ladder mass
  double stiffness = 1.0;           ///< k_s, force per length unit, each spring
  double damping = 1.0;             ///< b, force per speed unit, each damper
  double admittance = 0.1;          ///< k_a, speed per force unit
  double max_acceleration = 1.0;    ///< of each robot, length units per time unit squared
  bool shared_speed_limit = false;  ///< true: scale both robots together (the paper's 5.1)
  double substep = 0.05;            ///< largest integrator step, in control steps
  double tolerance = 1e-9;          ///< integrator's absolute and relative error per step
};

/// The ladder's state: centre, angle, and their rates.
struct Ladder {
  Vec2 center = Vec2::Zero();
  double angle = 0.0;
  Vec2 velocity = Vec2::Zero();
  double angular_velocity = 0.0;
};

class Model {
 public:
  explicit Model(const Parameters& p) : p_(p) {
    if (!(p.mass > 0 && p.stiffness >= 0 && p.damping >= 0 && p.admittance >= 0 &&
          p.max_acceleration > 0 && p.substep > 0 && p.tolerance > 0)) {
      throw std::invalid_argument(
          "spring_damper: mass, max_acceleration, substep and tolerance "
          "must be positive; stiffness, damping, admittance >= 0");
    }
  }
  Model(const Model&) = delete;
  Model& operator=(const Model&) = delete;
  ~Model() {
    if (driver_ != nullptr) gsl_odeiv2_driver_free(driver_);
  }

  /// Robots at rest at the instance's starts, the ladder at rest between them, its ends at the
  /// robots (springs relaxed) when |AB| = l.
  void Reset(const Instance& instance) {
    length_ = instance.ladder_length;
    max_speed_ = instance.max_speed;
    dt_ = instance.dt;
    inertia_ = p_.mass * length_ * length_ / 12.0;
    robot_ = {instance.a_start, instance.b_start};
    robot_velocity_ = {Vec2::Zero(), Vec2::Zero()};
    const Vec2 between = instance.b_start - instance.a_start;
    if (between.norm() == 0.0) throw std::runtime_error("the robots coincide at the start");
    ladder_.center = 0.5 * (instance.a_start + instance.b_start);
    ladder_.angle = std::atan2(between.y(), between.x());
    ladder_.velocity = Vec2::Zero();
    ladder_.angular_velocity = 0.0;
    braking_ = {false, false};
    time_ = 0.0;
    if (driver_ != nullptr) gsl_odeiv2_driver_free(driver_);
    system_ = gsl_odeiv2_system{&Model::Derivatives, nullptr, 6, this};
    driver_ = gsl_odeiv2_driver_alloc_y_new(&system_, gsl_odeiv2_step_rk8pd, p_.substep * dt_,
                                            p_.tolerance, p_.tolerance);
    gsl_odeiv2_driver_set_hmax(driver_, p_.substep * dt_);
  }

  /// One control step with the robots' commanded velocities.
  void Step(const Vec2& command_a, const Vec2& command_b) {
    // What each robot asks of its drive for this step: command plus admittance, limited.
    std::array<Vec2, 2> w;
    for (int r = 0; r < 2; ++r) {
      w[r] = braking_[r] ? Vec2::Zero()
                         : Vec2((r == 0 ? command_a : command_b) + p_.admittance * Sensed(r));
    }
    const double fastest = std::max(w[0].norm(), w[1].norm());
    for (int r = 0; r < 2; ++r) {
      const double n = w[r].norm();
      const double limit = p_.shared_speed_limit ? fastest : n;
      if (limit > max_speed_) w[r] *= max_speed_ / limit;
    }
    // The robots' motion over the step: towards w at the maximum acceleration, then steady.
    for (int r = 0; r < 2; ++r) {
      ramp_start_[r] = robot_[r];
      ramp_from_[r] = robot_velocity_[r];
      const Vec2 change = w[r] - robot_velocity_[r];
      const double needed = change.norm() / p_.max_acceleration;
      ramp_time_[r] = needed;
      ramp_accel_[r] = needed > 0 ? Vec2(change / needed) : Vec2::Zero();
    }
    step_start_ = time_;
    gsl_odeiv2_driver_reset(driver_);  // the robots' motion has a kink at each control step
    double y[6] = {ladder_.center.x(),   ladder_.center.y(),   ladder_.angle,
                   ladder_.velocity.x(), ladder_.velocity.y(), ladder_.angular_velocity};
    double t = time_;
    const int status = gsl_odeiv2_driver_apply(driver_, &t, time_ + dt_, y);
    if (status != GSL_SUCCESS) {
      throw std::runtime_error(std::string("spring_damper: the integrator failed (") +
                               gsl_strerror(status) + "); lower substep or stiffness");
    }
    time_ += dt_;
    ladder_.center = Vec2(y[0], y[1]);
    ladder_.angle = y[2];
    ladder_.velocity = Vec2(y[3], y[4]);
    ladder_.angular_velocity = y[5];
    for (int r = 0; r < 2; ++r) {
      robot_[r] = RobotPosition(r, dt_);
      robot_velocity_[r] = RobotVelocity(r, dt_);
    }
    if (!std::isfinite(ladder_.center.x()) || !std::isfinite(ladder_.angle)) {
      throw std::runtime_error("spring_damper: the ladder's state is not finite");
    }
  }

  /// A braking robot ignores its command and the sensed force and comes to rest within its
  /// acceleration limit (a stop, or a watchdog that saw no command).
  void SetBraking(int r, bool braking) { braking_[r] = braking; }
  bool braking(int r) const { return braking_[r]; }
  double time() const { return time_; }

  const Ladder& ladder() const { return ladder_; }
  Ladder& mutable_ladder() { return ladder_; }  ///< for tests: set an initial motion
  const Vec2& robot(int r) const { return robot_[r]; }
  const Vec2& robot_velocity(int r) const { return robot_velocity_[r]; }

  /// The ladder's end at robot r (0: A, the end at angle + pi).
  Vec2 End(int r) const { return EndOf(ladder_, r); }
  /// The force robot r senses from its spring and damper.
  Vec2 Sensed(int r) const { return -EndForce(ladder_, r, robot_[r], robot_velocity_[r]); }
  /// Kinetic energy of the ladder plus the springs' potential energy.
  double Energy() const {
    double e = 0.5 * p_.mass * ladder_.velocity.squaredNorm() +
               0.5 * inertia_ * ladder_.angular_velocity * ladder_.angular_velocity;
    for (int r = 0; r < 2; ++r) e += 0.5 * p_.stiffness * (End(r) - robot_[r]).squaredNorm();
    return e;
  }

  void Report(WorldState* s) const {
    for (int r = 0; r < 2; ++r) {
      s->position[r] = robot_[r];
      s->ladder_end[r] = End(r);
      s->spring[r] = End(r) - robot_[r];
      s->force[r] = Sensed(r);
    }
  }

 private:
  Vec2 EndOf(const Ladder& l, int r) const {
    const Vec2 d(std::cos(l.angle), std::sin(l.angle));
    return l.center + (r == 0 ? -0.5 : 0.5) * length_ * d;
  }
  Vec2 EndVelocity(const Ladder& l, int r) const {
    const Vec2 perp(-std::sin(l.angle), std::cos(l.angle));
    return l.velocity + (r == 0 ? -0.5 : 0.5) * length_ * l.angular_velocity * perp;
  }
  // The force on the ladder's end r from its spring and damper.
  Vec2 EndForce(const Ladder& l, int r, const Vec2& robot, const Vec2& robot_velocity) const {
    return -p_.stiffness * (EndOf(l, r) - robot) -
           p_.damping * (EndVelocity(l, r) - robot_velocity);
  }
  // Robot r's position and velocity `s` into the current step.
  Vec2 RobotPosition(int r, double s) const {
    const double a = std::min(s, ramp_time_[r]);
    const Vec2 at_ramp_end = ramp_start_[r] + ramp_from_[r] * a + 0.5 * ramp_accel_[r] * a * a;
    return at_ramp_end + RobotVelocity(r, a) * (s - a);
  }
  Vec2 RobotVelocity(int r, double s) const {
    return ramp_from_[r] + ramp_accel_[r] * std::min(s, ramp_time_[r]);
  }

  static int Derivatives(double t, const double y[], double dydt[], void* self) {
    const Model& m = *static_cast<const Model*>(self);
    Ladder l;
    l.center = Vec2(y[0], y[1]);
    l.angle = y[2];
    l.velocity = Vec2(y[3], y[4]);
    l.angular_velocity = y[5];
    const double s = t - m.step_start_;
    Vec2 force = Vec2::Zero();
    double torque = 0.0;
    for (int r = 0; r < 2; ++r) {
      const Vec2 f = m.EndForce(l, r, m.RobotPosition(r, s), m.RobotVelocity(r, s));
      const Vec2 arm = m.EndOf(l, r) - l.center;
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
  double length_ = 1.0, max_speed_ = 1.0, dt_ = 1.0, inertia_ = 1.0, time_ = 0.0;
  double step_start_ = 0.0;
  Ladder ladder_;
  std::array<Vec2, 2> robot_{Vec2::Zero(), Vec2::Zero()};
  std::array<Vec2, 2> robot_velocity_{Vec2::Zero(), Vec2::Zero()};
  std::array<Vec2, 2> ramp_start_{Vec2::Zero(), Vec2::Zero()};
  std::array<Vec2, 2> ramp_from_{Vec2::Zero(), Vec2::Zero()};
  std::array<Vec2, 2> ramp_accel_{Vec2::Zero(), Vec2::Zero()};
  std::array<double, 2> ramp_time_{0.0, 0.0};
  std::array<bool, 2> braking_{false, false};
  gsl_odeiv2_system system_{};
  gsl_odeiv2_driver* driver_ = nullptr;
};

}  // namespace ladder::spring_damper

#endif  // LADDER_PLUGINS_SPRING_DAMPER_MODEL_H_
