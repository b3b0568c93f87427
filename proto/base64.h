// base64.h — bulk numbers on the wire: standard base64 (RFC 4648, with padding) of
// little-endian float32 arrays, about 5.3 characters per float against ~19 for JSON numbers.
// Pure functions, thread-safe.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace graspd::proto {

std::string base64_encode(std::span<const std::uint8_t> bytes);
// Throws std::invalid_argument on characters outside the alphabet or a bad length/padding.
std::vector<std::uint8_t> base64_decode(std::string_view text);

std::string encode_float32(std::span<const float> values);
// Throws std::invalid_argument when the decoded length is not a multiple of 4 bytes.
std::vector<float> decode_float32(std::string_view text);

}  // namespace graspd::proto
