// voxel_sampling.cpp — see voxel_sampling.h.
#include "core/sampling/voxel_sampling.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <tuple>

namespace graspd {

std::vector<std::uint32_t> voxel_representatives(const PointCloud& cloud,
                                                 const std::vector<std::uint32_t>& among,
                                                 float spacing_m) {
  if (!(spacing_m > 0.0f))
    throw std::invalid_argument("voxel sampling: the spacing must be positive");
  using Key = std::tuple<std::int64_t, std::int64_t, std::int64_t>;
  std::map<Key, std::vector<std::uint32_t>> cubes;
  for (const std::uint32_t column : among) {
    const Eigen::Vector3f p = cloud.points.col(column);
    cubes[{static_cast<std::int64_t>(std::floor(p.x() / spacing_m)),
           static_cast<std::int64_t>(std::floor(p.y() / spacing_m)),
           static_cast<std::int64_t>(std::floor(p.z() / spacing_m))}]
        .push_back(column);
  }
  std::vector<std::uint32_t> out;
  out.reserve(cubes.size());
  for (const auto& [key, members] : cubes) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const std::uint32_t m : members) mean += cloud.points.col(m).cast<double>();
    mean /= static_cast<double>(members.size());
    std::uint32_t nearest = members.front();
    double nearest_d = INFINITY;
    for (const std::uint32_t m : members) {
      const double d = (cloud.points.col(m).cast<double>() - mean).squaredNorm();
      if (d < nearest_d) nearest = m, nearest_d = d;  // strictly: ties keep the first listed
    }
    out.push_back(nearest);
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace graspd
