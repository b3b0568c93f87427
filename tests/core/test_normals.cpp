// Normal estimation and Gaussian smoothing.
#include <gtest/gtest.h>

#include <random>

#include "core/features/normals.h"
#include "core/filters/gaussian_smoothing.h"
#include "synthetic_clouds.h"

namespace graspd {
namespace {

TEST(Normals, PlaneNormalsFaceTheSensor) {
  PointCloud plane = test::plane_grid(20, 0.002f);
  plane.normals.resize(3, 0);
  plane.sensor_origin = Eigen::Vector3f(0.0f, 0.0f, -1.0f);  // below the plane
  NormalReport report;
  estimate_normals(plane, {}, 2, &report);
  EXPECT_EQ(report.degenerate, 0u);
  for (Eigen::Index i = 0; i < plane.normals.cols(); ++i)
    EXPECT_NEAR(plane.normals(2, i), -1.0f, 1e-5f);
}

TEST(Normals, SphereNormalsPointOutwardWithoutASensor) {
  PointCloud ball = test::sphere(4000, 0.05f);
  const Eigen::Matrix3Xf truth = ball.normals;
  NormalParams params;
  params.orientation = NormalOrientation::outward;
  params.radius_m = 0.008f;  // radius mode
  estimate_normals(ball, params, 2);
  for (Eigen::Index i = 0; i < truth.cols(); ++i)
    EXPECT_GT(ball.normals.col(i).dot(truth.col(i)), 0.995f) << i;
}

// As in PCL: a neighbourhood that spans no plane gives a NaN normal, counted, never an invented
// one (the descriptors of such a point are then invalid_normal).
TEST(Normals, DegenerateNeighbourhoodsGetNaNNormals) {
  PointCloud c;
  c.points.resize(3, 2);
  c.points << 0, 1, 0, 0, 0, 0;
  NormalReport report;
  estimate_normals(c, {}, 1, &report);
  EXPECT_EQ(report.degenerate, 2u);
  EXPECT_TRUE(c.normals.array().isNaN().all());
  EXPECT_EQ(count_missing_normals(c), 2u);
  EXPECT_EQ(count_invalid_normals(c), 0u);

  // A plane with a stack of 12 copies of one far point (a UV sphere's pole has such stacks):
  // the stack's 10 nearest neighbours are all one position, the plane is unaffected.
  PointCloud plane = test::plane_grid(10, 0.002f);
  plane.normals.resize(3, 0);
  const Eigen::Index grid = plane.points.cols();
  plane.points.conservativeResize(3, grid + 12);
  for (Eigen::Index i = grid; i < grid + 12; ++i) plane.points.col(i) << 1.0f, 1.0f, 1.0f;
  estimate_normals(plane, {}, 2, &report);
  EXPECT_EQ(report.degenerate, 12u);
  EXPECT_TRUE(plane.normals.leftCols(grid).allFinite());
  EXPECT_TRUE(plane.normals.rightCols(12).array().isNaN().all());
}

TEST(Normals, ThreadCountDoesNotChangeTheResult) {
  PointCloud a = test::sphere(5000, 0.05f), b = a;
  estimate_normals(a, {}, 1);
  estimate_normals(b, {}, 2);
  EXPECT_EQ(a.normals, b.normals);
}

TEST(Normals, BadParametersAreRejected) {
  PointCloud plane = test::plane_grid(3, 0.01f);
  NormalParams k2;
  k2.k_neighbours = 2;
  EXPECT_THROW(estimate_normals(plane, k2), std::invalid_argument);
  NormalParams negative;
  negative.radius_m = -0.1f;
  EXPECT_THROW(estimate_normals(plane, negative), std::invalid_argument);
  NormalParams sensor;
  sensor.orientation = NormalOrientation::toward_sensor;
  EXPECT_THROW(estimate_normals(plane, sensor), std::invalid_argument);  // no sensor origin
  PointCloud empty;
  EXPECT_THROW(estimate_normals(empty), std::invalid_argument);
}

TEST(Smoothing, ReducesNoiseAndImprovesNormals) {
  PointCloud noisy = test::plane_grid(40, 0.002f);
  std::mt19937 rng(3);
  std::normal_distribution<float> noise(0.0f, 0.0008f);
  for (Eigen::Index i = 0; i < noisy.points.cols(); ++i) noisy.points(2, i) = noise(rng);
  noisy.sensor_origin = Eigen::Vector3f(0, 0, 1);
  PointCloud smooth = gaussian_smooth(noisy, {0.004f, 0.008f}, 2);
  EXPECT_EQ(smooth.normals.cols(), 0);  // stale normals are dropped
  EXPECT_LT(smooth.points.row(2).cwiseAbs().mean(), 0.3f * noisy.points.row(2).cwiseAbs().mean());
  estimate_normals(noisy);
  estimate_normals(smooth);
  // The normals' mean deviation from +z (1 − cos) shrinks several-fold (paper Fig. 4).
  EXPECT_LT(1.0f - smooth.normals.row(2).mean(), 0.3f * (1.0f - noisy.normals.row(2).mean()));
}

TEST(Smoothing, BadParametersAreRejected) {
  const PointCloud plane = test::plane_grid(3, 0.01f);
  EXPECT_THROW(gaussian_smooth(plane, {0.0f, 0.01f}), std::invalid_argument);
  EXPECT_THROW(gaussian_smooth(plane, {0.01f, -1.0f}), std::invalid_argument);
}

}  // namespace
}  // namespace graspd
