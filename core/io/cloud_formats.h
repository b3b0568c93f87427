// cloud_formats.h — decoders for the point-cloud file formats (private to core/io).
//
// Each decoder turns a file's bytes into the 3 × n position and normal matrices a PointCloud
// holds (decoded in place, so a frame is not copied once more); cloud_io.cpp then drops
// invalid points and builds the PointCloud. Decoders throw std::runtime_error with a
// message that says what is wrong with the file (the caller prefixes the path).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/io/cloud_io.h"

namespace graspd::cloud_formats {

struct DecodedColumns {
  std::size_t points = 0;
  std::size_t width = 0, height = 1;  // PCD WIDTH and HEIGHT (PLY: 0 and 1)
  Eigen::Matrix3Xf positions;         // 3 × points, always present
  Eigen::Matrix3Xf normals;           // 3 × points, or empty when the file has no normal_x/y/z
  std::optional<Eigen::Vector3f> sensor_origin;  // PCD VIEWPOINT translation
  // PCD fields other than those above, in file order, and their values: point-major records
  // of other_record_bytes(other_fields) bytes, little-endian, for every point of the file.
  std::vector<CloudField> other_fields;
  std::string other_values;
};

std::size_t other_record_bytes(const std::vector<CloudField>& fields);

// One binary number of a file: kind 'F' (float), 'I' (signed) or 'U' (unsigned), size 1, 2,
// 4 or 8 bytes, little-endian unless `swap`. Throws std::runtime_error on other kinds/sizes.
double read_binary_number(const char* bytes, char kind, int size, bool swap = false);
// The inverse: `value` stored little-endian as kind/size at `out` (integers truncated toward
// zero and wrapped to the size). Throws std::runtime_error on other kinds/sizes.
void write_binary_number(double value, char kind, int size, char* out);
// An integer's low `size` bytes, little-endian two's complement, at `out`.
void write_integer_bits(std::uint64_t bits, int size, char* out);

// Both decoders check the header's point count against `max_points` (PointLimitExceeded) and
// against the least number of bytes that many points need before allocating any column.
// PCD v0.5–0.7: DATA ascii, binary or binary_compressed (LZF).
DecodedColumns decode_pcd(std::string_view bytes,
                          std::size_t max_points = std::numeric_limits<std::size_t>::max());
// PLY 1.0: ascii, binary_little_endian, binary_big_endian; the "vertex" element's x, y, z and
// nx, ny, nz (or normal_x, …) properties.
DecodedColumns decode_ply(std::string_view bytes,
                          std::size_t max_points = std::numeric_limits<std::size_t>::max());

// Throws PointLimitExceeded when `points` > `max_points`, and std::runtime_error when
// `points` records of at least `min_record_bytes` each cannot fit in `available_bytes`.
void check_declared_points(std::size_t points, std::size_t max_points, std::size_t min_record_bytes,
                           std::size_t available_bytes);

// Binary PCD with positions, normals when given (empty matrix: none), the other fields'
// values (point-major, as DecodedColumns holds them) and VIEWPOINT, as a width × height image
// (height 1: unorganised). Throws std::logic_error when width × height or the other values do
// not match the points.
std::string encode_pcd(const Eigen::Matrix3Xf& points, const Eigen::Matrix3Xf& normals,
                       const Eigen::Vector3f& sensor_origin, std::size_t width, std::size_t height,
                       const std::vector<CloudField>& other_fields = {},
                       std::string_view other_values = {});

}  // namespace graspd::cloud_formats
