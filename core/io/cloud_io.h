// cloud_io.h — reading and writing point clouds (PCD ascii/binary/binary_compressed, PLY
// ascii/binary).
//
// Reading drops points whose position is NaN/Inf (organised Kinect frames mark missing depth
// that way) and records each kept point's original index in PointCloud::source_index. Normals
// (fields normal_x/normal_y/normal_z) are read when the file has them; the PCD VIEWPOINT
// becomes PointCloud::sensor_origin. All functions throw std::runtime_error with a message
// naming the file on any failure; they are thread-safe for distinct files.
#pragma once

#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/geometry/point_cloud.h"

namespace graspd {

struct CloudLoadReport {
  std::size_t points_in_file = 0;
  std::size_t dropped_non_finite = 0;  // points whose x, y or z was NaN/Inf
  bool file_has_normals = false;
  std::size_t invalid_normals = 0;  // kept points whose stored normal is NaN or not unit
};

// Thrown when a file's header declares more points than the caller allows; nothing has been
// allocated for them.
struct PointLimitExceeded : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Reads `path` by extension (.pcd or .ply). The header's point count is checked against
// `max_points` (PointLimitExceeded) and against the bytes the file really has before anything
// is allocated for the points, so a small file cannot claim billions of them. Throws
// std::runtime_error on an unreadable, malformed or empty file, or when no finite point
// remains.
PointCloud read_point_cloud(const std::string& path, CloudLoadReport* report = nullptr,
                            std::size_t max_points = std::numeric_limits<std::size_t>::max());

// Writes positions (and normals when present) as binary PCD with the sensor origin as
// VIEWPOINT. With `organised_width` > 0 the file is an organised width × (size / width) image
// like a Kinect frame: point i goes to slot source_index[i], every other slot is NaN, and
// reading the file back restores the same source indices. Throws on failure.
void write_point_cloud_pcd(const std::string& path, const PointCloud& cloud,
                           int organised_width = 0, int organised_height = 0);

}  // namespace graspd
