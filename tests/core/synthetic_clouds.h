// synthetic_clouds.h — analytic test shapes with exact normals, shared by the core tests.
#pragma once

#include <cmath>

#include "core/geometry/point_cloud.h"

namespace graspd::test {

// Square grid in the z = 0 plane, spacing `step`, (2·half + 1)² points, normals +z.
inline PointCloud plane_grid(int half, float step) {
  PointCloud c;
  const int side = 2 * half + 1;
  c.points.resize(3, side * side);
  c.normals.resize(3, side * side);
  int k = 0;
  for (int i = -half; i <= half; ++i)
    for (int j = -half; j <= half; ++j, ++k) {
      c.points.col(k) << static_cast<float>(i) * step, static_cast<float>(j) * step, 0.0f;
      c.normals.col(k) << 0.0f, 0.0f, 1.0f;
    }
  return c;
}

// Fibonacci sphere of radius R centred at the origin; normals outward (or inward).
inline PointCloud sphere(int points, float radius, bool inward = false) {
  PointCloud c;
  c.points.resize(3, points);
  c.normals.resize(3, points);
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < points; ++i) {
    const double y = 1.0 - 2.0 * (i + 0.5) / points;
    const double r = std::sqrt(1.0 - y * y);
    const double phi = golden * i;
    const Eigen::Vector3d n(std::cos(phi) * r, y, std::sin(phi) * r);
    c.points.col(i) = (radius * n).cast<float>();
    c.normals.col(i) = (inward ? -n : n).cast<float>();
  }
  return c;
}

// Cylinder of radius R around the y axis, |y| ≤ half_length; normals outward.
inline PointCloud cylinder_y(float radius, float half_length, int around, int along) {
  PointCloud c;
  c.points.resize(3, around * along);
  c.normals.resize(3, around * along);
  int k = 0;
  for (int a = 0; a < around; ++a)
    for (int l = 0; l < along; ++l, ++k) {
      const double t = 2.0 * M_PI * a / around;
      const double y = -half_length + 2.0 * half_length * l / (along - 1);
      c.normals.col(k) << static_cast<float>(std::cos(t)), 0.0f, static_cast<float>(std::sin(t));
      c.points.col(k) << static_cast<float>(radius * std::cos(t)), static_cast<float>(y),
          static_cast<float>(radius * std::sin(t));
    }
  return c;
}

// Index of the cloud point closest to `target`.
inline std::uint32_t closest_point(const PointCloud& c, const Eigen::Vector3f& target) {
  Eigen::Index best = 0;
  (c.points.colwise() - target).colwise().squaredNorm().minCoeff(&best);
  return static_cast<std::uint32_t>(best);
}

}  // namespace graspd::test
