// fnv1a.h — the 64-bit FNV-1a hash, for content keys and digests that must be the same on every
// machine and run (std::hash promises neither). Not a cryptographic hash: it detects accidents
// (another configuration, a truncated file), not tampering.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

namespace graspd {

inline constexpr std::uint64_t kFnv1aOffset = 0xcbf29ce484222325ull;

inline std::uint64_t fnv1a(const void* data, std::size_t bytes, std::uint64_t hash = kFnv1aOffset) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < bytes; ++i) hash = (hash ^ p[i]) * 0x100000001b3ull;
  return hash;
}

inline std::uint64_t fnv1a(const std::string& text, std::uint64_t hash = kFnv1aOffset) {
  return fnv1a(text.data(), text.size(), hash);
}

// 16 lower-case hex digits.
inline std::string hex_digest(std::uint64_t hash) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash));
  return text;
}

}  // namespace graspd
