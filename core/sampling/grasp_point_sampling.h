// grasp_point_sampling.h — choosing grasp points on a sensed surface by unsupervised
// clustering (paper Section 6.1), and measuring how well they cover it. This file holds the
// simple sampler; label_grasp_points.h holds the authors' (label classes, then DBSCAN).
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

// A grasp point: where the gripper aims and the surface normal it approaches against.
struct GraspPoint {
  Eigen::Vector3f position = Eigen::Vector3f::Zero();  // cloud frame, metres
  Eigen::Vector3f normal = Eigen::Vector3f::UnitZ();   // unit, outward (toward the sensor)
  std::uint32_t nearest = 0;  // the cloud point nearest `position` (itself for k-means points)
  int label_class = -1;       // the label class it was clustered in; -1 without classes
  std::uint32_t members = 1;  // cloud points its cluster holds
};

struct Coverage {
  float max_m = 0.0f;  // distance from the worst-covered surface point to its grasp point
  float mean_m = 0.0f;
  float p95_m = 0.0f;
};

// Indices into `cloud` of the chosen points (sorted, distinct; fewer than `count` when the
// cloud has fewer points; points with a NaN normal are never chosen). Throws
// std::invalid_argument on a cloud without normals, count < 1 or a negative weight.
std::vector<std::uint32_t> sample_grasp_points(const PointCloud& cloud,
                                               const GraspPointParams& params = {});

// The cloud points `indices` as grasp points (their own positions and normals).
std::vector<GraspPoint> grasp_points_at(const PointCloud& cloud,
                                        const std::vector<std::uint32_t>& indices);

// Distances from every cloud point to its nearest grasp point.
Coverage grasp_point_coverage(const PointCloud& cloud, const std::vector<GraspPoint>& points);
Coverage grasp_point_coverage(const PointCloud& cloud, const std::vector<std::uint32_t>& points);

}  // namespace graspd
