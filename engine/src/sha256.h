// SHA-256 (FIPS 180-4) of bytes and files, for the provenance of configs and plugin libraries.
#ifndef LADDER_ENGINE_SHA256_H_
#define LADDER_ENGINE_SHA256_H_

#include <string>
#include <string_view>

namespace ladder {

/// Lower-case hex digest of `data`.
std::string Sha256Hex(std::string_view data);
/// Lower-case hex digest of a file's bytes. @throws RuntimeFailure if it cannot be read.
std::string Sha256OfFile(const std::string& path);

}  // namespace ladder

#endif  // LADDER_ENGINE_SHA256_H_
