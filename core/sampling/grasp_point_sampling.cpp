// grasp_point_sampling.cpp — seeded k-means++ / Lloyd iterations on position + weighted normal.
#include "core/sampling/grasp_point_sampling.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace graspd {
namespace {

using Feature = Eigen::Matrix<float, 6, 1>;

std::uint64_t next(std::uint64_t& state) {  // splitmix64
  state += 0x9e3779b97f4a7c15ull;
  std::uint64_t z = state;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}
double uniform(std::uint64_t& state) {
  return static_cast<double>(next(state) >> 11) / 9007199254740992.0;
}

}  // namespace

std::vector<std::uint32_t> sample_grasp_points(const PointCloud& cloud,
                                               const GraspPointParams& params) {
  if (!cloud.has_normals()) throw std::invalid_argument("grasp points: the cloud has no normals");
  if (params.count < 1) throw std::invalid_argument("grasp points: count must be at least 1");
  if (!(params.normal_weight_m >= 0.0f) || params.iterations < 1)
    throw std::invalid_argument("grasp points: the normal weight must be >= 0, iterations >= 1");
  const auto n = static_cast<Eigen::Index>(cloud.size());
  const auto k = static_cast<Eigen::Index>(
      std::min<std::size_t>(cloud.size(), static_cast<std::size_t>(params.count)));
  Eigen::Matrix<float, 6, Eigen::Dynamic> features(6, n);
  features.topRows<3>() = cloud.points;
  features.bottomRows<3>() = params.normal_weight_m * cloud.normals;

  // k-means++: each next centre drawn with probability proportional to the squared distance.
  std::uint64_t rng = params.seed;
  Eigen::Matrix<float, 6, Eigen::Dynamic> centres(6, k);
  centres.col(0) =
      features.col(static_cast<Eigen::Index>(next(rng) % static_cast<std::uint64_t>(n)));
  Eigen::VectorXd nearest =
      (features.colwise() - centres.col(0)).colwise().squaredNorm().cast<double>().transpose();
  for (Eigen::Index c = 1; c < k; ++c) {
    const double total = nearest.sum();
    Eigen::Index chosen = 0;
    if (total > 0.0) {
      double target = uniform(rng) * total;
      for (chosen = 0; chosen < n - 1 && target >= nearest[chosen]; ++chosen)
        target -= nearest[chosen];
    }
    centres.col(c) = features.col(chosen);
    nearest = nearest.cwiseMin(
        (features.colwise() - centres.col(c)).colwise().squaredNorm().cast<double>().transpose());
  }
  // Lloyd iterations (serial and in index order: sums are bit-reproducible).
  std::vector<Eigen::Index> label(static_cast<std::size_t>(n), 0);
  for (int it = 0; it < params.iterations; ++it) {
    bool changed = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      Eigen::Index best = 0;
      (centres.colwise() - features.col(i)).colwise().squaredNorm().minCoeff(&best);
      changed |= label[static_cast<std::size_t>(i)] != best;
      label[static_cast<std::size_t>(i)] = best;
    }
    Eigen::Matrix<double, 6, Eigen::Dynamic> sums =
        Eigen::Matrix<double, 6, Eigen::Dynamic>::Zero(6, k);
    Eigen::VectorXd counts = Eigen::VectorXd::Zero(k);
    for (Eigen::Index i = 0; i < n; ++i) {
      sums.col(label[static_cast<std::size_t>(i)]) += features.col(i).cast<double>();
      counts[label[static_cast<std::size_t>(i)]] += 1.0;
    }
    for (Eigen::Index c = 0; c < k; ++c)
      if (counts[c] > 0) centres.col(c) = (sums.col(c) / counts[c]).cast<float>();
    if (!changed && it > 0) break;
  }
  std::vector<std::uint32_t> chosen;
  for (Eigen::Index c = 0; c < k; ++c) {
    Eigen::Index best = 0;
    (features.colwise() - centres.col(c)).colwise().squaredNorm().minCoeff(&best);
    chosen.push_back(static_cast<std::uint32_t>(best));
  }
  std::sort(chosen.begin(), chosen.end());
  chosen.erase(std::unique(chosen.begin(), chosen.end()), chosen.end());
  return chosen;
}

Coverage grasp_point_coverage(const PointCloud& cloud, const std::vector<std::uint32_t>& points) {
  Coverage c;
  if (points.empty() || cloud.empty()) return c;
  std::vector<float> d(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    float best = std::numeric_limits<float>::max();
    for (const std::uint32_t g : points)
      best = std::min(
          best,
          (cloud.points.col(static_cast<Eigen::Index>(i)) - cloud.points.col(g)).squaredNorm());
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
