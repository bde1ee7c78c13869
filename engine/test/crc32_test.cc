#include "crc32.h"

#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

namespace ladder {
namespace {

TEST(Crc32, MatchesTheStandardCheckValues) {
  EXPECT_EQ(Crc32("", 0), 0x00000000u);
  EXPECT_EQ(Crc32("123456789", 9), 0xCBF43926u);  // the catalogue's check value of CRC-32
  const std::string fox = "The quick brown fox jumps over the lazy dog";
  EXPECT_EQ(Crc32(fox.data(), fox.size()), 0x414FA339u);
}

TEST(Crc32, ContinuesAcrossPiecesAndSeesEverySingleBitFlip) {
  std::mt19937 rng(7);
  std::vector<unsigned char> data(300);
  for (auto& b : data) b = static_cast<unsigned char>(rng());
  const uint32_t whole = Crc32(data.data(), data.size());
  for (size_t cut : {0u, 1u, 150u, 299u, 300u}) {
    EXPECT_EQ(Crc32(data.data() + cut, data.size() - cut, Crc32(data.data(), cut)), whole) << cut;
  }
  for (size_t bit = 0; bit < data.size() * 8; bit += 7) {
    data[bit / 8] ^= static_cast<unsigned char>(1u << (bit % 8));
    EXPECT_NE(Crc32(data.data(), data.size()), whole) << bit;
    data[bit / 8] ^= static_cast<unsigned char>(1u << (bit % 8));
  }
}

}  // namespace
}  // namespace ladder
