// point_cloud.h — the cloud every graspd algorithm works on.
//
// Positions and normals are plain 3 × n float matrices (column i is point i), in metres, in the
// frame the cloud was captured or modelled in (the "cloud frame"). Normals are unit length when
// present; an empty `normals` matrix means the cloud has none. As in PCL, a column of NaN marks
// a point whose normal is unknown (a degenerate neighbourhood): descriptors of that point are
// invalid (status invalid_normal) and it is no neighbour of others. A PointCloud is a value type
// with no internal synchronisation: share it read-only between threads, or copy it.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace graspd {

struct PointCloud {
  Eigen::Matrix3Xf points;   // metres, cloud frame
  Eigen::Matrix3Xf normals;  // unit vectors, same columns as `points`; empty when absent
  // Where the sensor was (cloud frame), e.g. a PCD VIEWPOINT; used to orient normals.
  std::optional<Eigen::Vector3f> sensor_origin;
  // Position of each point in the file it was read from (before invalid points were dropped),
  // so users can address points of organised clouds by their original index. Empty means the
  // identity mapping.
  std::vector<std::uint32_t> source_index;

  [[nodiscard]] std::size_t size() const { return static_cast<std::size_t>(points.cols()); }
  [[nodiscard]] bool empty() const { return points.cols() == 0; }
  [[nodiscard]] bool has_normals() const { return normals.cols() == points.cols() && !empty(); }
  // Original file index of point i.
  [[nodiscard]] std::uint32_t original_index(std::size_t i) const {
    return source_index.empty() ? static_cast<std::uint32_t>(i) : source_index[i];
  }
};

// True for a normal that marks "unknown" (any component NaN).
[[nodiscard]] inline bool normal_is_missing(const float* n) {
  return n[0] != n[0] || n[1] != n[1] || n[2] != n[2];
}

// Columns of `normals` that are neither missing (NaN) nor finite unit-ish vectors: an infinite
// component or |n| outside 0.5…1.5. Such a normal is an error in the data, not a gap.
std::size_t count_invalid_normals(const PointCloud& cloud);
// The first such column, or nullopt.
std::optional<std::size_t> first_invalid_normal(const PointCloud& cloud);
// "<who>: N points have infinite or non-unit normals, the first point F (file index I) with
// (x, y, z); NaN marks an unknown normal" — the one wording for refusing such a cloud.
std::string invalid_normals_message(std::string_view who, const PointCloud& cloud,
                                    std::size_t first);
// Columns of `normals` that are missing (NaN).
std::size_t count_missing_normals(const PointCloud& cloud);

// Index of the point with original file index `original`, or nullopt when that file point was
// dropped or never existed. O(log n) when source_index is sorted (it always is after loading).
std::optional<std::size_t> find_by_original_index(const PointCloud& cloud, std::uint32_t original);

}  // namespace graspd
