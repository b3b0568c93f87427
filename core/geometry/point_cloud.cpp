// point_cloud.cpp — small queries on PointCloud.
#include "core/geometry/point_cloud.h"

#include <algorithm>
#include <cmath>

namespace graspd {

std::size_t count_invalid_normals(const PointCloud& cloud) {
  std::size_t invalid = 0;
  for (Eigen::Index i = 0; i < cloud.normals.cols(); ++i) {
    const float norm = cloud.normals.col(i).norm();
    if (!std::isfinite(norm) || norm < 0.5f || norm > 1.5f) ++invalid;
  }
  return invalid;
}

std::optional<std::size_t> find_by_original_index(const PointCloud& cloud, std::uint32_t original) {
  if (cloud.source_index.empty()) {
    if (original < cloud.size()) return original;
    return std::nullopt;
  }
  const auto it = std::lower_bound(cloud.source_index.begin(), cloud.source_index.end(), original);
  if (it == cloud.source_index.end() || *it != original) return std::nullopt;
  return static_cast<std::size_t>(it - cloud.source_index.begin());
}

}  // namespace graspd
