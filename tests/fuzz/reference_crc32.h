// CRC-32 (ISO-HDLC, the one of zlib and PNG: reflected polynomial 0xEDB88320, initial value and
// final XOR 0xFFFFFFFF), bit by bit. The fuzz target's model of the protocol and the corpus
// generator use it instead of engine/crc32/crc32.cc, so that they do not take the CRC the code
// under test computes on trust (check value: 0xCBF43926 for "123456789").
#ifndef LADDER_TESTS_FUZZ_REFERENCE_CRC32_H_
#define LADDER_TESTS_FUZZ_REFERENCE_CRC32_H_

#include <cstddef>
#include <cstdint>

namespace ladder::fuzz {

inline uint32_t ReferenceCrc32(const uint8_t* data, size_t n) {
  uint32_t crc = 0xFFFFFFFFu;
  for (size_t i = 0; i < n; ++i) {
    crc ^= data[i];
    for (int bit = 0; bit < 8; ++bit) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return crc ^ 0xFFFFFFFFu;
}

}  // namespace ladder::fuzz

#endif  // LADDER_TESTS_FUZZ_REFERENCE_CRC32_H_
