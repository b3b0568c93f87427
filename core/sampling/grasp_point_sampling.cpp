// grasp_point_sampling.cpp — k-means on position + weighted normal, and coverage.
#include "core/sampling/grasp_point_sampling.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/sampling/kmeans.h"

namespace graspd {

std::vector<std::uint32_t> sample_grasp_points(const PointCloud& cloud,
                                               const GraspPointParams& params) {
  if (!cloud.has_normals()) throw std::invalid_argument("grasp points: the cloud has no normals");
  if (params.count < 1) throw std::invalid_argument("grasp points: count must be at least 1");
  if (!(params.normal_weight_m >= 0.0f) || params.iterations < 1)
    throw std::invalid_argument("grasp points: the normal weight must be >= 0, iterations >= 1");
  // A point whose normal is unknown (NaN) gives no approach direction: it is never chosen.
  std::vector<std::uint32_t> with_normal;
  with_normal.reserve(cloud.size());
  for (std::uint32_t i = 0; i < cloud.size(); ++i)
    if (!normal_is_missing(cloud.normals.col(i).data())) with_normal.push_back(i);
  if (with_normal.empty()) return {};
  Eigen::MatrixXf features(6, static_cast<Eigen::Index>(with_normal.size()));
  features.topRows<3>() = cloud.points(Eigen::all, with_normal);
  features.bottomRows<3>() = params.normal_weight_m * cloud.normals(Eigen::all, with_normal);
  const KMeansResult clusters = kmeans(features, {params.count, params.iterations, params.seed});
  std::vector<std::uint32_t> chosen = nearest_columns(features, clusters.centres);
  for (std::uint32_t& c : chosen) c = with_normal[c];
  std::sort(chosen.begin(), chosen.end());
  chosen.erase(std::unique(chosen.begin(), chosen.end()), chosen.end());
  return chosen;
}

std::vector<GraspPoint> grasp_points_at(const PointCloud& cloud,
                                        const std::vector<std::uint32_t>& indices) {
  std::vector<GraspPoint> out;
  for (const std::uint32_t i : indices) {
    GraspPoint g;
    g.position = cloud.points.col(i);
    g.normal = cloud.normals.col(i);
    g.nearest = i;
    out.push_back(g);
  }
  return out;
}

Coverage grasp_point_coverage(const PointCloud& cloud, const std::vector<std::uint32_t>& points) {
  return grasp_point_coverage(cloud, grasp_points_at(cloud, points));
}

Coverage grasp_point_coverage(const PointCloud& cloud, const std::vector<GraspPoint>& points) {
  Coverage c;
  if (points.empty() || cloud.empty()) return c;
  std::vector<float> d(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    float best = std::numeric_limits<float>::max();
    for (const GraspPoint& g : points)
      best = std::min(best,
                      (cloud.points.col(static_cast<Eigen::Index>(i)) - g.position).squaredNorm());
    d[i] = std::sqrt(best);
  }
  double sum = 0.0;
  for (const float v : d) sum += v;
  c.mean_m = static_cast<float>(sum / static_cast<double>(d.size()));
  c.max_m = *std::max_element(d.begin(), d.end());
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() * 95 / 100),
                   d.end());
  c.p95_m = d[d.size() * 95 / 100];
  return c;
}

}  // namespace graspd
