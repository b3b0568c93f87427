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
#include <vector>

#include "core/geometry/point_cloud.h"

namespace graspd {

// A field graspd does not use (rgb, intensity, labels…) but carries through unchanged: a PCD
// field, or a PLY vertex's scalar property (its type as the PCD type of the same size).
struct CloudField {
  std::string name;
  char type = 'F';                           // F float, I signed, U unsigned
  int size = 4;                              // bytes per element: 1, 2, 4 or 8
  int count = 1;                             // elements
  [[nodiscard]] std::size_t bytes() const {  // per point
    return static_cast<std::size_t>(size) * static_cast<std::size_t>(count);
  }
};

// The shape of the file a cloud was read from, so that a command can write the cloud back in
// it: the organisation (a Kinect frame's rows and columns) and the other fields' values.
struct CloudFileLayout {
  std::size_t width = 0, height = 1;  // organised when height > 1: width × height file points
  std::vector<CloudField> other_fields;
  // Little-endian values of other_fields for every file point (dropped ones too), point-major.
  std::string other_values;

  // A width × height image with no other fields (a camera's frame).
  static CloudFileLayout image(std::size_t width, std::size_t height) {
    CloudFileLayout layout;
    layout.width = width;
    layout.height = height;
    return layout;
  }
};

struct CloudLoadReport {
  std::size_t points_in_file = 0;
  std::size_t dropped_non_finite = 0;  // points whose x, y or z was NaN/Inf
  CloudFileLayout layout;
  bool file_has_normals = false;
  std::size_t missing_normals = 0;  // kept points whose stored normal is NaN (unknown, as in PCL)
  std::size_t invalid_normals = 0;  // kept points whose stored normal is infinite or not unit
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
// VIEWPOINT, in `layout`'s shape. Organised (height > 1), the file is a width × height image
// like a Kinect frame: point i goes to slot source_index[i], every other slot is NaN, and
// reading the file back restores the same source indices. The other fields' values are
// written for every slot, or for each point from its source index. Throws std::runtime_error
// on failure or a layout the cloud does not fit (a source index beyond it).
void write_point_cloud_pcd(const std::string& path, const PointCloud& cloud,
                           const CloudFileLayout& layout = {});

// Removes the field `name` from `layout` (with its values); false when it had none.
bool remove_field(CloudFileLayout& layout, const std::string& name);

}  // namespace graspd
