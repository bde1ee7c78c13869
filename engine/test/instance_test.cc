#include "instance.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "error.h"

namespace ladder {
namespace {

TEST(PaperFamily, MatchesTheFormulasOfSection52) {
  for (double alpha : {1.0, 30.0, 45.0, 89.0, 90.0}) {
    for (double L : {200.0, 400.0, 1600.0}) {
      const Instance i = PaperFamilyInstance(L, alpha, 100.0, 10.0, 1.0, 1.0);
      const double a = alpha * std::numbers::pi / 180.0;
      EXPECT_EQ(i.b_start, Vec2(0, 0));
      EXPECT_EQ(i.b_goal, Vec2(L, 0));
      EXPECT_NEAR((i.a_start - Vec2(100 * std::cos(a), 100 * std::sin(a))).norm(), 0, 1e-12);
      EXPECT_NEAR((i.a_goal - Vec2(L - 100 * std::cos(a), 100 * std::sin(a))).norm(), 0, 1e-12);
      // |AB| = |A'B'| = l and |AA'| = L - 2 l cos(alpha) <= |BB'| = L.
      EXPECT_NEAR((i.a_start - i.b_start).norm(), 100.0, 1e-12);
      EXPECT_NEAR((i.a_goal - i.b_goal).norm(), 100.0, 1e-12);
      EXPECT_NEAR((i.a_goal - i.a_start).norm(), std::abs(L - 200 * std::cos(a)), 1e-9);
      EXPECT_NO_THROW(ValidateInstance(i));
    }
  }
}

TEST(PaperFrame, FamilyIsSeenWithBetaEqualTo180MinusAlpha) {
  const PaperFrame f = DescribeInstance(PaperFamilyInstance(400, 30, 100, 10, 1, 1));
  EXPECT_FALSE(f.labels_swapped);
  EXPECT_NEAR(f.L, 400, 1e-12);
  EXPECT_NEAR(f.alpha_deg, 30, 1e-9);
  EXPECT_NEAR(f.beta_deg, 150, 1e-9);
}

TEST(PaperFrame, IsInvariantUnderRotationTranslationAndLabelSwap) {
  const Instance base = PaperFamilyInstance(300, 20, 100, 10, 1, 1);
  const double th = 0.7;
  const Eigen::Matrix2d R{{std::cos(th), -std::sin(th)}, {std::sin(th), std::cos(th)}};
  const Vec2 shift(-40, 1234);
  Instance moved = base;
  for (Vec2* p : {&moved.a_start, &moved.b_start, &moved.a_goal, &moved.b_goal}) {
    *p = R * *p + shift;
  }
  Instance swapped = moved;
  std::swap(swapped.a_start, swapped.b_start);
  std::swap(swapped.a_goal, swapped.b_goal);
  for (const Instance& i : {moved, swapped}) {
    const PaperFrame f = DescribeInstance(i);
    EXPECT_NEAR(f.L, 300, 1e-9);
    EXPECT_NEAR(f.alpha_deg, 20, 1e-9);
    EXPECT_NEAR(f.beta_deg, 160, 1e-9);
  }
  EXPECT_TRUE(DescribeInstance(swapped).labels_swapped);
}

Instance Explicit(const Vec2& a, const Vec2& b, const Vec2& ag, const Vec2& bg) {
  return Instance{a, b, ag, bg, 100, 10, 1, 1};
}

std::string ErrorOf(const Instance& i) {
  try {
    ValidateInstance(i);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ValidateInstance, WrongLengthsNameBothLengths) {
  const std::string e = ErrorOf(Explicit({0, 0}, {99, 0}, {0, 0}, {100, 0}));
  EXPECT_NE(e.find("|a_start - b_start| = 99"), std::string::npos) << e;
  EXPECT_NE(e.find("ladder_length = 100"), std::string::npos) << e;
  const std::string g = ErrorOf(Explicit({0, 0}, {100, 0}, {0, 0}, {0, 101}));
  EXPECT_NE(g.find("|a_goal - b_goal| = 101"), std::string::npos) << g;
}

TEST(ValidateInstance, CoincidingRobotsAndNonFiniteNumbersAreRefused) {
  EXPECT_NE(ErrorOf(Explicit({5, 5}, {5, 5}, {0, 0}, {100, 0})).find("coincide"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Explicit({NAN, 0}, {100, 0}, {0, 0}, {100, 0})).find("finite"),
            std::string::npos);
  Instance i = Explicit({0, 0}, {100, 0}, {0, 0}, {100, 0});
  i.max_speed = 0;
  EXPECT_NE(ErrorOf(i).find("max_speed"), std::string::npos);
  i = Explicit({0, 0}, {100, 0}, {0, 0}, {100, 0});
  EXPECT_EQ(ErrorOf(i), "");
}

TEST(BuildInstance, FamilyOutsideItsDomainIsRefused) {
  InstanceSpec spec;
  spec.L = -1;
  spec.alpha_deg = 45;
  EXPECT_THROW(BuildInstance(spec, 1.0), InputError);
  spec.L = 100;
  spec.alpha_deg = 181;
  EXPECT_THROW(BuildInstance(spec, 1.0), InputError);
  spec.alpha_deg = 45;
  EXPECT_NO_THROW(BuildInstance(spec, 1.0));
  EXPECT_THROW(BuildInstance(spec, 0.0), InputError);
}

// Up to a million ladder lengths out the instance is built (and keeps its length); beyond, the
// refusal says the size is the problem, not the rounding of the ladder's length it causes.
TEST(BuildInstance, CoordinatesBeyondAMillionLadderLengthsAreRefusedAsTooLarge) {
  InstanceSpec spec;
  spec.alpha_deg = 30;
  for (double ladder : {1.0, 100.0}) {
    spec.ladder_length = ladder;
    spec.L = kMaxExtentInLadderLengths * ladder;
    const Instance i = BuildInstance(spec, 1.0);
    EXPECT_NEAR((i.a_goal - i.b_goal).norm(), ladder, kLadderLengthRelTolerance * ladder);
    for (double L : {spec.L * 1.001, 1e300}) {
      spec.L = L;
      try {
        BuildInstance(spec, 1.0);
        ADD_FAILURE() << "L = " << L << " was accepted";
      } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("is too large"), std::string::npos) << e.what();
      }
    }
  }
  const std::string far = ErrorOf(Explicit({2e8, 0}, {2e8 + 100, 0}, {0, 0}, {100, 0}));
  EXPECT_NE(far.find("a_start = (2e+08, 0) is too far out"), std::string::npos) << far;
}

// run.dt = 1e308 ran to a timeout with infinite metrics; max_speed = 1e308 gave an infinite ratio.
TEST(BuildInstance, NumbersWhoseProductsWouldOverflowAreRefused) {
  InstanceSpec spec;
  spec.L = 400;
  spec.alpha_deg = 45;
  auto error_of = [](const InstanceSpec& s, double dt) -> std::string {
    try {
      BuildInstance(s, dt);
    } catch (const InputError& e) {
      return e.what();
    }
    return "(no error)";
  };
  EXPECT_EQ(error_of(spec, 1.0), "(no error)");
  std::string e = error_of(spec, 1e308);
  EXPECT_NE(e.find("run.dt = 1e+308 is too large"), std::string::npos) << e;
  InstanceSpec fast = spec;
  fast.max_speed = 1e308;
  e = error_of(fast, 1.0);
  EXPECT_NE(e.find("max_speed = 1e+308 is too large"), std::string::npos) << e;
  InstanceSpec tiny = spec;
  tiny.ladder_length = 1e-200;
  tiny.L = 0;
  e = error_of(tiny, 1.0);
  EXPECT_NE(e.find("ladder_length = 1e-200 is too small"), std::string::npos) << e;
  fast.max_speed = 1e5;
  e = error_of(fast, 1e4);  // 1e9 per step, more than a million ladder lengths
  EXPECT_NE(e.find("a step of max_speed * run.dt = 1e+05 * 10000 = 1e+09 may cross more than "
                   "1e+06 ladder lengths"),
            std::string::npos)
      << e;
  InstanceSpec no_radius = spec;
  no_radius.robot_radius = 0.0;
  EXPECT_EQ(error_of(no_radius, 1e-3), "(no error)");
  // Every accepted combination of extremes keeps the products a run forms finite.
  for (const double l : {kMinMagnitude, 1.0, kMaxMagnitude}) {
    for (const double v : {kMinMagnitude, 1.0, kMaxMagnitude}) {
      for (const double dt : {kMinMagnitude, 1.0, kMaxMagnitude}) {
        InstanceSpec s;
        s.ladder_length = l;
        s.robot_radius = l;
        s.max_speed = v;
        s.L = kMaxExtentInLadderLengths * l;
        s.alpha_deg = 10;
        if (error_of(s, dt) != "(no error)") continue;
        const double extent = 2.0 * s.L;
        EXPECT_TRUE(std::isfinite(1e12 * v * dt)) << l << " " << v << " " << dt;
        EXPECT_TRUE(std::isfinite(extent * extent));
        EXPECT_TRUE(std::isfinite(1e12 * 100.0 * extent / l));
        EXPECT_TRUE(std::isfinite(extent / v));
        EXPECT_TRUE(std::isfinite(1e12 * dt));
      }
    }
  }
}

}  // namespace
}  // namespace ladder
