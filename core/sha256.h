#pragma once
// SHA-256 (FIPS 180-4) of a byte string, as lowercase hex: the digest `sha256sum` prints.
//
// Written here rather than taken from OpenSSL: the project hashes a few kilobytes per run
// (parameter files, resolved configurations), and linking libcrypto for that cost every command
// the library's load and initialization at start-up. The algorithm is small, fixed by the
// standard and checked against its test vectors (tests/core/sha256_test.cc) and `sha256sum`.

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

namespace heliadapt {

/// The 32-byte SHA-256 digest of `bytes` (FIPS 180-4, sec. 6.2).
std::array<std::uint8_t, 32> Sha256(std::string_view bytes);

/// Sha256(bytes) as 64 lowercase hex digits.
std::string Sha256Hex(std::string_view bytes);

}  // namespace heliadapt
