// gaussian_smoothing.cpp — Gaussian-weighted neighbourhood mean of positions.
#include "core/filters/gaussian_smoothing.h"

#include <cmath>
#include <stdexcept>
#include <vector>

#include "core/common/parallel.h"
#include "core/search/radius_grid.h"

namespace graspd {

PointCloud gaussian_smooth(const PointCloud& cloud, const SmoothingParams& params, int threads) {
  if (cloud.empty()) throw std::invalid_argument("smoothing: the cloud is empty");
  if (!(params.sigma_m > 0.0f) || !std::isfinite(params.sigma_m))
    throw std::invalid_argument("smoothing: sigma must be a positive number of metres");
  if (!(params.radius_m > 0.0f) || !std::isfinite(params.radius_m))
    throw std::invalid_argument("smoothing: the radius must be a positive number of metres");

  const RadiusGrid grid(cloud.points, params.radius_m);
  PointCloud out;
  out.points.resize(3, cloud.points.cols());
  out.sensor_origin = cloud.sensor_origin;
  out.source_index = cloud.source_index;
  const double inv_two_sigma2 = 1.0 / (2.0 * double(params.sigma_m) * double(params.sigma_m));
  const auto n = static_cast<std::int64_t>(cloud.size());
#pragma omp parallel num_threads(resolve_thread_count(threads))
  {
    std::vector<std::uint32_t> neighbours;
#pragma omp for schedule(dynamic, 1024)
    for (std::int64_t i = 0; i < n; ++i) {
      const Eigen::Vector3f p = cloud.points.col(i);
      neighbours.clear();
      grid.radius_search(cloud.points, p, params.radius_m, neighbours);
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      double weight_sum = 0.0;
      for (const std::uint32_t j : neighbours) {
        const Eigen::Vector3d q = cloud.points.col(j).cast<double>();
        const double w = std::exp(-(q - p.cast<double>()).squaredNorm() * inv_two_sigma2);
        sum += w * q;
        weight_sum += w;
      }
      // The point itself is always a neighbour with weight 1, so weight_sum >= 1.
      out.points.col(i) = (sum / weight_sum).cast<float>();
    }
  }
  return out;
}

}  // namespace graspd
