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

TEST(SdkErrorBuffer, EveryBufferSizeHoldsAPrefixEndedAndNeverOverrun) {
  const std::string text = "abcdefghijklmnop";
  for (size_t length = 0; length <= text.size(); ++length) {
    const std::string message = text.substr(0, length);
    for (size_t size = 1; size <= 20; ++size) {
      std::string buffer(size + 4, '#');  // 4 guard bytes past the given size
      internal::WriteError(buffer.data(), size, message.c_str());
      const std::string got(buffer.c_str());
      EXPECT_EQ(buffer.substr(size), "####") << length << " in " << size;
      if (length < size) {
        EXPECT_EQ(got, message) << length << " in " << size;
      } else {
        ASSERT_EQ(got.size(), size - 1) << length << " in " << size;
        if (size > 4) {
          EXPECT_EQ(got, message.substr(0, size - 4) + "...") << length << " in " << size;
        } else {
          EXPECT_EQ(got, message.substr(0, size - 1)) << length << " in " << size;
        }
      }
    }
  }
  internal::WriteError(nullptr, 8, "ignored");  // no buffer: nothing written, no crash
  char one[1] = {'#'};
  internal::WriteError(one, 0, "ignored");
  EXPECT_EQ(one[0], '#');
}

}  // namespace
}  // namespace ladder
