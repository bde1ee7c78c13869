#include "text.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace ladder {
namespace {

TEST(Text, IdentifiersAreLettersDigitsUnderscoreNotStartingWithDigit) {
  EXPECT_TRUE(IsIdentifier("alg1"));
  EXPECT_TRUE(IsIdentifier("_x9"));
  EXPECT_FALSE(IsIdentifier(""));
  EXPECT_FALSE(IsIdentifier("1alg"));
  EXPECT_FALSE(IsIdentifier("my-plugin"));
  EXPECT_FALSE(IsIdentifier("a b"));
}

TEST(Text, FormatNumberRoundTripsEveryDouble) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> exponent(-300, 300);
  for (int i = 0; i < 2000; ++i) {
    const double v = std::pow(10.0, exponent(rng)) * (i % 2 ? -1 : 1);
    EXPECT_EQ(std::stod(FormatNumber(v)), v);
  }
  EXPECT_EQ(FormatNumber(3.0), "3");
  EXPECT_EQ(FormatNumber(0.5), "0.5");
  EXPECT_EQ(FormatNumber(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(FormatNumber(std::nan("")), "nan");
}

TEST(Text, SplitAndJoinAreInverse) {
  const std::vector<std::string> parts = Split("a::b:c", ':');
  ASSERT_EQ(parts.size(), 4u);
  EXPECT_EQ(parts[1], "");
  EXPECT_EQ(Join(parts, ":"), "a::b:c");
  EXPECT_EQ(Trim("  x y \t"), "x y");
}

}  // namespace
}  // namespace ladder

#include "ladder/plugin.h"

namespace ladder {
namespace {

TEST(SdkErrorBuffer, MessagesThatDoNotFitEndInAnEllipsis) {
  char small[8];
  internal::WriteError(small, sizeof small, "0123456789");
  EXPECT_STREQ(small, "0123...");
  char large[32];
  internal::WriteError(large, sizeof large, "fits");
  EXPECT_STREQ(large, "fits");
}

}  // namespace
}  // namespace ladder
