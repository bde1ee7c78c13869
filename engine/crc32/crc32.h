// CRC-32 (ISO-HDLC: polynomial 0xEDB88320 reflected, initial and final XOR 0xFFFFFFFF), the one
// of PNG, zlib and Ethernet. Used by the PNG writer of the reports and the robot link's frames.
#ifndef LADDER_ENGINE_CRC32_H_
#define LADDER_ENGINE_CRC32_H_

#include <cstddef>
#include <cstdint>

namespace ladder {

/// CRC-32 of `n` bytes; `crc` continues an earlier value (Crc32(b, Crc32(a)) = CRC of a then b).
uint32_t Crc32(const void* data, size_t n, uint32_t crc = 0);

}  // namespace ladder

#endif  // LADDER_ENGINE_CRC32_H_
