// binary_number.cpp — one binary scalar of a PCD or PLY file, to and from a double.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>

#include "core/io/cloud_formats.h"

namespace graspd::cloud_formats {
namespace {

template <class T>
double as(const unsigned char* b) {
  T v;
  std::memcpy(&v, b, sizeof v);
  return static_cast<double>(v);
}

}  // namespace

double read_binary_number(const char* bytes, char kind, int size, bool swap) {
  if (size != 1 && size != 2 && size != 4 && size != 8)
    throw std::runtime_error("unsupported field size " + std::to_string(size));
  unsigned char b[8];
  std::memcpy(b, bytes, static_cast<std::size_t>(size));
  if (swap) std::reverse(b, b + size);
  switch (kind) {
    case 'F':
      if (size == 4) return as<float>(b);
      if (size == 8) return as<double>(b);
      break;
    case 'I':
      if (size == 1) return as<std::int8_t>(b);
      if (size == 2) return as<std::int16_t>(b);
      if (size == 4) return as<std::int32_t>(b);
      return as<std::int64_t>(b);
    case 'U':
      if (size == 1) return as<std::uint8_t>(b);
      if (size == 2) return as<std::uint16_t>(b);
      if (size == 4) return as<std::uint32_t>(b);
      return as<std::uint64_t>(b);
  }
  throw std::runtime_error("unsupported field type " + std::string(1, kind) + std::to_string(size));
}

void write_binary_number(double value, char kind, int size, char* out) {
  if (kind == 'F' && size == 4) {
    const auto v = static_cast<float>(value);
    std::memcpy(out, &v, 4);
    return;
  }
  if (kind == 'F' && size == 8) {
    std::memcpy(out, &value, 8);
    return;
  }
  if ((kind != 'I' && kind != 'U') || (size != 1 && size != 2 && size != 4 && size != 8))
    throw std::runtime_error("unsupported field type " + std::string(1, kind) +
                             std::to_string(size));
  write_integer_bits(!std::isfinite(value) ? 0
                     : kind == 'I' ? static_cast<std::uint64_t>(static_cast<std::int64_t>(value))
                                   : static_cast<std::uint64_t>(value < 0 ? 0 : value),
                     size, out);
}

void write_integer_bits(std::uint64_t bits, int size, char* out) {
  for (int b = 0; b < size; ++b) out[b] = static_cast<char>((bits >> (8 * b)) & 0xffu);
}

}  // namespace graspd::cloud_formats
