#include "carry_planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateSampler.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>

namespace ladder::ompl_planner {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

constexpr double kPi = std::numbers::pi;
// The largest turn of one piece of a timed motion (Motion): the rate bound's slack is below half
// of it, relatively.
constexpr double kPieceTurn = 1e-4;

// The short way from angle a to b, in (-pi, pi].
double Turn(double a, double b) {
  double d = std::remainder(b - a, 2.0 * kPi);
  if (d <= -kPi) d += 2.0 * kPi;
  return d;
}

Pose Between(const Pose& a, const Pose& b, double u) {
  return Pose{a.position + u * (b.position - a.position), a.theta + u * Turn(a.theta, b.theta)};
}

// The body about its centroid, so that the poses RRT* samples turn the payload about its middle.
struct Frame {
  Vec2 centroid = Vec2::Zero();
  std::vector<Vec2> body;  // q_i - centroid
  double reach = 0.0;      // max |q_i - centroid|: no point of the payload is farther

  explicit Frame(const std::vector<Vec2>& q) {
    for (const Vec2& p : q) centroid += p;
    centroid /= static_cast<double>(q.size());
    for (const Vec2& p : q) {
      body.emplace_back(p - centroid);
      reach = std::max(reach, body.back().norm());
    }
  }
  // A pose of the centred body as a pose of the given one, and back.
  Pose ToProblem(const Pose& centred) const {
    return Pose{centred.position - Rotate(centred.theta, centroid), centred.theta};
  }
  Pose ToCentred(const Pose& pose) const {
    return Pose{pose.position + Rotate(pose.theta, centroid), pose.theta};
  }
  static Vec2 Rotate(double theta, const Vec2& v) {
    const double c = std::cos(theta), s = std::sin(theta);
    return Vec2(c * v.x() - s * v.y(), s * v.x() + c * v.y());
  }
};

// The geometry and the speeds the OMPL classes below share, for one plan.
struct Carry {
  const Problem* problem;
  Frame frame;
  double min_speed;
  double resolution;  // world units

  Pose PoseOf(const ob::State* s) const {
    const auto* se2 = s->as<ob::SE2StateSpace::StateType>();
    return Pose{Vec2(se2->getX(), se2->getY()), se2->getYaw()};
  }
  bool Free(const Pose& centred) const { return problem->is_free(frame.ToProblem(centred)); }
  double Clearance(const Pose& centred) const {
    return problem->clearance(frame.ToProblem(centred));
  }
  // max_i |P_i(b) - P_i(a)| / v_i, with P_i(b) - P_i(a) = dx + (R(b) - R(a)) q_i: one cosine
  // and sine per pose, whatever the robots.
  double Chord(const Pose& a, const Pose& b) const {
    const double ca = std::cos(a.theta), sa = std::sin(a.theta);
    const double cb = std::cos(b.theta), sb = std::sin(b.theta);
    const double dc = cb - ca, ds = sb - sa;
    const Vec2 dx = b.position - a.position;
    double worst = 0.0;
    for (size_t i = 0; i < frame.body.size(); ++i) {
      const Vec2& q = frame.body[i];
      const Vec2 d = dx + Vec2(dc * q.x() - ds * q.y(), ds * q.x() + dc * q.y());
      worst = std::max(worst, d.norm() / problem->speed[i]);
    }
    return worst;
  }
  // max_i |dP_i/du| / v_i on the straight step (dx, dtheta) where the payload's angle has cosine c
  // and sine s.
  double Rate(const Vec2& dx, double dtheta, double c, double s) const {
    double worst = 0.0;
    for (size_t i = 0; i < frame.body.size(); ++i) {
      const Vec2& q = frame.body[i];
      const Vec2 v = dx + dtheta * Vec2(-s * q.x() - c * q.y(), c * q.x() - s * q.y());
      worst = std::max(worst, v.norm() / problem->speed[i]);
    }
    return worst;
  }
  // RRT*'s cost of a step: the midpoint rule for the integral of max_i |dP_i/du| / v_i, with a
  // point per 0.25 rad of turn, the angles' cosines and sines by rotation from the first.
  double StepCost(const Pose& a, const Pose& b) const {
    const Vec2 dx = b.position - a.position;
    const double dtheta = Turn(a.theta, b.theta);
    const int points = 1 + static_cast<int>(std::abs(dtheta) / 0.25);
    const double h = dtheta / points;
    double c = std::cos(a.theta + 0.5 * h), s = std::sin(a.theta + 0.5 * h);
    const double ch = std::cos(h), sh = std::sin(h);
    double sum = 0.0;
    for (int k = 0; k < points; ++k) {
      sum += Rate(dx, dtheta, c, s);
      const double next_c = c * ch - s * sh;
      s = s * ch + c * sh;
      c = next_c;
    }
    return sum / points;
  }
  // Whether every state on the step from a (free) to b is free: conservative advancement, each
  // step as long as the clearance allows (no point of the payload or robot moves farther than
  // `reach` per unit of turn plus the translation), at least `resolution`. Writes the last free
  // fraction of the step.
  bool StepFree(const Pose& a, const Pose& b, double* last_free) const {
    const Vec2 dx = b.position - a.position;
    const double dtheta = Turn(a.theta, b.theta);
    const double sweep = dx.norm() + std::abs(dtheta) * frame.reach;  // displacement bound, u 0..1
    if (sweep == 0.0) {
      *last_free = 1.0;
      return Free(b);
    }
    double u = 0.0;
    for (;;) {
      const Pose at = Between(a, b, u);
      if (!Free(at)) return false;
      *last_free = u;
      if (u >= 1.0) return true;
      const double step = std::max(Clearance(at), resolution) / sweep;
      u = std::min(1.0, u + step);
    }
  }
};

// SE(2) whose distance is the time no motion between two poses can beat (Carry::Chord): a metric
// (the largest of the attachment points' distances, each a pseudo-metric, two points make it
// separate poses), in the planner's own unit, the cost's.
class CarrySpace : public ob::SE2StateSpace {
 public:
  explicit CarrySpace(const Carry* carry) : carry_(carry) {}
  double distance(const ob::State* a, const ob::State* b) const override {
    return carry_->Chord(carry_->PoseOf(a), carry_->PoseOf(b));
  }

 private:
  const Carry* carry_;
};

// Uniform draws from the plan's own generator: std::mt19937_64's sequence is the same on every
// platform, and the mapping to doubles is ours (std's distributions are not portable).
class SeededSampler : public ob::StateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, const Carry* carry, uint64_t seed)
      : ob::StateSampler(space), carry_(carry), engine_(seed) {}
  void sampleUniform(ob::State* state) override {
    const Problem& p = *carry_->problem;
    Set(state, Vec2(Uniform(p.box_min.x(), p.box_max.x()), Uniform(p.box_min.y(), p.box_max.y())),
        Uniform(-kPi, kPi));
  }
  void sampleUniformNear(ob::State* state, const ob::State* near, double distance) override {
    // `distance` is in time: the slowest robot moves at most min_speed * distance.
    const Pose n = carry_->PoseOf(near);
    const double d = distance * carry_->min_speed;
    const double turn = carry_->frame.reach > 0.0 ? d / carry_->frame.reach : kPi;
    Set(state, n.position + Vec2(Uniform(-d, d), Uniform(-d, d)),
        n.theta + Uniform(-std::min(turn, kPi), std::min(turn, kPi)));
  }
  void sampleGaussian(ob::State* state, const ob::State* mean, double std_dev) override {
    sampleUniformNear(state, mean, 2.0 * std_dev);
  }

 private:
  double Unit() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Unit(); }
  void Set(ob::State* state, const Vec2& p, double theta) const {
    auto* se2 = state->as<ob::SE2StateSpace::StateType>();
    se2->setXY(p.x(), p.y());
    se2->setYaw(std::remainder(theta, 2.0 * kPi));
    space_->enforceBounds(state);
  }
  const Carry* carry_;
  std::mt19937_64 engine_;
};

class AdvancingValidator : public ob::MotionValidator {
 public:
  AdvancingValidator(const ob::SpaceInformationPtr& si, const Carry* carry)
      : ob::MotionValidator(si), carry_(carry) {}
  bool checkMotion(const ob::State* a, const ob::State* b) const override {
    double last = 0.0;
    return Count(carry_->StepFree(carry_->PoseOf(a), carry_->PoseOf(b), &last));
  }
  bool checkMotion(const ob::State* a, const ob::State* b,
                   std::pair<ob::State*, double>& last_valid) const override {
    double last = 0.0;
    const bool free = carry_->StepFree(carry_->PoseOf(a), carry_->PoseOf(b), &last);
    last_valid.second = last;
    if (last_valid.first != nullptr)
      si_->getStateSpace()->interpolate(a, b, last, last_valid.first);
    return Count(free);
  }

 private:
  bool Count(bool free) const {
    if (free) {
      ++valid_;
    } else {
      ++invalid_;
    }
    return free;
  }
  const Carry* carry_;
};

class CarryTimeObjective : public ob::OptimizationObjective {
 public:
  CarryTimeObjective(const ob::SpaceInformationPtr& si, const Carry* carry)
      : ob::OptimizationObjective(si), carry_(carry) {
    description_ = "time to carry the payload";
    setCostToGoHeuristic(&ob::goalRegionCostToGo);
  }
  ob::Cost stateCost(const ob::State* /*s*/) const override { return identityCost(); }
  ob::Cost motionCost(const ob::State* a, const ob::State* b) const override {
    return ob::Cost(carry_->StepCost(carry_->PoseOf(a), carry_->PoseOf(b)));
  }
  ob::Cost motionCostHeuristic(const ob::State* a, const ob::State* b) const override {
    return ob::Cost(carry_->Chord(carry_->PoseOf(a), carry_->PoseOf(b)));
  }

 private:
  const Carry* carry_;
};

// RRT* drawing its own random choices (the goal bias) from the plan's seed.
class SeededRRTstar : public og::RRTstar {
 public:
  SeededRRTstar(const ob::SpaceInformationPtr& si, uint64_t seed) : og::RRTstar(si) {
    rng_.setLocalSeed(static_cast<std::uint_fast32_t>(seed ^ (seed >> 32U)));
  }
};

double PathTime(const Carry& carry, const std::vector<Pose>& centred) {
  double total = 0.0;
  for (size_t k = 1; k < centred.size(); ++k) total += carry.StepCost(centred[k - 1], centred[k]);
  return total;
}

// Greedy and deterministic: from each pose, the farthest later pose it reaches by one free step
// that is quicker than the poses between.
std::vector<Pose> Shortcut(const Carry& carry, std::vector<Pose> path) {
  std::vector<Pose> out = {path.front()};
  size_t i = 0;
  while (i + 1 < path.size()) {
    size_t next = i + 1;
    for (size_t j = path.size() - 1; j > i + 1; --j) {
      double last = 0.0;
      std::vector<Pose> between(path.begin() + static_cast<ptrdiff_t>(i),
                                path.begin() + static_cast<ptrdiff_t>(j) + 1);
      if (carry.StepCost(path[i], path[j]) < PathTime(carry, between) &&
          carry.StepFree(path[i], path[j], &last)) {
        next = j;
        break;
      }
    }
    out.push_back(path[next]);
    i = next;
  }
  return out;
}

// A place on a path: in step k (from path[k] to path[k + 1]) at fraction u.
struct PathPlace {
  size_t step;
  double u;
};

// Partial shortcuts (a place inside one step to a place inside a later one, both drawn by
// their share of the path's time), each kept when its direct step is free and quicker than the
// path between by more than 1e-12 relatively: the path tightens round the obstacles it passes,
// in its own homotopy class. Deterministic for a seed; `rounds` draws.
std::vector<Pose> Tighten(const Carry& carry, std::vector<Pose> path, int64_t rounds, uint64_t seed,
                          const std::function<bool()>& out_of_time) {
  std::mt19937_64 engine(seed ^ 0xD1B54A32D192ED03ULL);
  const auto unit = [&engine] { return static_cast<double>(engine() >> 11) * 0x1.0p-53; };
  std::vector<double> cost;  // cost[k]: step k's
  const auto recost = [&] {
    cost.resize(path.size() - 1);
    for (size_t k = 0; k + 1 < path.size(); ++k) cost[k] = carry.StepCost(path[k], path[k + 1]);
  };
  // The place at time share t of the path.
  const auto at = [&](double t) {
    double total = 0.0;
    for (double c : cost) total += c;
    double left = t * total;
    for (size_t k = 0; k < cost.size(); ++k) {
      if (left <= cost[k] || k + 1 == cost.size()) {
        return PathPlace{k, cost[k] > 0.0 ? std::clamp(left / cost[k], 0.0, 1.0) : 0.0};
      }
      left -= cost[k];
    }
    return PathPlace{0, 0.0};
  };
  recost();
  for (int64_t r = 0; r < rounds && path.size() >= 2; ++r) {
    if (r % 256 == 0 && out_of_time()) break;
    double t1 = unit(), t2 = unit();
    if (t1 > t2) std::swap(t1, t2);
    const PathPlace a = at(t1), b = at(t2);
    if (a.step == b.step) continue;
    const Pose pa = Between(path[a.step], path[a.step + 1], a.u);
    const Pose pb = Between(path[b.step], path[b.step + 1], b.u);
    // The path's time from pa to pb: the rest of step a, the steps between, the start of step b.
    double between = carry.StepCost(pa, path[a.step + 1]) + carry.StepCost(path[b.step], pb);
    for (size_t k = a.step + 1; k < b.step; ++k) between += cost[k];
    const double direct = carry.StepCost(pa, pb);
    double last = 0.0;
    if (!(direct < between * (1.0 - 1e-12)) || !carry.StepFree(pa, pb, &last)) continue;
    std::vector<Pose> next(path.begin(), path.begin() + static_cast<ptrdiff_t>(a.step) + 1);
    next.push_back(pa);
    next.push_back(pb);
    next.insert(next.end(), path.begin() + static_cast<ptrdiff_t>(b.step) + 1, path.end());
    path = std::move(next);
    recost();
  }
  // Places drawn at a pose's own place repeat it: drop steps of no length.
  std::vector<Pose> out = {path.front()};
  for (size_t k = 1; k < path.size(); ++k) {
    const Pose& p = path[k];
    if (k + 1 == path.size() || p.position != out.back().position || p.theta != out.back().theta) {
      out.push_back(p);
    }
  }
  return out;
}

std::vector<Pose> Unwrapped(std::vector<Pose> path) {
  for (size_t k = 1; k < path.size(); ++k) {
    path[k].theta = path[k - 1].theta + Turn(path[k - 1].theta, path[k].theta);
  }
  return path;
}

void Quiet() {
  static std::once_flag once;
  std::call_once(once, [] { ompl::msg::setLogLevel(ompl::msg::LOG_NONE); });
}

std::string Seconds(double s) {
  std::ostringstream out;
  out.precision(3);
  out << s << " s";
  return out.str();
}

}  // namespace

const char* StatusName(Status status) {
  switch (status) {
    case Status::kSolved:
      return "solved";
    case Status::kApproximate:
      return "approximate";
    case Status::kNone:
      return "none within budget";
  }
  return "none within budget";
}

double ChordTime(const std::vector<Vec2>& body, const std::vector<double>& speed, const Pose& a,
                 const Pose& b) {
  double worst = 0.0;
  for (size_t i = 0; i < body.size(); ++i) {
    worst = std::max(worst, (Place(b, body[i]) - Place(a, body[i])).norm() / speed[i]);
  }
  return worst;
}

Motion::Motion(std::vector<Vec2> body, std::vector<double> speed, const std::vector<Pose>& path) {
  if (path.empty()) return;
  poses_.push_back(path.front());
  times_.push_back(0.0);
  for (size_t k = 1; k < path.size(); ++k) {
    const Pose& a = path[k - 1];
    const Pose& b = path[k];
    const Vec2 dx = b.position - a.position;
    const double dtheta = Turn(a.theta, b.theta);
    const auto pieces =
        static_cast<int64_t>(std::max(1.0, std::ceil(std::abs(dtheta) / kPieceTurn)));
    const Vec2 step = dx / static_cast<double>(pieces);
    const double turn = dtheta / static_cast<double>(pieces);
    for (int64_t j = 0; j < pieces; ++j) {
      const double mid = a.theta + (static_cast<double>(j) + 0.5) * turn;
      const double c = std::cos(mid), s = std::sin(mid);
      // On the piece, |dP_i/du| is at most its value at the middle plus |turn|^2 |q_i| / 2
      // (|R(x) - R(y)| <= |x - y|), so at this rate no robot exceeds its speed.
      double duration = 0.0;
      for (size_t i = 0; i < body.size(); ++i) {
        const Vec2& q = body[i];
        const Vec2 v = step + turn * Vec2(-s * q.x() - c * q.y(), c * q.x() - s * q.y());
        duration = std::max(duration, (v.norm() + 0.5 * turn * turn * q.norm()) / speed[i]);
      }
      const Pose end{a.position + static_cast<double>(j + 1) * step,
                     a.theta + static_cast<double>(j + 1) * turn};
      poses_.push_back(end);
      times_.push_back(times_.back() + duration);
    }
  }
}

Pose Motion::At(double t) const {
  if (times_.empty()) return Pose{};
  if (t <= 0.0) return poses_.front();
  if (t >= times_.back()) return poses_.back();
  const auto upper = std::upper_bound(times_.begin(), times_.end(), t);
  const auto k = static_cast<size_t>(upper - times_.begin());  // times_[k - 1] <= t < times_[k]
  const double span = times_[k] - times_[k - 1];
  const double u = span > 0.0 ? (t - times_[k - 1]) / span : 1.0;
  const Pose& a = poses_[k - 1];
  const Pose& b = poses_[k];
  return Pose{a.position + u * (b.position - a.position), a.theta + u * (b.theta - a.theta)};
}

Result Plan(const Problem& problem, const Options& options) {
  const size_t n = problem.body.size();
  if (n < 2 || problem.speed.size() != n) {
    throw std::invalid_argument("a payload needs at least two attachment points, one speed each");
  }
  for (double v : problem.speed) {
    if (!(v > 0.0) || !std::isfinite(v)) throw std::invalid_argument("a speed is not positive");
  }
  if (!(problem.box_min.x() < problem.box_max.x() && problem.box_min.y() < problem.box_max.y())) {
    throw std::invalid_argument("the sampling box is empty");
  }
  if (!problem.is_free(problem.start)) throw std::invalid_argument("the start is in collision");
  if (!problem.is_free(problem.goal)) throw std::invalid_argument("the goal is in collision");
  Quiet();
  const auto started = std::chrono::steady_clock::now();
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  };

  double diameter = 0.0;
  for (const Vec2& a : problem.body) {
    for (const Vec2& b : problem.body) diameter = std::max(diameter, (a - b).norm());
  }
  Carry carry{&problem, Frame(problem.body),
              *std::min_element(problem.speed.begin(), problem.speed.end()),
              options.resolution * diameter};
  const Pose start = carry.frame.ToCentred(problem.start);
  const Pose goal = carry.frame.ToCentred(problem.goal);

  auto space = std::make_shared<CarrySpace>(&carry);
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, std::min({problem.box_min.x(), start.position.x(), goal.position.x()}));
  bounds.setLow(1, std::min({problem.box_min.y(), start.position.y(), goal.position.y()}));
  bounds.setHigh(0, std::max({problem.box_max.x(), start.position.x(), goal.position.x()}));
  bounds.setHigh(1, std::max({problem.box_max.y(), start.position.y(), goal.position.y()}));
  space->setBounds(bounds);
  auto draws = std::make_shared<uint64_t>(0);
  space->setStateSamplerAllocator([&carry, seed = options.seed, draws](const ob::StateSpace* s) {
    // Each sampler its own stream, in the order they are made: the same for the same seed.
    return std::make_shared<SeededSampler>(s, &carry, seed + 0x9E3779B97F4A7C15ULL * (*draws)++);
  });
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker([&carry](const ob::State* s) { return carry.Free(carry.PoseOf(s)); });
  si->setMotionValidator(std::make_shared<AdvancingValidator>(si, &carry));
  si->setup();

  ob::ScopedState<ob::SE2StateSpace> from(space), to(space);
  from->setXY(start.position.x(), start.position.y());
  from->setYaw(std::remainder(start.theta, 2.0 * kPi));
  to->setXY(goal.position.x(), goal.position.y());
  to->setYaw(std::remainder(goal.theta, 2.0 * kPi));
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  const double exact = 1e-9 * diameter / carry.min_speed;
  pdef->setStartAndGoalStates(from, to, exact);
  pdef->setOptimizationObjective(std::make_shared<CarryTimeObjective>(si, &carry));

  auto planner = std::make_shared<SeededRRTstar>(si, options.seed);
  planner->setRange(options.range * diameter / carry.min_speed);
  planner->setGoalBias(options.goal_bias);
  planner->setKNearest(true);
  planner->setDelayCC(true);
  planner->setProblemDefinition(pdef);
  planner->setup();
  Result result;
  const ob::PlannerTerminationCondition stop([&] {
    if (static_cast<int64_t>(planner->numIterations()) >= options.max_iterations) return true;
    if (elapsed() > options.max_seconds) {
      result.stopped_by_clock = true;
      return true;
    }
    return false;
  });
  const ob::PlannerStatus status = planner->solve(stop);
  result.iterations = planner->numIterations();

  std::vector<Pose> centred;
  bool tightening_cut = false;  // max_seconds ran out while tightening
  if (status == ob::PlannerStatus::EXACT_SOLUTION ||
      status == ob::PlannerStatus::APPROXIMATE_SOLUTION) {
    const auto& path = static_cast<const og::PathGeometric&>(*pdef->getSolutionPath());
    for (size_t k = 0; k < path.getStateCount(); ++k)
      centred.push_back(carry.PoseOf(path.getState(k)));
  }
  std::ostringstream why;
  why << "RRT* (seed " << options.seed << ") ran " << result.iterations << " iterations in ";
  if (status == ob::PlannerStatus::EXACT_SOLUTION && pdef->hasExactSolution() &&
      centred.size() >= 2) {
    result.status = Status::kSolved;
    result.planner_time = PathTime(carry, centred);
    // The last pose is the goal as given (RRT* reaches it within `exact`).
    centred.back() = goal;
    if (options.shortcut) centred = Shortcut(carry, centred);
    result.shortcut_time = PathTime(carry, centred);
    if (options.tighten > 0) {
      centred = Tighten(carry, centred, options.tighten, options.seed, [&] {
        if (elapsed() <= options.max_seconds) return false;
        result.stopped_by_clock = tightening_cut = true;
        return true;
      });
      if (options.shortcut) centred = Shortcut(carry, centred);
    }
    centred = Unwrapped(centred);
    for (const Pose& p : centred) result.path.push_back(carry.frame.ToProblem(p));
    result.time = Motion(carry.frame.body, problem.speed, centred).duration();
  } else if (!centred.empty()) {
    result.status = Status::kApproximate;
    result.goal_gap = pdef->getSolutionDifference();
    for (const Pose& p : Unwrapped(centred)) result.path.push_back(carry.frame.ToProblem(p));
  }
  result.seconds = elapsed();
  why << Seconds(result.seconds);
  if (tightening_cut) {
    why << ", tightening stopped by max_seconds = " << options.max_seconds << " before its "
        << options.tighten << " draws (not reproducible)";
  } else if (result.stopped_by_clock) {
    why << ", stopped by max_seconds = " << options.max_seconds
        << " before max_iterations = " << options.max_iterations << " (not reproducible)";
  }
  switch (result.status) {
    case Status::kSolved:
      why << "; the path of " << result.path.size() << " poses takes " << result.time
          << " (RRT*'s own path " << result.planner_time << ", after the shortcut "
          << result.shortcut_time << ")";
      break;
    case Status::kApproximate:
      why << "; no path reached the goal: the closest state is " << result.goal_gap
          << " from it in time";
      break;
    case Status::kNone:
      why << "; no path";
      break;
  }
  result.message = why.str();
  return result;
}

}  // namespace ladder::ompl_planner
