// ALG3: a distributed, memoryless controller that turns the ladder only as much as the remaining
// path still requires (docs/alg3.md). Each robot names the robot farther from its goal the
// leader. While Theorem 1 of Asahiro et al. says the current state can still finish in the
// leader's remaining distance / v, the leader heads straight for its goal at v and the follower
// adds the rotation about the leader that spreads the remaining log-tan angle evenly over that
// distance. Where the test fails, the ladder turns about its midpoint while the midpoint slides
// along the ladder (the shape of Theorem 2's optimal motion), as fast as the midpoint's way
// requires against the turn still to do. Written against the public SDK only;
// no state between calls.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "ladder/plugin.h"

namespace ladder::alg3 {
namespace {

double Cross(const Vec2& a, const Vec2& b) {
  return a.x() * b.y() - a.y() * b.x();
}

/// The signed angle from `from` to `to`, in (-pi, pi] (radians).
double AngleFromTo(const Vec2& from, const Vec2& to) {
  const double a = std::atan2(Cross(from, to), from.dot(to));
  return a <= -std::numbers::pi ? std::numbers::pi : a;
}

double Wrap(double a) {
  while (a > std::numbers::pi) a -= 2 * std::numbers::pi;
  while (a <= -std::numbers::pi) a += 2 * std::numbers::pi;
  return a;
}

/// A remaining turn within this of 0 or of pi (radians) is taken as exactly none or exactly half
/// a turn: far more than the rounding of an angle between coordinate differences, far less than
/// one step's turn.
constexpr double kAngleRounding = 1e-9;

Vec2 Perp(const Vec2& a) {
  return Vec2(-a.y(), a.x());
}

/// Never command a step longer than the remaining distance `d`.
Vec2 ArrivalRule(const Vec2& out, double d, double dt) {
  const double step = out.norm() * dt;
  return step > d ? Vec2(out * (d / step)) : out;
}

/// ALG1's vector for a robot at distance `d` from its goal (direction `to_goal`), partner at `dq`.
Vec2 Alg1Vector(const Vec2& to_goal, double d, double dq, double s, double v) {
  if (d == 0.0) return Vec2::Zero();
  const double speed = d >= dq ? v : v * std::pow(d / dq, s);
  return to_goal * (speed / d);
}

}  // namespace

class Alg3Controller {
 public:
  static constexpr const char* kName = "alg3";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription =
      "ALG3: the leader heads straight for its goal and the ladder turns as fast as Theorem 1's "
      "budget requires; rotation about the midpoint where the budget is short";
  static constexpr ParamSpec kParams[] = {
      DoubleParam("lead", 1.0, 1.0, 1e6,
                  "rotation schedule: multiple of the uniform (just-in-time) rate, capped at the "
                  "capacity (1: just in time; large: at full rate)"),
      DoubleParam("capacity", 1.0, 1e-3, 1.0,
                  "fraction kappa of Theorem 1's rotation capacity 2/l (log-tan units per unit "
                  "distance of the leader) that is used and tested"),
      DoubleParam("along", 0.9, 0.0, 1.0,
                  "midpoint law: translation speed along the ladder as a fraction of v, times "
                  "the cosine between the ladder and the midpoint's way to its goal"),
      BoolParam("midpoint", true,
                "where Theorem 1's test fails: true = midpoint law, false = ALG2 (s, c)"),
      DoubleParam("s", 3.0, 0.0, 100.0, "ALG2 fallback: exponent of ALG1's slow-down (d_R/d_Q)^s"),
      DoubleParam("c", 0.5, 0.0, 100.0,
                  "ALG2 fallback: rotation gain, speed units per radian of remaining rotation")};

  explicit Alg3Controller(const ParamValues& params)
      : lead_(params.Double("lead")),
        capacity_(params.Double("capacity")),
        along_(params.Double("along")),
        midpoint_(params.Bool("midpoint")),
        s_(params.Double("s")),
        c_(params.Double("c")) {}

  // Two robots of any speeds (docs/capabilities.md): the pair moves as two robots of the slower
  // one's speed, so that at equal speeds the law is the paper pair's, bit for bit. Among
  // obstacles too: the law ignores them, so that its collisions are measured (docs/obstacles.md).
  static constexpr uint32_t kSceneSupport = LADDER_SCENE_UNEQUAL_ROBOTS | LADDER_SCENE_OBSTACLES;

  Vec2 Compute(const SceneObservation& s) const {
    const size_t self = s.self(), other = 1 - self;
    return Compute(
        Observation{s.position(self), s.position(other), s.goal(self), s.goal(other), s.spring(),
                    s.force(), s.scene().reference_length(), s.robot(self).radius,
                    std::min(s.robot(self).max_speed, s.robot(other).max_speed), s.scene().dt()});
  }

  Vec2 Compute(const Observation& o) const {
    const Vec2 to_self = o.self_goal - o.self_position;
    const Vec2 to_other = o.other_goal - o.other_position;
    const double d_self = to_self.norm(), d_other = to_other.norm();
    if (d_self == 0.0) return Vec2::Zero();
    Vec2 out;
    if (!TheoremOneLaw(o, d_self, d_other, &out) &&
        !(midpoint_ && MidpointLaw(o, to_self, to_other, &out))) {
      out = Alg2Law(o, to_self, to_other, d_self, d_other);
    }
    return ArrivalRule(out, d_self, o.dt);
  }

 private:
  // The leader (the robot farther from its goal) heads for its goal at v; the follower adds the
  // rotation about the leader that keeps Theorem 1's condition satisfiable. Returns false when
  // the condition fails for the current state (or the frame is undefined).
  bool TheoremOneLaw(const Observation& o, double d_self, double d_other, Vec2* out) const {
    const double v = o.max_speed, ell = o.ladder_length;
    // Ties go to the lexicographically smaller position, so both robots name the same leader.
    const bool self_leads =
        d_self > d_other || (d_self == d_other && (o.self_position.x() < o.other_position.x() ||
                                                   (o.self_position.x() == o.other_position.x() &&
                                                    o.self_position.y() < o.other_position.y())));
    const Vec2& lead_p = self_leads ? o.self_position : o.other_position;
    const Vec2& lead_g = self_leads ? o.self_goal : o.other_goal;
    const Vec2& foll_p = self_leads ? o.other_position : o.self_position;
    const Vec2& foll_g = self_leads ? o.other_goal : o.self_goal;
    const Vec2 to_lead = lead_g - lead_p;
    const double D = to_lead.norm();
    const Vec2 e = foll_p - lead_p, e_goal = foll_g - lead_g;
    const double length = e.norm();
    if (D == 0.0 || length == 0.0) return false;
    const Vec2 h = to_lead / D;
    const double theta = AngleFromTo(h, e), beta = AngleFromTo(h, e_goal);
    // A turn of rounding size is none: its sign is noise, and a wrong sign would fail the test
    // below and leave a pure translation to the midpoint law, which cannot move the ladder
    // across itself.
    double delta = Wrap(beta - theta);
    if (std::abs(delta) <= kAngleRounding) delta = 0.0;
    // The leader's arrival rule shortens its last step to D; the follower's command is built
    // from that step, not from v, or it would swing the ladder about a leader that stays put.
    const double speed = std::min(v, D / o.dt);
    double omega = 0.0;  // the ladder's rotation rate about the leader, radians per time unit
    if (delta != 0.0) {
      // In the frame mirrored so that the ladder turns counterclockwise, from th to be.
      const double sign = delta > 0.0 ? 1.0 : -1.0;
      const double th = sign * theta, be = th + std::abs(delta);
      if (!(th > 0.0 && be < std::numbers::pi)) return false;
      const double need = std::log(std::tan(be / 2)) - std::log(std::tan(th / 2));
      const double per_distance = capacity_ * 2.0 / ell;
      if (need > per_distance * D) return false;
      omega = sign * std::min(speed * std::sin(th) * std::min(per_distance, lead_ * need / D),
                              std::abs(delta) / o.dt);
    }
    const Vec2 lead_v = speed * h;
    *out = self_leads ? lead_v : Vec2(lead_v + ell * omega * Perp(e / length));
    return true;
  }

  // Theorem 2's shape: the midpoint moves along the ladder, towards its goal's side, and the
  // ladder turns about the midpoint with the speed left; both robots move at v. The sliding speed
  // grows with the midpoint's way |m| measured against the turn still to do, so a ladder that
  // turns nearly in place turns at full rate (the optimal motion's rate) instead of sliding to
  // and fro, and a way of rounding size (an in-place turn far from the origin) counts as none.
  bool MidpointLaw(const Observation& o, const Vec2& to_self, const Vec2& to_other,
                   Vec2* out) const {
    const double v = o.max_speed;
    const Vec2 ladder = o.self_position - o.other_position;
    const double n = ladder.norm();
    const Vec2 mid_to_goal = 0.5 * (to_self + to_other);
    const double m = mid_to_goal.norm();
    if (n == 0.0) return false;
    const Vec2 axis = ladder / n;
    double delta = AngleFromTo(ladder, o.self_goal - o.other_goal);
    if (std::numbers::pi - std::abs(delta) <= kAngleRounding) {
      // Half a turn either way: rounding would pick the sense, differently in a rotated or
      // shifted frame. Pick it from the instance instead: cross * dot is unchanged when self and
      // other swap, and flips with a mirror image. Clockwise when it is positive measured fewer
      // steps over random end swaps than the other choice.
      const double side = Cross(ladder, mid_to_goal) * ladder.dot(mid_to_goal);
      if (side != 0.0) delta = side > 0.0 ? -std::numbers::pi : std::numbers::pi;
    }
    // The midpoint's way against half the arc each end still has to turn through (a quarter of
    // |delta| n): u = along v cos(ladder, m) |m| / hypot(|m|, |delta| n / 4). Weighing the whole
    // arc measured worse on the paper's grid (docs/alg3.md).
    const double turn = std::abs(delta) * n / 4;
    const double reach = std::hypot(m, turn);
    const double u = reach == 0.0 ? 0.0 : along_ * v * axis.dot(mid_to_goal) / reach;
    const double w = std::min(std::sqrt(std::max(0.0, v * v - u * u)),  // perpendicular speed
                              std::abs(delta) * n / (2 * o.dt));        // no overshoot
    *out = u * axis + (delta >= 0.0 ? w : -w) * Perp(axis);
    return true;
  }

  // ALG2 (paper section 3) with this plugin's s and c.
  Vec2 Alg2Law(const Observation& o, const Vec2& to_self, const Vec2& to_other, double d_self,
               double d_other) const {
    const double v = o.max_speed;
    const Vec2 v_self = Alg1Vector(to_self, d_self, d_other, s_, v);
    const Vec2 v_other = Alg1Vector(to_other, d_other, d_self, s_, v);
    const Vec2 ladder = o.self_position - o.other_position;
    const double n = ladder.norm();
    const Vec2 r_self =
        n > 0.0 ? Vec2(c_ * AngleFromTo(ladder, o.self_goal - o.other_goal) * Perp(ladder / n))
                : Vec2(Vec2::Zero());
    const double a = std::max((v_self + r_self).norm(), (v_other - r_self).norm());
    return a == 0.0 ? Vec2(Vec2::Zero()) : Vec2((v_self + r_self) * (v / a));
  }

  double lead_;
  double capacity_;
  double along_;
  bool midpoint_;
  double s_;
  double c_;
};

}  // namespace ladder::alg3

LADDER_EXPORT_CONTROLLER(ladder::alg3::Alg3Controller)
