#include "instance.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <string_view>

#include "error.h"
#include "text.h"

namespace ladder {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

void CheckPair(const Vec2& a, const Vec2& b, const char* a_name, const char* b_name,
               double ladder_length) {
  const double length = (a - b).norm();
  if (length == 0.0) {
    throw InputError(std::string("instance: robots A and B coincide at ") + a_name + " = " +
                     b_name + " = " + PointText(a) +
                     "; they must be ladder_length = " + FormatNumber(ladder_length) + " apart");
  }
  if (std::abs(length - ladder_length) > kLadderLengthRelTolerance * ladder_length) {
    throw InputError(std::string("instance: |") + a_name + " - " + b_name + "| = " +
                     FormatNumber(length) + " but ladder_length = " + FormatNumber(ladder_length) +
                     "; the two robots must be exactly one ladder length apart (relative "
                     "tolerance 1e-6) at start and at goal");
  }
}

double WrapDegrees(double deg) {
  double w = std::remainder(deg, 360.0);  // [-180, 180]
  if (w <= -180.0) w += 360.0;
  return w;
}

}  // namespace

Instance PaperFamilyInstance(double L, double alpha_deg, double ladder_length, double robot_radius,
                             double max_speed, double dt) {
  const double a = alpha_deg * kDegToRad;
  const double c = std::cos(a);
  const double s = std::sin(a);
  Instance inst;
  inst.b_start = Vec2(0.0, 0.0);
  inst.b_goal = Vec2(L, 0.0);
  inst.a_start = Vec2(ladder_length * c, ladder_length * s);
  inst.a_goal = Vec2(L - ladder_length * c, ladder_length * s);
  inst.ladder_length = ladder_length;
  inst.robot_radius = robot_radius;
  inst.max_speed = max_speed;
  inst.dt = dt;
  return inst;
}

Instance BuildInstance(const InstanceSpec& spec, double dt) {
  Instance inst;
  const double speed = std::max(spec.speed_a(), spec.speed_b());
  if (spec.paper_family) {
    if (!std::isfinite(spec.L) || spec.L < 0.0) {
      throw InputError("instance.L = " + FormatNumber(spec.L) +
                       " is not allowed; L (the distance B travels) must be a finite number >= 0");
    }
    if (spec.ladder_length > 0.0 && spec.L > kMaxExtentInLadderLengths * spec.ladder_length) {
      throw InputError(
          "instance.L = " + FormatNumber(spec.L) + " is too large: L must be at most " +
          FormatNumber(kMaxExtentInLadderLengths) + " ladder lengths (" +
          FormatNumber(kMaxExtentInLadderLengths * spec.ladder_length) +
          "), beyond which double precision cannot hold the ladder's length to " + "1e-6");
    }
    if (!std::isfinite(spec.alpha_deg) || spec.alpha_deg < 0.0 || spec.alpha_deg > 180.0) {
      throw InputError("instance.alpha_deg = " + FormatNumber(spec.alpha_deg) +
                       " is not allowed; alpha_deg must be in [0, 180] (the paper uses 0 < alpha "
                       "<= 90)");
    }
    inst = PaperFamilyInstance(spec.L, spec.alpha_deg, spec.ladder_length, spec.robot_radius, speed,
                               dt);
  } else {
    inst = Instance{spec.a_start,       spec.b_start,      spec.a_goal, spec.b_goal,
                    spec.ladder_length, spec.robot_radius, speed,       dt};
  }
  ValidateInstance(inst);
  return inst;
}

void ValidateInstance(const Instance& inst) {
  const struct {
    const char* name;
    double value;
  } scalars[] = {{"ladder_length", inst.ladder_length},
                 {"robot_radius", inst.robot_radius},
                 {"max_speed", inst.max_speed},
                 {"run.dt", inst.dt}};
  for (const auto& s : scalars) {
    if (!std::isfinite(s.value)) {
      throw InputError(std::string("instance: ") + s.name + " = " + FormatNumber(s.value) +
                       " is not a finite number");
    }
  }
  const struct {
    const char* name;
    const Vec2& p;
  } points[] = {{"a_start", inst.a_start},
                {"b_start", inst.b_start},
                {"a_goal", inst.a_goal},
                {"b_goal", inst.b_goal}};
  for (const auto& p : points) {
    if (!p.p.allFinite()) {
      throw InputError(std::string("instance: ") + p.name + " = " + PointText(p.p) +
                       " is not a pair of finite numbers");
    }
  }
  if (inst.ladder_length <= 0.0) {
    throw InputError("instance: ladder_length = " + FormatNumber(inst.ladder_length) +
                     " must be > 0");
  }
  if (inst.robot_radius < 0.0) {
    throw InputError("instance: robot_radius = " + FormatNumber(inst.robot_radius) +
                     " must be >= 0");
  }
  if (inst.max_speed <= 0.0) {
    throw InputError("instance: max_speed = " + FormatNumber(inst.max_speed) + " must be > 0");
  }
  if (inst.dt <= 0.0) {
    throw InputError("run.dt = " + FormatNumber(inst.dt) + " must be > 0");
  }
  for (const auto& s : scalars) {
    const bool may_be_zero = std::string_view(s.name) == "robot_radius";
    if (s.value > kMaxMagnitude || (!may_be_zero && s.value < kMinMagnitude)) {
      throw InputError(std::string("instance: ") + s.name + " = " + FormatNumber(s.value) +
                       " is too " + (s.value > kMaxMagnitude ? "large" : "small") +
                       ": ladder_length, max_speed and run.dt must be in [" +
                       FormatNumber(kMinMagnitude) + ", " + FormatNumber(kMaxMagnitude) +
                       "] and robot_radius at most " + FormatNumber(kMaxMagnitude) +
                       ", so that a run's arithmetic cannot overflow; rescale the units");
    }
  }
  if (inst.max_speed * inst.dt > kMaxExtentInLadderLengths * inst.ladder_length) {
    throw InputError("instance: a step of max_speed * run.dt = " + FormatNumber(inst.max_speed) +
                     " * " + FormatNumber(inst.dt) + " = " +
                     FormatNumber(inst.max_speed * inst.dt) + " may cross more than " +
                     FormatNumber(kMaxExtentInLadderLengths) + " ladder lengths (" +
                     FormatNumber(kMaxExtentInLadderLengths * inst.ladder_length) +
                     "), beyond which double precision cannot hold the ladder's length to 1e-6; "
                     "lower run.dt or max_speed");
  }
  for (const auto& p : points) {
    const double extent = std::max(std::abs(p.p.x()), std::abs(p.p.y()));
    if (extent > kMaxExtentInLadderLengths * inst.ladder_length) {
      throw InputError(std::string("instance: ") + p.name + " = " + PointText(p.p) +
                       " is too far out: coordinates must be at most " +
                       FormatNumber(kMaxExtentInLadderLengths) + " ladder lengths (" +
                       FormatNumber(kMaxExtentInLadderLengths * inst.ladder_length) +
                       ") from the origin, beyond which double precision cannot hold the "
                       "ladder's length to 1e-6");
    }
  }
  CheckPair(inst.a_start, inst.b_start, "a_start", "b_start", inst.ladder_length);
  CheckPair(inst.a_goal, inst.b_goal, "a_goal", "b_goal", inst.ladder_length);
}

PaperFrame DescribeInstance(const Instance& inst) {
  PaperFrame frame;
  Vec2 a = inst.a_start, b = inst.b_start, a_goal = inst.a_goal, b_goal = inst.b_goal;
  if ((a_goal - a).norm() > (b_goal - b).norm()) {
    std::swap(a, b);
    std::swap(a_goal, b_goal);
    frame.labels_swapped = true;
  }
  const Vec2 travel = b_goal - b;
  frame.L = travel.norm();
  const double heading = frame.L > 0.0 ? std::atan2(travel.y(), travel.x()) : 0.0;
  const Vec2 start = a - b;
  const Vec2 goal = a_goal - b_goal;
  frame.alpha_deg = WrapDegrees(std::atan2(start.y(), start.x()) / kDegToRad - heading / kDegToRad);
  frame.beta_deg = WrapDegrees(std::atan2(goal.y(), goal.x()) / kDegToRad - heading / kDegToRad);
  return frame;
}

PaperFrame DescribeForRecord(const InstanceSpec& spec, const Instance& instance) {
  if (!spec.paper_family) return DescribeInstance(instance);
  PaperFrame frame;
  frame.L = spec.L;
  frame.alpha_deg = spec.alpha_deg;
  frame.beta_deg = 180.0 - spec.alpha_deg;
  return frame;
}

std::string PointText(const Vec2& p) {
  return "(" + FormatNumber(p.x()) + ", " + FormatNumber(p.y()) + ")";
}

}  // namespace ladder
