#include "scene_geometry.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

namespace ladder {
namespace {

constexpr double kPi = std::numbers::pi;

// The difference of two angles, wrapped into (-pi, pi].
double AngleBetween(double a, double b) {
  return std::remainder(a - b, 2.0 * kPi);
}

std::vector<Vec2> RandomBody(std::mt19937_64& rng, size_t n) {
  std::uniform_real_distribution<double> coordinate(-100.0, 100.0);
  std::vector<Vec2> body;
  for (size_t i = 0; i < n; ++i) body.emplace_back(coordinate(rng), coordinate(rng));
  return body;
}

Pose RandomPose(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> coordinate(-1000.0, 1000.0), angle(-kPi, kPi);
  return Pose{Vec2(coordinate(rng), coordinate(rng)), angle(rng)};
}

std::vector<Vec2> Placed(const Pose& pose, const std::vector<Vec2>& body) {
  std::vector<Vec2> out;
  out.reserve(body.size());
  for (const Vec2& q : body) out.push_back(Place(pose, q));
  return out;
}

// A star-shaped polygon: n >= 4 vertices at increasing angles and random radii about the
// origin, no two more than 0.9 pi apart, so it is simple, counter-clockwise and holds the origin.
std::vector<Vec2> RandomStar(std::mt19937_64& rng, size_t n) {
  std::uniform_real_distribution<double> radius(10.0, 100.0), unit(0.0, 1.0);
  std::vector<double> angles;
  for (size_t i = 0; i < n; ++i) angles.push_back(2.0 * kPi * (i + 0.1 + 0.8 * unit(rng)) / n);
  std::vector<Vec2> out;
  for (double a : angles) {
    const double r = radius(rng);
    out.emplace_back(r * std::cos(a), r * std::sin(a));
  }
  return out;
}

TEST(RigidFit, RecoversThePoseOfAnyRigidImage) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 500; ++trial) {
    const size_t n = 2 + trial % 7;  // 2 .. 8 points
    const std::vector<Vec2> body = RandomBody(rng, n);
    const Pose pose = RandomPose(rng);
    const std::vector<Vec2> points = Placed(pose, body);
    const Pose fit = RigidFit(body, points);
    EXPECT_LT((fit.position - pose.position).norm(), 1e-9) << "trial " << trial;
    EXPECT_LT(std::abs(AngleBetween(fit.theta, pose.theta)), 1e-12) << "trial " << trial;
    EXPECT_LT(RigidityError(body, points), 1e-9) << "trial " << trial;
  }
}

TEST(RigidFit, IsEquivariantUnderRigidMotionsAndBlindToLabels) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0.0, 5.0);
  for (int trial = 0; trial < 300; ++trial) {
    const size_t n = 2 + trial % 7;
    const std::vector<Vec2> body = RandomBody(rng, n);
    std::vector<Vec2> points = Placed(RandomPose(rng), body);
    for (Vec2& p : points) p += Vec2(noise(rng), noise(rng));  // not rigid any more
    const Pose fit = RigidFit(body, points);
    // Moving the points by a rigid motion moves the fit by the same motion.
    const Pose motion = RandomPose(rng);
    const Pose moved = RigidFit(body, Placed(motion, points));
    for (const Vec2& q : body) {
      EXPECT_LT((Place(moved, q) - Place(motion, Place(fit, q))).norm(), 1e-8) << trial;
    }
    // Relabelling body and points alike changes nothing.
    std::vector<size_t> order(n);
    for (size_t i = 0; i < n; ++i) order[i] = i;
    std::shuffle(order.begin(), order.end(), rng);
    std::vector<Vec2> body2, points2;
    for (size_t i : order) {
      body2.push_back(body[i]);
      points2.push_back(points[i]);
    }
    const Pose relabelled = RigidFit(body2, points2);
    EXPECT_LT((relabelled.position - fit.position).norm(), 1e-9) << trial;
    EXPECT_LT(std::abs(AngleBetween(relabelled.theta, fit.theta)), 1e-12) << trial;
    // The fit is a least-squares optimum: no nearby pose does better.
    auto cost = [&](const Pose& p) {
      double sum = 0.0;
      for (size_t i = 0; i < n; ++i) sum += (Place(p, body[i]) - points[i]).squaredNorm();
      return sum;
    };
    const double best = cost(fit);
    for (const Pose& d : {Pose{Vec2(1e-3, 0), 0}, Pose{Vec2(0, -1e-3), 0}, Pose{Vec2::Zero(), 1e-5},
                          Pose{Vec2::Zero(), -1e-5}}) {
      EXPECT_GE(cost(Pose{fit.position + d.position, fit.theta + d.theta}), best) << trial;
    }
    EXPECT_GT(RigidityError(body, points), 0.0);
  }
}

// At n = 2 the fit is the paper's ladder (docs/model.md, the ideal-spring world): centred at
// the robots' midpoint, along the line from A to B.
TEST(RigidFit, OfTwoPointsIsThePapersCentredLadder) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> coordinate(-500.0, 500.0);
  const double l = 100.0;
  const std::vector<Vec2> ladder = {Vec2(-l / 2, 0), Vec2(l / 2, 0)};
  for (int trial = 0; trial < 200; ++trial) {
    const Vec2 a(coordinate(rng), coordinate(rng)), b(coordinate(rng), coordinate(rng));
    const Pose fit = RigidFit(ladder, {a, b});
    const Vec2 u = (b - a) / (b - a).norm();
    const Vec2 mid = 0.5 * (a + b);
    EXPECT_LT((Place(fit, ladder[0]) - (mid - (l / 2) * u)).norm(), 1e-9) << trial;
    EXPECT_LT((Place(fit, ladder[1]) - (mid + (l / 2) * u)).norm(), 1e-9) << trial;
  }
}

TEST(RigidFit, RefusesMismatchedOrTooFewPoints) {
  EXPECT_THROW(RigidFit({Vec2(0, 0), Vec2(1, 0)}, {Vec2(0, 0)}), std::invalid_argument);
  EXPECT_THROW(RigidFit({Vec2(0, 0)}, {Vec2(0, 0)}), std::invalid_argument);
  const Pose same = RigidFit({Vec2(0, 0), Vec2(1, 0)}, {Vec2(5, 5), Vec2(5, 5)});
  EXPECT_EQ(same.theta, 0.0);  // coincident points: any rotation fits
}

TEST(WhyNotSimple, AcceptsSimplePolygonsInEitherOrientation) {
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<Vec2> star = RandomStar(rng, 4 + trial % 10);
    EXPECT_FALSE(WhyNotSimple(star).has_value()) << *WhyNotSimple(star);
    EXPECT_GT(TwiceSignedArea(star), 0.0);
    std::reverse(star.begin(), star.end());
    EXPECT_FALSE(WhyNotSimple(star).has_value()) << *WhyNotSimple(star);
    EXPECT_LT(TwiceSignedArea(star), 0.0);
  }
}

TEST(WhyNotSimple, SaysWhatIsWrong) {
  auto why = [](const std::vector<Vec2>& p) { return WhyNotSimple(p).value_or("(simple)"); };
  EXPECT_EQ(why({Vec2(0, 0), Vec2(1, 0)}), "a polygon needs at least 3 vertices, not 2");
  EXPECT_EQ(why({Vec2(0, 0), Vec2(1, 0), Vec2(NAN, 1)}), "vertex 2 is not a finite point");
  EXPECT_EQ(why({Vec2(0, 0), Vec2(1, 0), Vec2(1, 0), Vec2(0, 1)}),
            "vertices 1 and 2 are the same point");
  EXPECT_EQ(why({Vec2(0, 0), Vec2(1, 0), Vec2(2, 0)}), "its area is zero");
  // A bow tie: edges 0 and 2 cross.
  EXPECT_EQ(why({Vec2(0, 0), Vec2(4, 3), Vec2(4, 0), Vec2(0, 2)}), "edges 0 and 2 cross or touch");
  // A spike: edge 1 goes back along edge 0.
  EXPECT_EQ(why({Vec2(0, 0), Vec2(4, 0), Vec2(2, 0), Vec2(2, 3)}),
            "edges 0 and 1 fold back along one line");
  // A vertex touching a non-neighbouring edge.
  EXPECT_EQ(why({Vec2(0, 0), Vec2(4, 0), Vec2(4, 4), Vec2(2, 0), Vec2(0, 4)}),
            "edges 0 and 2 cross or touch");
  EXPECT_EQ(why({Vec2(0, 0), Vec2(4, 0), Vec2(4, 4), Vec2(0, 4)}), "(simple)");
}

TEST(SignedDistance, AgreesWithABruteForceOfTheBoundaryAndKeepsRigidMotions) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> coordinate(-150.0, 150.0);
  for (int trial = 0; trial < 100; ++trial) {
    const std::vector<Vec2> star = RandomStar(rng, 4 + trial % 8);
    const Pose motion = RandomPose(rng);
    const std::vector<Vec2> moved = Placed(motion, star);
    for (int k = 0; k < 20; ++k) {
      const Vec2 p(coordinate(rng), coordinate(rng));
      const double d = SignedDistance(p, star);
      // The boundary sampled densely: the true distance is within half a sample's spacing.
      double sampled = std::numeric_limits<double>::infinity();
      for (size_t i = 0; i < star.size(); ++i) {
        const Vec2& a = star[i];
        const Vec2& b = star[(i + 1) % star.size()];
        for (int s = 0; s <= 2000; ++s) {
          sampled = std::min(sampled, (p - (a + (b - a) * (s / 2000.0))).norm());
        }
      }
      EXPECT_LE(std::abs(d), sampled + 1e-9);
      EXPECT_GE(std::abs(d), sampled - 0.2);  // edges are at most about 200 long
      // Inside exactly when every crossing count says so: a point far outside is outside.
      EXPECT_FALSE(Inside(p + Vec2(1000, 0), star));
      // A rigid motion of point and polygon together keeps the signed distance.
      EXPECT_NEAR(SignedDistance(Place(motion, p), moved), d, 1e-9);
    }
    EXPECT_LT(SignedDistance(Vec2::Zero(), star), 0.0);  // the star's centre is inside
  }
}

TEST(DiscOverlaps, ContactWithinTheToleranceIsNoOverlap) {
  const std::vector<Vec2> square = {Vec2(0, 0), Vec2(10, 0), Vec2(10, 10), Vec2(0, 10)};
  const double r = 2.0, tol = 1e-6;
  EXPECT_FALSE(DiscOverlaps(Vec2(5, -2), r, square, tol));  // touching the bottom edge
  EXPECT_FALSE(DiscOverlaps(Vec2(5, -2 + 0.5 * tol), r, square, tol));
  EXPECT_TRUE(DiscOverlaps(Vec2(5, -2 + 2 * tol), r, square, tol));
  EXPECT_TRUE(DiscOverlaps(Vec2(5, 5), r, square, tol));     // inside
  EXPECT_FALSE(DiscOverlaps(Vec2(-2, -2), r, square, tol));  // off the corner, 2 sqrt 2 away
  EXPECT_TRUE(DiscOverlaps(Vec2(-1.4, -1.4), r, square, tol));
  EXPECT_DOUBLE_EQ(DistanceBetweenSegments(Vec2(0, 0), Vec2(1, 0), Vec2(0, 1), Vec2(1, 2)), 1.0);
  EXPECT_EQ(DistanceBetweenSegments(Vec2(0, 0), Vec2(2, 2), Vec2(0, 2), Vec2(2, 0)), 0.0);
  EXPECT_DOUBLE_EQ(DistanceToSegment(Vec2(3, 4), Vec2(0, 0), Vec2(0, 0)), 5.0);
}

}  // namespace
}  // namespace ladder
