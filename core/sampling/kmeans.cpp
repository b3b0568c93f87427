// kmeans.cpp — see kmeans.h.
#include "core/sampling/kmeans.h"

#include <stdexcept>

namespace graspd {
namespace {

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

KMeansResult kmeans(const Eigen::MatrixXf& features, const KMeansParams& params) {
  const Eigen::Index n = features.cols();
  if (n == 0) throw std::invalid_argument("k-means: no data");
  if (params.clusters < 1 || params.iterations < 1)
    throw std::invalid_argument("k-means: clusters and iterations must be at least 1");
  const Eigen::Index k = std::min<Eigen::Index>(n, params.clusters);

  // k-means++: each next centre drawn with probability proportional to the squared distance.
  std::uint64_t rng = params.seed;
  KMeansResult out;
  out.centres.resize(features.rows(), k);
  out.centres.col(0) =
      features.col(static_cast<Eigen::Index>(next(rng) % static_cast<std::uint64_t>(n)));
  Eigen::VectorXd nearest =
      (features.colwise() - out.centres.col(0)).colwise().squaredNorm().cast<double>().transpose();
  for (Eigen::Index c = 1; c < k; ++c) {
    const double total = nearest.sum();
    Eigen::Index chosen = 0;
    if (total > 0.0) {
      double target = uniform(rng) * total;
      for (chosen = 0; chosen < n - 1 && target >= nearest[chosen]; ++chosen)
        target -= nearest[chosen];
    }
    out.centres.col(c) = features.col(chosen);
    nearest = nearest.cwiseMin((features.colwise() - out.centres.col(c))
                                   .colwise()
                                   .squaredNorm()
                                   .cast<double>()
                                   .transpose());
  }
  // Lloyd iterations (serial and in column order: sums are bit-reproducible).
  out.labels.assign(static_cast<std::size_t>(n), 0);
  for (int it = 0; it < params.iterations; ++it) {
    bool changed = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      Eigen::Index best = 0;
      (out.centres.colwise() - features.col(i)).colwise().squaredNorm().minCoeff(&best);
      changed |= out.labels[static_cast<std::size_t>(i)] != best;
      out.labels[static_cast<std::size_t>(i)] = static_cast<int>(best);
    }
    Eigen::MatrixXd sums = Eigen::MatrixXd::Zero(features.rows(), k);
    Eigen::VectorXd counts = Eigen::VectorXd::Zero(k);
    for (Eigen::Index i = 0; i < n; ++i) {
      sums.col(out.labels[static_cast<std::size_t>(i)]) += features.col(i).cast<double>();
      counts[out.labels[static_cast<std::size_t>(i)]] += 1.0;
    }
    for (Eigen::Index c = 0; c < k; ++c)
      if (counts[c] > 0) out.centres.col(c) = (sums.col(c) / counts[c]).cast<float>();
    if (!changed && it > 0) break;
  }
  return out;
}

std::vector<std::uint32_t> nearest_columns(const Eigen::MatrixXf& features,
                                           const Eigen::MatrixXf& centres) {
  std::vector<std::uint32_t> chosen;
  for (Eigen::Index c = 0; c < centres.cols(); ++c) {
    Eigen::Index best = 0;
    (features.colwise() - centres.col(c)).colwise().squaredNorm().minCoeff(&best);
    chosen.push_back(static_cast<std::uint32_t>(best));
  }
  return chosen;
}

}  // namespace graspd
