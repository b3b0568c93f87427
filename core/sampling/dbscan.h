// dbscan.h — density-based clustering of 3D points (Ester et al. 1996), as the authors' grasp
// point sampler uses it (scikit-learn's semantics: a point is a core point when at least
// min_points points, itself included, lie within eps_m of it).
//
// Neighbourhoods are |p − q| < eps_m (a RadiusGrid query). Clusters are numbered in the order of
// their lowest-index core point and expanded in index order, so labels are deterministic;
// a border point reachable from two clusters joins the one found first. Units: metres. Pure;
// thread-safe.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace graspd {

inline constexpr int kDbscanNoise = -1;

// One label per column: a cluster number from 0, or kDbscanNoise. Throws std::invalid_argument
// unless eps_m is positive and finite and min_points ≥ 1.
std::vector<int> dbscan(const Eigen::Matrix3Xf& points, float eps_m, int min_points);

}  // namespace graspd
