// kmeans.h — seeded k-means (k-means++ initialisation, Lloyd iterations) on the columns of a
// dim × n feature matrix, shared by the grasp-point samplers.
//
// Deterministic: the generator is splitmix64 from `seed`, assignment and the centre sums run in
// column order in double precision, so the same features, parameters and seed give the same
// labels on any machine and thread count. Pure; thread-safe.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace graspd {

struct KMeansParams {
  int clusters = 10;  // k; fewer when there are fewer columns
  int iterations = 30;
  std::uint64_t seed = 1;
};

struct KMeansResult {
  Eigen::MatrixXf centres;  // dim × k
  std::vector<int> labels;  // per column, in 0…k−1
};

// Throws std::invalid_argument on no columns, clusters < 1 or iterations < 1.
KMeansResult kmeans(const Eigen::MatrixXf& features, const KMeansParams& params);

// The column nearest each centre (squared distance, lowest index on ties).
std::vector<std::uint32_t> nearest_columns(const Eigen::MatrixXf& features,
                                           const Eigen::MatrixXf& centres);

}  // namespace graspd
