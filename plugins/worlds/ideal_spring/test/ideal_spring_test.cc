// The ideal-spring world through its built library and the real C ABI (docs/model.md
// section 2).
#include <gtest/gtest.h>

#include <random>

#include "plugin_harness.h"

namespace ladder {
namespace {

using testing::WorldUnderTest;

Instance Make(const Vec2& a, const Vec2& b) {
  return Instance{a, b, a, b, 100, 10, 1, 1};
}

TEST(IdealSpringWorld, DeclaresKAndNormalizationWithTheDefaults) {
  WorldUnderTest w(LADDER_PLUGIN_FILE);
  EXPECT_EQ(w.info().name(), "ideal_spring");
  ASSERT_EQ(w.info().table->param_count, 2u);
  EXPECT_EQ(w.info().table->params[0].default_value, 10.0);
  EXPECT_EQ(w.info().table->params[1].type, LADDER_PARAM_BOOL);
  EXPECT_EQ(w.info().table->params[1].default_value, 1.0);
}

TEST(IdealSpringWorld, LadderIsCentredBetweenTheRobotsWithEqualSprings) {
  WorldUnderTest w(LADDER_PLUGIN_FILE);
  ladder_world_state s = w.Reset(Make({0, 0}, {100, 0}));
  EXPECT_EQ(ToVec2(s.spring[0]), Vec2::Zero());
  EXPECT_EQ(ToVec2(s.ladder_end[1]), Vec2(100, 0));
  s = w.Reset(Make({0, 0}, {0, 110}));  // stretched by 10: each spring 5, towards the partner
  EXPECT_NEAR((ToVec2(s.spring[0]) - Vec2(0, 5)).norm(), 0, 1e-12);
  EXPECT_NEAR((ToVec2(s.spring[1]) - Vec2(0, -5)).norm(), 0, 1e-12);
  EXPECT_NEAR((ToVec2(s.ladder_end[1]) - ToVec2(s.ladder_end[0])).norm(), 100, 1e-12);
}

TEST(IdealSpringWorld, StrainFormMovesEachRobotByKxOverL) {
  WorldUnderTest w(LADDER_PLUGIN_FILE);
  w.Reset(Make({0, 0}, {110, 0}));
  const ladder_world_state s = w.Step(Vec2::Zero(), Vec2::Zero());
  // h = k x / l = 10 * 5 / 100 = 0.5 towards each other.
  EXPECT_NEAR(s.position[0].x, 0.5, 1e-12);
  EXPECT_NEAR(s.position[1].x, 109.5, 1e-12);
}

TEST(IdealSpringWorld, LiteralFormIsNormalisedToMaxSpeedForBoth) {
  WorldUnderTest w(LADDER_PLUGIN_FILE, {{"normalize_by_length", 0.0}});
  w.Reset(Make({0, 0}, {110, 0}));
  const ladder_world_state s = w.Step(Vec2::Zero(), Vec2(0.5, 0));
  // w_A = 50, w_B = 0.5 - 50: divided by max(|w|)/v = 50, so |w_A| = 1.
  EXPECT_NEAR(s.position[0].x, 1.0, 1e-12);
  EXPECT_NEAR(s.position[1].x, 110 + (0.5 - 50.0) / 50.0, 1e-12);
}

TEST(IdealSpringWorld, NormalisationScalesBothVelocitiesByTheSameFactor) {
  WorldUnderTest w(LADDER_PLUGIN_FILE);
  w.Reset(Make({0, 0}, {100, 0}));
  const ladder_world_state s = w.Step(Vec2(3, 0), Vec2(0, 1.5));
  EXPECT_NEAR(s.position[0].x, 1.0, 1e-12);
  EXPECT_NEAR(s.position[1].y, 0.5, 1e-12);
}

TEST(IdealSpringWorld, LadderLengthStaysExactUnderRandomCommands) {
  WorldUnderTest w(LADDER_PLUGIN_FILE);
  w.Reset(Make({0, 0}, {100, 0}));
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int t = 0; t < 5000; ++t) {
    const ladder_world_state s = w.Step(Vec2(u(rng), u(rng)), Vec2(u(rng), u(rng)));
    EXPECT_NEAR((ToVec2(s.ladder_end[1]) - ToVec2(s.ladder_end[0])).norm(), 100.0, 1e-9);
    for (int r = 0; r < 2; ++r) {
      EXPECT_NEAR((ToVec2(s.spring[r]) - (ToVec2(s.ladder_end[r]) - ToVec2(s.position[r]))).norm(),
                  0, 1e-12);
    }
  }
}

TEST(IdealSpringWorld, CoincidingRobotsAreAnErrorNotANan) {
  WorldUnderTest w(LADDER_PLUGIN_FILE);
  try {
    w.Reset(Instance{{5, 5}, {5, 5}, {0, 0}, {100, 0}, 100, 10, 1, 1});
    FAIL() << "coinciding robots were accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("coincide"), std::string::npos);
  }
}

}  // namespace
}  // namespace ladder
