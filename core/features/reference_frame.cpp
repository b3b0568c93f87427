// reference_frame.cpp — tangent-plane frames and the repeatable local reference axis.
#include "core/features/reference_frame.h"

#include <Eigen/Geometry>

#include <Eigen/Eigenvalues>
#include <cmath>

namespace graspd {

DescriptorStatus tangent_frame(const Eigen::Vector3f& normal, const Eigen::Vector3f& axis,
                               TangentFrame& frame) {
  const Eigen::Vector3f projected = axis - axis.dot(normal) * normal;
  const float length = projected.norm();
  if (!(length > 1e-6f * axis.norm())) return DescriptorStatus::degenerate_frame;
  frame.e1 = projected / length;
  frame.e2 = normal.cross(frame.e1);
  return DescriptorStatus::ok;
}

TangentFrame arbitrary_tangent_frame(const Eigen::Vector3f& normal) {
  // The cloud axis least aligned with the normal is always far from parallel to it.
  Eigen::Index least = 0;
  normal.cwiseAbs().minCoeff(&least);
  TangentFrame frame{};
  tangent_frame(normal, Eigen::Vector3f::Unit(least), frame);
  return frame;
}

DescriptorStatus lrf_axis(std::span<const float> dx, std::span<const float> dy,
                          std::span<const float> dz, float radius_m, const FrameParams& params,
                          Eigen::Vector3f& axis) {
  const std::size_t n = dx.size();
  std::size_t non_target = 0;
  for (std::size_t k = 0; k < n; ++k)
    if (dx[k] != 0.0f || dy[k] != 0.0f || dz[k] != 0.0f) ++non_target;
  if (non_target < 3) return DescriptorStatus::too_few_neighbours;

  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  double weight_sum = 0.0;
  auto weight_of = [&](std::size_t k) {
    if (!params.lrf_distance_weighted) return 1.0;
    const double d =
        std::sqrt(double(dx[k]) * dx[k] + double(dy[k]) * dy[k] + double(dz[k]) * dz[k]);
    return std::max(0.0, double(radius_m) - d);
  };
  for (std::size_t k = 0; k < n; ++k) {
    const double w = weight_of(k);
    mean += w * Eigen::Vector3d(dx[k], dy[k], dz[k]);
    weight_sum += w;
  }
  if (!(weight_sum > 0.0)) return DescriptorStatus::too_few_neighbours;
  mean /= weight_sum;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Vector3d d = Eigen::Vector3d(dx[k], dy[k], dz[k]) - mean;
    cov.noalias() += weight_of(k) * d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(cov);
  const Eigen::Vector3d eigenvalues = solver.eigenvalues();  // ascending
  if (!(eigenvalues[2] > 0.0) ||
      eigenvalues[2] - eigenvalues[1] < double(params.lrf_min_anisotropy) * eigenvalues[2])
    return DescriptorStatus::degenerate_frame;
  Eigen::Vector3d principal = solver.eigenvectors().col(2);

  // Sign: most neighbours on the positive side; ties broken by the sum of projections.
  std::ptrdiff_t balance = 0;
  double projection_sum = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double t = principal.dot(Eigen::Vector3d(dx[k], dy[k], dz[k]));
    balance += (t > 0.0) - (t < 0.0);
    projection_sum += t;
  }
  if (balance < 0 || (balance == 0 && projection_sum < 0.0)) principal = -principal;
  axis = principal.cast<float>();
  return DescriptorStatus::ok;
}

}  // namespace graspd
