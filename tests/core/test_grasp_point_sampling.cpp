// Grasp points by clustering: determinism, spread over the surfaces, coverage, bad input.
#include <gtest/gtest.h>

#include <limits>

#include "core/sampling/grasp_point_sampling.h"
#include "synthetic_clouds.h"

namespace graspd {
namespace {

TEST(GraspPoints, DeterministicDistinctAndCoveringMoreWithMorePoints) {
  const PointCloud ball = test::sphere(5000, 0.05f);
  GraspPointParams params;
  params.count = 8;
  const auto a = sample_grasp_points(ball, params), b = sample_grasp_points(ball, params);
  EXPECT_EQ(a, b);
  EXPECT_EQ(a.size(), 8u);
  params.seed = 2;
  EXPECT_NE(sample_grasp_points(ball, params), a);
  const Coverage eight = grasp_point_coverage(ball, a);
  params.count = 32;
  const Coverage many = grasp_point_coverage(ball, sample_grasp_points(ball, params));
  EXPECT_LT(many.max_m, eight.max_m);
  EXPECT_LT(many.mean_m, eight.mean_m);
  EXPECT_LE(eight.p95_m, eight.max_m);
  // Eight clusters on a sphere of radius 5 cm leave no point much further than a quadrant.
  EXPECT_LT(eight.max_m, 0.06f);
}

// A point without a normal (NaN) gives no approach direction, so it is never a grasp point.
TEST(GraspPoints, PointsWithoutANormalAreNeverChosen) {
  PointCloud ball = test::sphere(2000, 0.05f);
  for (Eigen::Index i = 0; i < ball.normals.cols(); i += 2)
    ball.normals.col(i).setConstant(std::numeric_limits<float>::quiet_NaN());
  GraspPointParams params;
  params.count = 16;
  const auto chosen = sample_grasp_points(ball, params);
  EXPECT_EQ(chosen.size(), 16u);
  for (const auto i : chosen) EXPECT_EQ(i % 2, 1u) << i;
}

TEST(GraspPoints, EveryFaceOfABoxGetsAPoint) {
  // Two faces of a box seen by a camera: a top and a front, meeting at an edge. With normals in
  // the clustering, both faces are represented.
  PointCloud box = test::plane_grid(20, 0.002f);  // top: z = 0, normal +z
  PointCloud front = test::plane_grid(20, 0.002f);
  front.points.row(2) = front.points.row(1).array() * 0.5f - 0.02f;  // a face below the edge
  front.points.row(1).setConstant(-0.04f);
  front.normals.setZero();
  front.normals.row(1).setConstant(-1.0f);
  PointCloud both;
  both.points.resize(3, box.points.cols() + front.points.cols());
  both.points << box.points, front.points;
  both.normals.resize(3, both.points.cols());
  both.normals << box.normals, front.normals;
  GraspPointParams params;
  params.count = 4;
  const auto chosen = sample_grasp_points(both, params);
  int on_top = 0, on_front = 0;
  for (const auto i : chosen) (both.normals(2, i) > 0.5f ? on_top : on_front)++;
  EXPECT_GE(on_top, 1);
  EXPECT_GE(on_front, 1);
}

TEST(GraspPoints, BadInput) {
  PointCloud bare = test::plane_grid(3, 0.01f);
  bare.normals.resize(3, 0);
  EXPECT_THROW(sample_grasp_points(bare), std::invalid_argument);
  GraspPointParams zero;
  zero.count = 0;
  EXPECT_THROW(sample_grasp_points(test::plane_grid(3, 0.01f), zero), std::invalid_argument);
  GraspPointParams few;
  few.count = 100;  // more clusters than points: every point
  EXPECT_EQ(sample_grasp_points(test::plane_grid(1, 0.01f), few).size(), 9u);
}

}  // namespace
}  // namespace graspd
