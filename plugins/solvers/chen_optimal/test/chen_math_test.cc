// The mathematics of the reference solver, tested directly (docs/reference-solver.md).
#include <gsl/gsl_errno.h>
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

#include "chen_math.h"

namespace ladder::chen {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

class ChenMath : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { gsl_set_error_handler_off(); }
};

// The paper family alpha, beta = pi - alpha is on the Theorem 1 boundary when
// tan(alpha/2) = e^{-L} (L in ladder lengths).
double BoundaryAlpha(double L) {
  return 2.0 * std::atan(std::exp(-L));
}

TEST_F(ChenMath, EllipticDIsFMinusEOverKSquaredForEveryPhi) {
  for (double k : {0.05, 0.3, 0.7, 0.95, 0.999}) {
    for (double phi = -7.0; phi <= 10.0; phi += 0.37) {
      const double d = EllipticD(phi, k);
      const double fe = (EllipticF(phi, k) - EllipticE(phi, k)) / (k * k);
      EXPECT_NEAR(d, fe, 1e-9 * std::max(1.0, std::abs(fe))) << "k=" << k << " phi=" << phi;
    }
  }
}

TEST_F(ChenMath, EllipticIntegralsAreOddAndGrowByTwiceTheCompleteIntegralPerHalfTurn) {
  for (double k : {0.2, 0.8}) {
    const double K = EllipticF(kPi / 2, k), E = EllipticE(kPi / 2, k);
    for (double phi : {-2.0, -0.4, 0.0, 0.9, 1.5, 3.3}) {
      EXPECT_NEAR(EllipticF(phi + kPi, k) - EllipticF(phi, k), 2 * K, 1e-12);
      EXPECT_NEAR(EllipticE(phi + kPi, k) - EllipticE(phi, k), 2 * E, 1e-12);
      EXPECT_NEAR(EllipticF(-phi, k), -EllipticF(phi, k), 1e-14);
    }
  }
  // Modulus, not parameter: F(phi, 0) = phi and E(pi/2, k) for k = 0.5 is 1.4674622093...
  EXPECT_NEAR(EllipticF(1.2, 0.0), 1.2, 1e-15);
  EXPECT_NEAR(EllipticE(kPi / 2, 0.5), 1.4674622093394272, 1e-13);
}

TEST_F(ChenMath, Theorem1BoundaryOfTheSymmetricFamily) {
  for (double L : {0.5, 1.0, 2.0, 4.0, 8.0}) {
    const double edge = BoundaryAlpha(L);
    EXPECT_TRUE(Theorem1Holds(edge * (1 + 1e-9), kPi - edge * (1 + 1e-9), L)) << L;
    EXPECT_FALSE(Theorem1Holds(edge * (1 - 1e-9), kPi - edge * (1 - 1e-9), L)) << L;
  }
  // Outside 0 < a < b < pi the lower bound is never attained.
  EXPECT_FALSE(Theorem1Holds(-0.1, 0.2, 100.0));
  EXPECT_FALSE(Theorem1Holds(0.1, kPi + 0.1, 100.0));
  EXPECT_FALSE(Theorem1Holds(0.3, 0.2, 100.0));
}

TEST_F(ChenMath, Theorem2SolutionsSatisfyTheEquationsAndTheirIntegratedMotionEndsAtTheGoal) {
  for (double L : {0.5, 2.0, 4.0, 10.0}) {
    for (double deg : {0.5, 1.0, 3.0, 8.0, 12.0}) {
      const double a = deg * kDeg, b = kPi - a;
      if (Theorem1Holds(a, b, L)) continue;
      const std::vector<Extremal> all = FindExtremals(a, b, L);
      ASSERT_FALSE(all.empty()) << "L=" << L << " alpha=" << deg;
      const Extremal& e = all.front();
      EXPECT_GT(e.c, 0.0);
      EXPECT_LT(e.c, 1.0);
      EXPECT_LT(Theorem2Residual(e.c, e.delta, a, b, L).lpNorm<Eigen::Infinity>(), 1e-10);
      EXPECT_GE(e.time, L);  // never below the lower bound L/v
      const MotionCheck check = IntegrateTheorem2(e, a, b, L, 0.0, nullptr);
      EXPECT_TRUE(check.failure.empty()) << check.failure;
      EXPECT_LT(check.end_error, 1e-8) << "L=" << L << " alpha=" << deg;
      EXPECT_LT(check.speed_error, 1e-12);
      EXPECT_LT(check.length_error, 1e-8);
      // The symmetric family is symmetric about x = L/2, so delta = +-pi/2 (the two give the
      // same time).
      EXPECT_NEAR(std::abs(e.delta), kPi / 2, 1e-6);
    }
  }
}

TEST_F(ChenMath, Theorem2TimeTendsToTheLowerBoundAtTheTheorem1Boundary) {
  for (double L : {1.0, 2.0, 4.0}) {
    const double edge = BoundaryAlpha(L);
    double previous_gap = INFINITY;
    for (double below : {0.2, 0.05, 0.01, 0.001}) {
      const double a = edge * (1.0 - below), b = kPi - a;
      ASSERT_FALSE(Theorem1Holds(a, b, L));
      const std::vector<Extremal> all = FindExtremals(a, b, L);
      ASSERT_FALSE(all.empty()) << "L=" << L << " below=" << below;
      const double gap = all.front().time - L;
      EXPECT_GT(gap, 0.0);
      EXPECT_LT(gap, previous_gap) << "L=" << L << " below=" << below;
      previous_gap = gap;
    }
    EXPECT_LT(previous_gap, 1e-4 * L) << "L=" << L;
  }
}

// The default starting grid finds the same fastest root as a much denser search.
TEST_F(ChenMath, DefaultSearchFindsTheFastestRootOfADenseSearch) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  SearchGrid dense;
  dense.c_values.clear();
  for (int i = 1; i < 40; ++i) dense.c_values.push_back(i / 40.0);
  for (double c : {0.99, 0.995, 0.999, 0.9995, 0.9999, 0.99999}) dense.c_values.push_back(c);
  for (double c = 1.001; c < 40.0; c *= 1.25) dense.c_values.push_back(c);
  dense.delta_count = 72;
  dense.starts = 200;
  int compared = 0;
  for (int k = 0; k < 40 && compared < 12; ++k) {
    const double L = 0.2 + 4.0 * u(rng);
    const double a = -kPi + 2 * kPi * u(rng);
    const double b = a + 2 * kPi * (0.05 + 0.9 * u(rng));
    // The paper's frame: B travels farther, |AA'| <= |BB'| = L.
    const double a_travel = std::hypot(L + std::cos(b) - std::cos(a), std::sin(b) - std::sin(a));
    if (a_travel > L || Theorem1Holds(a, b, L)) continue;
    const std::vector<Extremal> quick = FindExtremals(a, b, L);
    const std::vector<Extremal> thorough = FindExtremals(a, b, L, dense);
    ASSERT_FALSE(thorough.empty());
    ASSERT_FALSE(quick.empty()) << "L=" << L << " a=" << a << " b=" << b;
    EXPECT_NEAR(quick.front().time, thorough.front().time, 1e-9) << "L=" << L;
    ++compared;
  }
  EXPECT_GE(compared, 6);
}

// Skipping the grid points that a lower bound rules out changes no bit of the search's answer:
// the same extremals (c, delta, time, residual) as evaluating every grid point, on the paper's
// family in both senses (whose grids hold many points of exactly equal residual) and on random
// instances. The paper's case is checked bit for bit by PaperDigest as well.
TEST_F(ChenMath, BoundedGridGivesTheSameExtremalsBitForBitAsThePlainGrid) {
  SearchGrid plain;
  plain.bounded = false;
  auto same = [&](double a, double b, double L) {
    const std::vector<Extremal> bounded = FindExtremals(a, b, L);
    const std::vector<Extremal> every = FindExtremals(a, b, L, plain);
    ASSERT_EQ(bounded.size(), every.size()) << "a=" << a << " b=" << b << " L=" << L;
    for (size_t i = 0; i < bounded.size(); ++i) {
      EXPECT_EQ(std::bit_cast<uint64_t>(bounded[i].c), std::bit_cast<uint64_t>(every[i].c));
      EXPECT_EQ(std::bit_cast<uint64_t>(bounded[i].delta), std::bit_cast<uint64_t>(every[i].delta));
      EXPECT_EQ(std::bit_cast<uint64_t>(bounded[i].time), std::bit_cast<uint64_t>(every[i].time));
      EXPECT_EQ(std::bit_cast<uint64_t>(bounded[i].residual),
                std::bit_cast<uint64_t>(every[i].residual));
    }
  };
  int compared = 0;
  for (double L : {1.0, 2.0, 4.0}) {
    for (double alpha_deg = 0.5; alpha_deg < 30.0; alpha_deg += 1.5) {
      for (bool mirrored : {false, true}) {
        const double alpha = alpha_deg * kDeg, beta = kPi - alpha;
        const double a = mirrored ? -alpha : alpha;
        double gap = std::fmod((mirrored ? -beta : beta) - a, 2 * kPi);
        if (gap <= 0) gap += 2 * kPi;
        if (Theorem1Holds(a, a + gap, L)) continue;
        same(a, a + gap, L);
        ++compared;
      }
    }
  }
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 40; ++k) {
    const double a = -kPi + 2 * kPi * u(rng), b = a + 2 * kPi * u(rng), L = 5 * u(rng);
    if (Theorem1Holds(a, b, L)) continue;
    same(a, b, L);
    ++compared;
  }
  EXPECT_GE(compared, 80);
  // With no grid starts at all, only the lingering and small-c starts are searched, both ways.
  SearchGrid none, none_plain;
  none.starts = 0;
  none_plain.starts = 0;
  none_plain.bounded = false;
  const double alpha = 5 * kDeg;
  const std::vector<Extremal> x = FindExtremals(alpha, kPi - alpha, 2.0, none);
  const std::vector<Extremal> y = FindExtremals(alpha, kPi - alpha, 2.0, none_plain);
  ASSERT_EQ(x.size(), y.size());
  for (size_t i = 0; i < x.size(); ++i) {
    EXPECT_EQ(std::bit_cast<uint64_t>(x[i].time), std::bit_cast<uint64_t>(y[i].time));
  }
}

TEST_F(ChenMath, Theorem1MotionKeepsBothSpeedsAndTheLengthAndEndsAtTheGoal) {
  const double a = 40 * kDeg, b = 140 * kDeg, L = 3.0;
  ASSERT_TRUE(Theorem1Holds(a, b, L));
  std::vector<double> times;
  const FrameSampler record = [&](double t, const Vec2& pa, const Vec2& pb) {
    times.push_back(t);
    EXPECT_NEAR((pa - pb).norm(), 1.0, 1e-12);
    EXPECT_NEAR(pb.y(), 0.0, 1e-15);  // B goes straight
  };
  const MotionCheck check = SampleTheorem1(a, b, L, 0.1, &record);
  EXPECT_LT(check.end_error, 1e-12);
  EXPECT_LT(check.speed_error, 1e-12);
  EXPECT_NEAR(times.back(), L, 1e-12);
  EXPECT_EQ(times.size(), 31u);
}

}  // namespace
}  // namespace ladder::chen
