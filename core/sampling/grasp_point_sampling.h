// grasp_point_sampling.h — choosing grasp points on a sensed surface by unsupervised
// clustering (paper Section 6.1, DESIGN §3.5), and measuring how well they cover it.
//
// Points are clustered by k-means on (position, normal_weight_m · normal), so that surfaces
// facing different ways fall in different clusters even where they meet; the grasp point of
// a cluster is the cloud point nearest its centre (a real point, with its real normal).
// Initialisation is k-means++ from a seeded generator: the same cloud, parameters and seed
// give the same points on any machine and thread count. Units: metres.
#pragma once

#include <cstdint>
#include <vector>

#include "core/geometry/point_cloud.h"

namespace graspd {

struct GraspPointParams {
  int count = 10;                 // clusters, i.e. grasp points
  float normal_weight_m = 0.05f;  // how far apart two opposite normals count as being
  int iterations = 30;
  std::uint64_t seed = 1;
};

struct Coverage {
  float max_m = 0.0f;  // distance from the worst-covered surface point to its grasp point
  float mean_m = 0.0f;
  float p95_m = 0.0f;
};

// Indices into `cloud` of the chosen points (sorted, distinct; fewer than `count` when the
// cloud has fewer points). Throws std::invalid_argument on a cloud without normals, count < 1
// or a negative weight.
std::vector<std::uint32_t> sample_grasp_points(const PointCloud& cloud,
                                               const GraspPointParams& params = {});

// Distances from every cloud point to its nearest grasp point.
Coverage grasp_point_coverage(const PointCloud& cloud, const std::vector<std::uint32_t>& points);

}  // namespace graspd
