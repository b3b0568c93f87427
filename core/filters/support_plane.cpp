// support_plane.cpp — see support_plane.h.
#include "core/filters/support_plane.h"

#include <Eigen/Eigenvalues>
#include <random>
#include <stdexcept>

namespace graspd {
namespace {

std::size_t count_inliers(const Eigen::Matrix3Xf& points, const Eigen::Vector3f& normal,
                          float offset, float distance) {
  std::size_t n = 0;
  for (Eigen::Index i = 0; i < points.cols(); ++i)
    n += std::abs(normal.dot(points.col(i)) - offset) <= distance;
  return n;
}

}  // namespace

SupportPlane find_support_plane(const PointCloud& cloud, const SupportPlaneParams& params) {
  if (!(params.inlier_distance_m > 0.0f) || !(params.clearance_m >= 0.0f) ||
      params.iterations < 1 || !(params.min_inlier_fraction >= 0.0f) ||
      !(params.min_inlier_fraction <= 1.0f))
    throw std::invalid_argument(
        "support plane: distances must be positive, iterations at least 1, the fraction in "
        "[0, 1]");
  std::vector<std::uint32_t> finite;
  for (Eigen::Index i = 0; i < cloud.points.cols(); ++i)
    if (cloud.points.col(i).allFinite()) finite.push_back(static_cast<std::uint32_t>(i));
  SupportPlane out;
  out.above = finite;
  if (finite.size() < 3) return out;
  const Eigen::Matrix3Xf points = cloud.points(Eigen::all, finite);

  std::mt19937_64 random(params.seed);
  std::size_t best = 0;
  Eigen::Vector3f best_normal = Eigen::Vector3f::UnitZ();
  float best_offset = 0.0f;
  for (int iteration = 0; iteration < params.iterations; ++iteration) {
    const auto pick = [&] { return static_cast<Eigen::Index>(random() % finite.size()); };
    const Eigen::Vector3f a = points.col(pick()), b = points.col(pick()), c = points.col(pick());
    Eigen::Vector3f normal = (b - a).cross(c - a);
    if (!(normal.norm() > 1e-9f)) continue;  // a degenerate triple
    normal.normalize();
    const float offset = normal.dot(a);
    const std::size_t inliers = count_inliers(points, normal, offset, params.inlier_distance_m);
    if (inliers > best) best = inliers, best_normal = normal, best_offset = offset;
  }
  if (best < 3 ||
      static_cast<double>(best) < params.min_inlier_fraction * static_cast<double>(finite.size()))
    return out;

  // Least squares over the inliers: the normal is the covariance's weakest direction.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  std::vector<Eigen::Index> inlier_columns;
  for (Eigen::Index i = 0; i < points.cols(); ++i)
    if (std::abs(best_normal.dot(points.col(i)) - best_offset) <= params.inlier_distance_m) {
      inlier_columns.push_back(i);
      mean += points.col(i).cast<double>();
    }
  mean /= static_cast<double>(inlier_columns.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const Eigen::Index i : inlier_columns) {
    const Eigen::Vector3d d = points.col(i).cast<double>() - mean;
    covariance += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  Eigen::Vector3f normal = solver.eigenvectors().col(0).cast<float>().normalized();
  // Toward the sensor: its recorded origin, else the frame's origin (a camera-frame cloud's).
  const Eigen::Vector3f sensor = cloud.sensor_origin.value_or(Eigen::Vector3f::Zero());
  if (normal.dot(sensor - mean.cast<float>()) < 0.0f) normal = -normal;
  out.found = true;
  out.normal = normal;
  out.offset_m = normal.dot(mean.cast<float>());
  out.inliers = count_inliers(points, out.normal, out.offset_m, params.inlier_distance_m);
  out.above.clear();
  for (std::size_t k = 0; k < finite.size(); ++k)
    if (out.normal.dot(points.col(static_cast<Eigen::Index>(k))) - out.offset_m >
        params.clearance_m)
      out.above.push_back(finite[k]);
  return out;
}

}  // namespace graspd
