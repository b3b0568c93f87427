// sha256.h — SHA-256 (FIPS 180-4), for digests that must detect tampering, not only accidents:
// a model file in a report folder is verified against the digest the store kept when the job
// wrote it (fnv1a.h is the cheap hash for content keys). Pure; thread-safe.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace graspd {

// The 32-byte digest of `bytes`.
std::array<std::uint8_t, 32> sha256(std::string_view bytes);

// The same as 64 lower-case hex digits.
std::string sha256_hex(std::string_view bytes);

}  // namespace graspd
