// point_cloud.cpp — small queries on PointCloud.
#include "core/geometry/point_cloud.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace graspd {

namespace {
bool normal_is_invalid(const PointCloud& cloud, Eigen::Index i) {
  if (normal_is_missing(cloud.normals.col(i).data())) return false;
  const float norm = cloud.normals.col(i).norm();
  return !std::isfinite(norm) || norm < 0.5f || norm > 1.5f;
}
}  // namespace

std::size_t count_invalid_normals(const PointCloud& cloud) {
  std::size_t invalid = 0;
  for (Eigen::Index i = 0; i < cloud.normals.cols(); ++i) invalid += normal_is_invalid(cloud, i);
  return invalid;
}

std::optional<std::size_t> first_invalid_normal(const PointCloud& cloud) {
  for (Eigen::Index i = 0; i < cloud.normals.cols(); ++i)
    if (normal_is_invalid(cloud, i)) return static_cast<std::size_t>(i);
  return std::nullopt;
}

std::string invalid_normals_message(std::string_view who, const PointCloud& cloud,
                                    std::size_t first) {
  const Eigen::Vector3f n = cloud.normals.col(static_cast<Eigen::Index>(first));
  std::ostringstream s;
  s << who << ": " << count_invalid_normals(cloud)
    << " points have infinite or non-unit normals, the first point " << first << " (file index "
    << cloud.original_index(first) << ") with (" << n.x() << ", " << n.y() << ", " << n.z()
    << "); a normal is unit length, or NaN to mark it unknown";
  return s.str();
}

std::size_t count_missing_normals(const PointCloud& cloud) {
  std::size_t missing = 0;
  for (Eigen::Index i = 0; i < cloud.normals.cols(); ++i)
    missing += normal_is_missing(cloud.normals.col(i).data());
  return missing;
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
