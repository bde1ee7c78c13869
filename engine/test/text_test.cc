#include "text.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>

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

// Escaping is the identity on UTF-8, and anything else comes out as UTF-8 (so JSON can hold it)
// with every bad byte written as \xNN; over random byte strings biased towards multi-byte
// sequences, cut ones and stray continuation bytes.
TEST(Text, EscapeInvalidUtf8KeepsUtf8AndMakesEverythingElseUtf8) {
  EXPECT_EQ(EscapeInvalidUtf8("plain, \xC3\xA9t\xC3\xA9, \xE2\x82\xAC, \xF0\x9F\x98\x80"),
            "plain, \xC3\xA9t\xC3\xA9, \xE2\x82\xAC, \xF0\x9F\x98\x80");
  EXPECT_EQ(EscapeInvalidUtf8("a\xFF"
                              "b"),
            "a\\xFFb");
  EXPECT_EQ(EscapeInvalidUtf8("cut \xC3"), "cut \\xC3");
  EXPECT_EQ(EscapeInvalidUtf8("\xC0\x80"), "\\xC0\\x80");           // overlong NUL
  EXPECT_EQ(EscapeInvalidUtf8("\xED\xA0\x80"), "\\xED\\xA0\\x80");  // a surrogate
  std::mt19937 gen(20261217);
  const unsigned char pool[] = {'a',  ' ',  0x7F, 0x80, 0xBF, 0xC3, 0xA9, 0xE2,
                                0x82, 0xAC, 0xF0, 0x9F, 0x98, 0xFF, 0xC0, 0xED};
  for (int trial = 0; trial < 20000; ++trial) {
    std::string text(gen() % 12, '\0');
    for (char& c : text) c = static_cast<char>(pool[gen() % sizeof pool]);
    std::string shown;
    const bool valid = IsUtf8(text, &shown);
    const std::string escaped = EscapeInvalidUtf8(text);
    EXPECT_EQ(escaped, shown);
    EXPECT_EQ(valid, escaped == text) << ::testing::PrintToString(text);
    std::string again;
    EXPECT_TRUE(IsUtf8(escaped, &again)) << ::testing::PrintToString(text);
    EXPECT_EQ(again, escaped);
  }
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
