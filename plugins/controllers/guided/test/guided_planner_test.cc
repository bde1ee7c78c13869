// The guided controller's planner and its class, linked directly, against a geometry written here:
// discs and a segment or convex polygon among rectangles in a box, as the host's pose query
// answers for a scene (docs/scenes.md, "Collisions"; contact counts as collision here).
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <string>
#include <tuple>
#include <vector>

#include "guided_controller.h"
#include "guided_planner.h"

namespace ladder::guided {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = std::numbers::pi;

double Cross(const Vec2& a, const Vec2& b) {
  return a.x() * b.y() - a.y() * b.x();
}

double PointSegment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 == 0.0 ? 0.0 : std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
  return (a + t * ab - p).norm();
}

bool SegmentsCross(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double d1 = Cross(b - a, c - a), d2 = Cross(b - a, d - a);
  const double d3 = Cross(d - c, a - c), d4 = Cross(d - c, b - c);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0)) && d1 != 0 && d2 != 0 && d3 != 0 &&
         d4 != 0;
}

double SegmentSegment(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  if (SegmentsCross(a, b, c, d)) return 0.0;
  return std::min(
      {PointSegment(a, c, d), PointSegment(b, c, d), PointSegment(c, a, b), PointSegment(d, a, b)});
}

// Inside a convex polygon (either sense), strictly.
bool InsideConvex(const Vec2& p, const std::vector<Vec2>& poly) {
  if (poly.size() < 3) return false;
  bool pos = false, neg = false;
  for (size_t k = 0; k < poly.size(); ++k) {
    const double c = Cross(poly[(k + 1) % poly.size()] - poly[k], p - poly[k]);
    if (c >= 0) pos = true;
    if (c <= 0) neg = true;
  }
  return !(pos && neg);
}

// Distance between two convex polygons (or segments: 2 points), 0 when they overlap.
double PolygonPolygon(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  for (const Vec2& p : a) {
    if (InsideConvex(p, b)) return 0.0;
  }
  for (const Vec2& p : b) {
    if (InsideConvex(p, a)) return 0.0;
  }
  double d = kInf;
  const size_t na = a.size() == 2 ? 1 : a.size(), nb = b.size() == 2 ? 1 : b.size();
  for (size_t i = 0; i < na; ++i) {
    for (size_t j = 0; j < nb; ++j) {
      d = std::min(d, SegmentSegment(a[i], a[(i + 1) % a.size()], b[j], b[(j + 1) % b.size()]));
    }
  }
  return d;
}

double PointPolygon(const Vec2& p, const std::vector<Vec2>& poly) {
  if (InsideConvex(p, poly)) return 0.0;
  double d = kInf;
  for (size_t k = 0; k < poly.size(); ++k) {
    d = std::min(d, PointSegment(p, poly[k], poly[(k + 1) % poly.size()]));
  }
  return d;
}

std::vector<Vec2> Rect(double x0, double y0, double x1, double y1) {
  return {Vec2(x0, y0), Vec2(x1, y0), Vec2(x1, y1), Vec2(x0, y1)};
}

// A scene: the carrier, convex obstacles and optional bounds.
struct FakeScene {
  Carrier carrier;
  std::vector<std::vector<Vec2>> obstacles;
  bool has_bounds = false;
  Box bounds;
  Pose start, goal;
  mutable long long queries = 0;

  double Clearance(const Pose& pose) const {
    ++queries;
    std::vector<Vec2> points;
    for (const Vec2& q : carrier.attachment) points.push_back(Place(pose, q));
    double d = kInf;
    for (size_t i = 0; i < points.size(); ++i) {
      const double r = carrier.radius[i];
      for (const auto& o : obstacles) d = std::min(d, PointPolygon(points[i], o) - r);
      if (has_bounds) {
        const Vec2 lo = points[i] - bounds.min, hi = bounds.max - points[i];
        d = std::min({d, lo.x() - r, lo.y() - r, hi.x() - r, hi.y() - r});
      }
    }
    for (const auto& o : obstacles) d = std::min(d, PolygonPolygon(points, o));
    if (has_bounds) {
      for (const Vec2& p : points) {
        const Vec2 lo = p - bounds.min, hi = bounds.max - p;
        d = std::min({d, lo.x(), lo.y(), hi.x(), hi.y()});
      }
    }
    return std::max(d, 0.0);
  }
  bool Collides(const Pose& pose) const { return Clearance(pose) <= 0.0; }
  PoseGeometry Geometry() const {
    return PoseGeometry{[this](const Pose& p) { return Collides(p); },
                        [this](const Pose& p) { return Clearance(p); }};
  }
};

Carrier Ladder(double length, double radius) {
  Carrier c;
  c.attachment = {Vec2(-length / 2, 0), Vec2(length / 2, 0)};
  c.max_speed = {1.0, 1.0};
  c.radius = {radius, radius};
  c.reference_length = length;
  return c;
}

// The right-angle corridor corner of widths 100/100: leg A along x in [-300, 100], y in [0, 100];
// leg B along y in [0, 400], x in [0, 100].
FakeScene Corner() {
  FakeScene s;
  s.carrier = Ladder(100, 5);
  s.obstacles = {Rect(-300, 100, 0, 400)};
  s.has_bounds = true;
  s.bounds = Box{Vec2(-300, 0), Vec2(100, 400)};
  s.start = Pose{Vec2(-200, 50), 0.0};
  s.goal = Pose{Vec2(50, 300), kPi / 2};
  return s;
}

// Three robots of different speeds carrying a triangle past a wall with a gap.
FakeScene TrianglePastAWall() {
  FakeScene s;
  s.carrier.attachment = {Vec2(0, 0), Vec2(100, 0), Vec2(50, 80)};
  s.carrier.max_speed = {1.0, 0.5, 1.0};
  s.carrier.radius = {8, 8, 8};
  s.carrier.reference_length = 100;
  s.obstacles = {Rect(180, -300, 220, 180), Rect(180, 360, 220, 500)};
  s.has_bounds = true;
  s.bounds = Box{Vec2(-100, -300), Vec2(500, 500)};
  s.start = Pose{Vec2(0, -200), 0.0};
  s.goal = Pose{Vec2(320, 300), kPi / 3};
  return s;
}

PlannerOptions Options(const FakeScene& s) {
  PlannerOptions o;
  o.grid_step = 0.1 * s.carrier.reference_length;
  o.angles = 64;
  o.margin = 0.1 * s.carrier.reference_length;
  o.max_nodes = 200000;
  return o;
}

Plan PlanOf(const FakeScene& s, const PlannerOptions& o) {
  return PlanPath(s.carrier, s.Geometry(), o, s.bounds, s.start, s.goal);
}

void ExpectSamePose(const Pose& a, const Pose& b, double tol) {
  EXPECT_NEAR((a.position - b.position).norm(), 0.0, tol);
  EXPECT_NEAR(WrapAngle(a.theta - b.theta), 0.0, 1e-12);
}

// Every pose of the path at steps where no point moves more than 0.1: free, and with clearance of
// at least half the margin (the edges' checked samples keep it all).
void ExpectFreeAlong(const FakeScene& s, const Plan& plan, double margin) {
  const Vec2 centroid = Centroid(s.carrier);
  double lowest = kInf;
  for (size_t w = 1; w < plan.waypoints.size(); ++w) {
    const CentredPose& a = plan.waypoints[w - 1];
    const CentredPose& b = plan.waypoints[w];
    const double move = (b.centre - a.centre).norm() + std::abs(b.theta - a.theta) * 100.0;
    const int k = std::max(1, static_cast<int>(std::ceil(move / 0.1)));
    for (int j = 0; j <= k; ++j) {
      const double t = static_cast<double>(j) / k;
      const CentredPose p{a.centre + t * (b.centre - a.centre), a.theta + t * (b.theta - a.theta)};
      const Pose host = ToHostPose(centroid, p);
      ASSERT_FALSE(s.Collides(host)) << "waypoint " << w << " t " << t;
      lowest = std::min(lowest, s.Clearance(host));
    }
  }
  EXPECT_GE(lowest, margin / 2);
}

TEST(GuidedPlanner, CornerPathStartsAtStartEndsAtGoalAndIsFreeAtFineSubsampling) {
  const FakeScene s = Corner();
  const PlannerOptions o = Options(s);
  const Plan plan = PlanOf(s, o);
  ASSERT_TRUE(plan.found) << plan.message;
  EXPECT_FALSE(plan.straight);
  ASSERT_GE(plan.waypoints.size(), 3u);
  EXPECT_LE(plan.waypoints.size(), plan.lattice_waypoints);
  EXPECT_GT(plan.expanded, 0);
  EXPECT_LE(plan.expanded, o.max_nodes);
  const Vec2 centroid = Centroid(s.carrier);
  ExpectSamePose(ToHostPose(centroid, plan.waypoints.front()), s.start, 1e-9);
  ExpectSamePose(ToHostPose(centroid, plan.waypoints.back()), s.goal, 1e-9);
  ExpectFreeAlong(s, plan, o.margin);
  // The straight motion is not free: it cuts the corner.
  EXPECT_TRUE(s.Collides(Pose{Vec2(-75, 175), kPi / 4}));
}

TEST(GuidedPlanner, CornerIsFoundOnOtherLattices) {
  const FakeScene s = Corner();
  for (const auto& [step, angles, margin] :
       {std::tuple{20.0, 32, 10.0}, std::tuple{5.0, 64, 5.0}, std::tuple{10.0, 128, 15.0}}) {
    PlannerOptions o = Options(s);
    o.grid_step = step;
    o.angles = angles;
    o.margin = margin;
    const Plan plan = PlanOf(s, o);
    ASSERT_TRUE(plan.found) << step << " " << angles << " " << margin << ": " << plan.message;
    ExpectFreeAlong(s, plan, margin);
  }
}

TEST(GuidedPlanner, TrianglePastAWallIsFree) {
  const FakeScene s = TrianglePastAWall();
  const PlannerOptions o = Options(s);
  const Plan plan = PlanOf(s, o);
  ASSERT_TRUE(plan.found) << plan.message;
  EXPECT_FALSE(plan.straight);
  const Vec2 centroid = Centroid(s.carrier);
  ExpectSamePose(ToHostPose(centroid, plan.waypoints.front()), s.start, 1e-9);
  ExpectSamePose(ToHostPose(centroid, plan.waypoints.back()), s.goal, 1e-9);
  ExpectFreeAlong(s, plan, o.margin);
}

// The same bits, not only equal values (-0.0 and 0.0 differ here).
bool SameBits(double a, double b) {
  return std::bit_cast<uint64_t>(a) == std::bit_cast<uint64_t>(b);
}

bool BitIdentical(const Plan& a, const Plan& b) {
  if (a.waypoints.size() != b.waypoints.size() || a.expanded != b.expanded) return false;
  for (size_t i = 0; i < a.waypoints.size(); ++i) {
    const CentredPose& p = a.waypoints[i];
    const CentredPose& q = b.waypoints[i];
    if (!SameBits(p.centre.x(), q.centre.x()) || !SameBits(p.centre.y(), q.centre.y()) ||
        !SameBits(p.theta, q.theta)) {
      return false;
    }
  }
  return true;
}

TEST(GuidedPlanner, SameInputsGiveTheSamePathBitForBit) {
  const FakeScene s = Corner();
  const Plan a = PlanOf(s, Options(s));
  const Plan b = PlanOf(s, Options(s));
  ASSERT_TRUE(a.found);
  EXPECT_TRUE(BitIdentical(a, b));
}

TEST(GuidedPlanner, EmptyPlaneGivesTheStraightSegmentOfPoses) {
  FakeScene s;
  s.carrier = Ladder(100, 5);
  s.start = Pose{Vec2(0, 0), 0.0};
  s.goal = Pose{Vec2(400, 300), 3.0};
  const Plan free_plan = PlanPath(s.carrier, s.Geometry(), Options(s),
                                  Box{Vec2(-200, -200), Vec2(600, 500)}, s.start, s.goal);
  ASSERT_TRUE(free_plan.found);
  EXPECT_TRUE(free_plan.straight);
  ASSERT_EQ(free_plan.waypoints.size(), 2u);
  const Plan straight = StraightPlan(s.carrier, s.start, s.goal);
  EXPECT_TRUE(BitIdentical(free_plan, straight));
  // The shorter turn: 3 rad counterclockwise.
  EXPECT_DOUBLE_EQ(straight.waypoints[1].theta - straight.waypoints[0].theta, 3.0);
  const Plan back = StraightPlan(s.carrier, s.start, Pose{Vec2(400, 300), 3.5});
  EXPECT_NEAR(back.waypoints[1].theta - back.waypoints[0].theta, 3.5 - 2 * kPi, 1e-12);
}

TEST(GuidedPlanner, WalledOffGoalFailsClearly) {
  FakeScene s = Corner();
  // A wall across leg B below the goal.
  s.obstacles.push_back(Rect(0, 180, 100, 200));
  const Plan plan = PlanOf(s, Options(s));
  EXPECT_FALSE(plan.found);
  EXPECT_TRUE(plan.waypoints.empty());
  EXPECT_NE(plan.message.find("cannot be reached"), std::string::npos) << plan.message;
  EXPECT_NE(plan.message.find("walled off"), std::string::npos) << plan.message;
}

TEST(GuidedPlanner, NodeCapFailsClearly) {
  const FakeScene s = Corner();
  PlannerOptions o = Options(s);
  o.max_nodes = 50;
  const Plan plan = PlanOf(s, o);
  EXPECT_FALSE(plan.found);
  EXPECT_GT(plan.expanded, 50);
  EXPECT_NE(plan.message.find("controller.max_nodes"), std::string::npos) << plan.message;
}

// ---- The controller class, given the scene as a host's view gives it and the fake geometry as
// its pose query.

struct FakeHost {
  explicit FakeHost(const FakeScene& s, bool pose_query = true)
      : scene(s), geometry(s.Geometry()), has_pose_query(pose_query) {
    facts.carrier = s.carrier;
    facts.start = s.start;
    facts.goal = s.goal;
    facts.free_plane = s.obstacles.empty() && !s.has_bounds;
    facts.box = s.bounds;
    facts.dt = 1.0;
  }

  // Robot `self`'s command with the robots at `positions` (the payload their rigid fit), as
  // GuidedController::Compute makes it from a host's observation.
  Vec2 Compute(GuidedController& controller, size_t self, const std::vector<Vec2>& positions) {
    if (!controller.planned()) controller.Prepare(facts, has_pose_query ? &geometry : nullptr);
    const Pose payload = RigidFit(
        positions.size(), [&](size_t i) { return scene.carrier.attachment[i]; },
        [&](size_t i) { return positions[i]; });
    const Vec2 spring = Place(payload, scene.carrier.attachment[self]) - positions[self];
    return controller.Follow(self, payload, spring);
  }

  const FakeScene& scene;
  PoseGeometry geometry;
  bool has_pose_query;
  GuidedController::SceneFacts facts;
};

std::vector<double> Defaults() {
  std::vector<double> v;
  for (const ParamSpec& p : GuidedController::kParams) v.push_back(p.spec.default_value);
  return v;
}

GuidedController MakeController() {
  static const std::vector<double> values = Defaults();
  return GuidedController(ParamValues(GuidedController::kParams,
                                      static_cast<uint32_t>(std::size(GuidedController::kParams)),
                                      values.data()));
}

// The controller with some parameters changed from their defaults.
GuidedController MakeControllerWith(const std::vector<std::pair<std::string, double>>& changed) {
  std::vector<double> values = Defaults();
  for (const auto& [name, value] : changed) {
    for (size_t k = 0; k < std::size(GuidedController::kParams); ++k) {
      if (name == GuidedController::kParams[k].spec.name) values[k] = value;
    }
  }
  // The controller reads its parameters when it is made.
  return GuidedController(ParamValues(GuidedController::kParams,
                                      static_cast<uint32_t>(std::size(GuidedController::kParams)),
                                      values.data()));
}

std::vector<Vec2> StartPositions(const FakeScene& s) {
  std::vector<Vec2> p;
  for (const Vec2& q : s.carrier.attachment) p.push_back(Place(s.start, q));
  return p;
}

TEST(GuidedController, EveryRobotPlansTheSamePathWhateverItsIndexAndState) {
  const FakeScene s = TrianglePastAWall();
  FakeHost host(s);
  std::vector<Plan> plans;
  for (size_t self = 0; self < 3; ++self) {
    GuidedController c = MakeController();
    std::vector<Vec2> at = StartPositions(s);
    // Called first at another state: the plan is from the scene's start all the same.
    if (self == 2) {
      for (Vec2& p : at) p += Vec2(3, -2);
    }
    host.Compute(c, self, at);
    plans.push_back(c.plan());
  }
  ASSERT_TRUE(plans[0].found);
  EXPECT_TRUE(BitIdentical(plans[0], plans[1]));
  EXPECT_TRUE(BitIdentical(plans[0], plans[2]));
}

// The ideal-spring world of docs/model.md section 10 (k = 10, strain form): the payload is the
// robots' rigid fit, robot i moves by w_i = u_i + k x_i / l_ref, all slowed together by
// f = max(1, max_i |w_i| / v_i).
struct Outcome {
  bool reached = false;
  bool collided = false;
  int steps = 0;
  double clearance = kInf;
};

Outcome Simulate(const FakeScene& s, FakeHost& host, int max_steps) {
  const size_t n = s.carrier.attachment.size();
  std::vector<GuidedController> robots;
  for (size_t i = 0; i < n; ++i) robots.push_back(MakeController());
  std::vector<Vec2> at = StartPositions(s);
  Outcome out;
  for (int t = 0; t < max_steps; ++t) {
    bool arrived = true;
    for (size_t i = 0; i < n; ++i) {
      arrived = arrived && (at[i] - Place(s.goal, s.carrier.attachment[i])).norm() <= 0.5;
    }
    if (arrived) {
      out.reached = true;
      out.steps = t;
      return out;
    }
    const Pose fit = RigidFit(
        n, [&](size_t i) { return s.carrier.attachment[i]; }, [&](size_t i) { return at[i]; });
    std::vector<Vec2> w(n);
    double f = 1.0;
    for (size_t i = 0; i < n; ++i) {
      const Vec2 u = host.Compute(robots[i], i, at);
      EXPECT_LE(u.norm(), s.carrier.max_speed[i] * (1 + 1e-12));
      const Vec2 x = Place(fit, s.carrier.attachment[i]) - at[i];
      w[i] = u + 10.0 * x / s.carrier.reference_length;
      f = std::max(f, w[i].norm() / s.carrier.max_speed[i]);
    }
    for (size_t i = 0; i < n; ++i) at[i] += w[i] / f;
    const Pose payload = RigidFit(
        n, [&](size_t i) { return s.carrier.attachment[i]; }, [&](size_t i) { return at[i]; });
    if (s.obstacles.empty() && !s.has_bounds) continue;
    const double c = s.Clearance(payload);
    out.clearance = std::min(out.clearance, c);
    if (c <= 0.0) {
      out.collided = true;
      out.steps = t + 1;
      return out;
    }
  }
  out.steps = max_steps;
  return out;
}

TEST(GuidedController, CarriesTheLadderRoundTheCorner) {
  const FakeScene s = Corner();
  FakeHost host(s);
  const Outcome r = Simulate(s, host, 3000);
  EXPECT_TRUE(r.reached) << r.steps;
  EXPECT_FALSE(r.collided) << r.steps;
  EXPECT_GT(r.clearance, 0.0);
}

TEST(GuidedController, CarriesTheTrianglePastTheWall) {
  const FakeScene s = TrianglePastAWall();
  FakeHost host(s);
  const Outcome r = Simulate(s, host, 5000);
  EXPECT_TRUE(r.reached) << r.steps;
  EXPECT_FALSE(r.collided) << r.steps;
}

TEST(GuidedController, InTheEmptyPlaneGoesStraightWithoutAPoseQuery) {
  FakeScene s;
  s.carrier = Ladder(100, 5);
  s.start = Pose{Vec2(0, 0), 0.0};
  s.goal = Pose{Vec2(400, 0), 0.0};
  FakeHost host(s, /*pose_query=*/false);
  GuidedController c = MakeController();
  // A pure translation: both robots head straight along +x at full speed, as goal_seeker does.
  const Vec2 u = host.Compute(c, 0, StartPositions(s));
  EXPECT_NEAR(u.x(), 1.0, 1e-12);
  EXPECT_NEAR(u.y(), 0.0, 1e-12);
  EXPECT_TRUE(c.plan().straight);
  // And the whole run: a pure translation of 400 at speed 1 takes 400 steps.
  const Outcome r = Simulate(s, host, 1000);
  EXPECT_TRUE(r.reached);
  EXPECT_NEAR(r.steps, 400, 1);
  // With a turn as well it arrives too.
  s.goal = Pose{Vec2(300, 200), 2.0};
  FakeHost turning(s, false);
  const Outcome t = Simulate(s, turning, 2000);
  EXPECT_TRUE(t.reached) << t.steps;
}

TEST(GuidedController, WithoutThePoseQueryRefusesASceneWithObstacles) {
  const FakeScene s = Corner();
  FakeHost host(s, /*pose_query=*/false);
  GuidedController c = MakeController();
  try {
    host.Compute(c, 0, StartPositions(s));
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("ABI 1.7"), std::string::npos) << e.what();
  }
}

TEST(GuidedController, WalledOffGoalIsAnError) {
  FakeScene s = Corner();
  s.obstacles.push_back(Rect(0, 180, 100, 200));
  FakeHost host(s);
  GuidedController c = MakeController();
  try {
    host.Compute(c, 0, StartPositions(s));
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("found no path"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ladder::guided

namespace ladder::guided {
namespace {

TEST(GuidedController, MarginsAreHalvedDownToTheLeast) {
  EXPECT_EQ(GuidedController::Margins(0.1, 0.025), (std::vector<double>{0.1, 0.05, 0.025}));
  EXPECT_EQ(GuidedController::Margins(0.1, 0.03), (std::vector<double>{0.1, 0.05, 0.03}));
  EXPECT_EQ(GuidedController::Margins(0.02, 0.025), (std::vector<double>{0.02}));
  EXPECT_EQ(GuidedController::Margins(0.0, 0.025), (std::vector<double>{0.0}));
  EXPECT_EQ(GuidedController::Margins(0.1, 0.1), (std::vector<double>{0.1}));
}

// No path round the corner keeps 30 (0.3 of the ladder) from the walls: without a retry the
// controller fails, saying which margin it tried; with one it plans at a smaller margin, and
// its look-ahead shrinks to twice that margin (the follower's corner cutting stays within it).
TEST(GuidedController, WhereNoPathKeepsTheMarginItRetriesWithHalfOfIt) {
  const FakeScene s = Corner();
  FakeHost host(s);
  GuidedController strict = MakeControllerWith({{"margin", 0.3}, {"min_margin", 0.3}});
  try {
    host.Compute(strict, 0, StartPositions(s));
    FAIL() << "a path keeps 0.3";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("margins tried, in payload diameters: 0.3 (lower controller.min_margin"),
              std::string::npos)
        << m;
  }
  GuidedController retrying = MakeControllerWith({{"margin", 0.3}, {"min_margin", 0.01}});
  host.Compute(retrying, 0, StartPositions(s));
  ASSERT_TRUE(retrying.plan().found);
  const std::vector<double> tried = GuidedController::Margins(0.3, 0.01);
  EXPECT_LT(retrying.margin_used(), 0.3);
  EXPECT_NE(std::find(tried.begin(), tried.end(), retrying.margin_used()), tried.end());
  EXPECT_EQ(retrying.look_ahead_used(), std::min(0.1, 2.0 * retrying.margin_used()));
  // The path keeps that margin at fine sub-sampling, to half of it between samples.
  const GuidedPath& path = retrying.path();
  for (size_t k = 0; k < path.size(); ++k) {
    const Pose host_pose = ToHostPose(Centroid(s.carrier), path.sample(k));
    EXPECT_GE(s.Clearance(host_pose), 0.5 * retrying.margin_used() * 100.0) << "sample " << k;
  }
  // The defaults plan this corner at their first margin, with the look-ahead as given.
  GuidedController plain = MakeController();
  host.Compute(plain, 0, StartPositions(s));
  EXPECT_EQ(plain.margin_used(), 0.1);
  EXPECT_EQ(plain.look_ahead_used(), 0.1);
}

}  // namespace
}  // namespace ladder::guided
