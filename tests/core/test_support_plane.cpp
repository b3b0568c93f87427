// The support plane and the voxel thinning a frame planner uses: a box standing on a noisy
// table is found above the table whatever the table's tilt, the same for the same seed; a
// cloud with no dominant plane keeps every point; one point per occupied cube, a real one.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>
#include <set>

#include "core/filters/support_plane.h"
#include "core/sampling/voxel_sampling.h"
#include "synthetic_clouds.h"

namespace graspd {
namespace {

// A 60 × 60 cm table (z = 0, ±1 mm noise) with a 4 cm cube's top and sides above it, turned by
// `tilt` about x, seen from above. The cube's points are the last `cube` columns.
PointCloud table_with_cube(float tilt, std::size_t& cube) {
  std::mt19937 random(3);
  std::uniform_real_distribution<float> noise(-0.001f, 0.001f);
  std::vector<Eigen::Vector3f> points;
  for (float i = -60; i <= 60; ++i)
    for (float j = -60; j <= 60; ++j) points.emplace_back(0.005f * i, 0.005f * j, noise(random));
  const std::size_t table = points.size();
  for (float i = 0; i <= 20; ++i)
    for (float j = 0; j <= 20; ++j) {
      const float u = -0.02f + 0.002f * i, v = 0.002f * j;
      points.emplace_back(u, -0.02f + 0.002f * j, 0.04f);  // top
      points.emplace_back(u, -0.02f, 0.002f + v * 0.95f);  // a side facing the camera
    }
  cube = points.size() - table;
  PointCloud c;
  c.points.resize(3, static_cast<Eigen::Index>(points.size()));
  const Eigen::Matrix3f turn = Eigen::AngleAxisf(tilt, Eigen::Vector3f::UnitX()).toRotationMatrix();
  for (std::size_t k = 0; k < points.size(); ++k)
    c.points.col(static_cast<Eigen::Index>(k)) = turn * points[k];
  c.sensor_origin = turn * Eigen::Vector3f(-0.5f, 0.0f, 0.6f);
  return c;
}

TEST(SupportPlane, TheBoxStandsClearOfAnyTiltedTable) {
  for (const float tilt : {0.0f, 0.4f, -1.2f}) {
    std::size_t cube = 0;
    const PointCloud c = table_with_cube(tilt, cube);
    const SupportPlane plane = find_support_plane(c);
    ASSERT_TRUE(plane.found) << tilt;
    const Eigen::Vector3f up =
        Eigen::AngleAxisf(tilt, Eigen::Vector3f::UnitX()).toRotationMatrix().col(2);
    EXPECT_GT(plane.normal.dot(up), 0.999f) << tilt;  // toward the sensor: up
    EXPECT_NEAR(plane.offset_m, 0.0f, 0.001f) << tilt;
    // The table, and the cube's side where it stands within 5 mm of it.
    EXPECT_GE(plane.inliers, 121u * 121u) << tilt;
    EXPECT_LE(plane.inliers, 121u * 121u + 3u * 21u) << tilt;
    // Above it: the cube's points clear of the 1 cm clearance, no table point.
    const auto table = static_cast<std::uint32_t>(c.points.cols() - static_cast<long>(cube));
    for (const std::uint32_t k : plane.above) EXPECT_GE(k, table) << tilt;
    EXPECT_GT(plane.above.size(), cube * 3 / 4) << tilt;
    EXPECT_EQ(find_support_plane(c).above, plane.above) << "the same seed, the same points";
  }
}

TEST(SupportPlane, NoDominantPlaneKeepsEveryPointAndBadParametersAreRefused) {
  // A 20 cm ball: any 1 cm slab holds at most 2.5% of its surface.
  const PointCloud ball = test::sphere(2000, 0.2f);
  const SupportPlane none = find_support_plane(ball);
  EXPECT_FALSE(none.found);
  EXPECT_EQ(none.above.size(), 2000u);
  SupportPlaneParams bad;
  bad.inlier_distance_m = 0.0f;
  EXPECT_THROW(find_support_plane(ball, bad), std::invalid_argument);
  bad = {};
  bad.iterations = 0;
  EXPECT_THROW(find_support_plane(ball, bad), std::invalid_argument);
}

TEST(VoxelSampling, OneRealPointPerOccupiedCube) {
  // 41 × 41 points 1 mm apart, half a millimetre off the cube boundaries.
  PointCloud grid = test::plane_grid(20, 0.001f);
  grid.points.array().row(0) += 0.0005f;
  grid.points.array().row(1) += 0.0005f;
  std::vector<std::uint32_t> all(static_cast<std::size_t>(grid.points.cols()));
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<std::uint32_t>(i);
  const std::vector<std::uint32_t> kept = voxel_representatives(grid, all, 0.01f);
  // x and y from −1.95 cm to +2.05 cm cover 5 cubes each ([−0.02, −0.01), …, [0.02, 0.03)).
  EXPECT_EQ(kept.size(), 25u);
  EXPECT_TRUE(std::is_sorted(kept.begin(), kept.end()));
  std::set<std::pair<long, long>> cubes;
  for (const std::uint32_t k : kept)
    cubes.insert({std::lround(std::floor(grid.points(0, k) / 0.01f)),
                  std::lround(std::floor(grid.points(1, k) / 0.01f))});
  EXPECT_EQ(cubes.size(), 25u) << "one per cube";
  // Points 3 and 7 lie 2 mm either side of their mean: the first listed wins.
  EXPECT_EQ(voxel_representatives(grid, {7, 3}, 1.0f), std::vector<std::uint32_t>{7});
  EXPECT_THROW(voxel_representatives(grid, all, 0.0f), std::invalid_argument);
}

}  // namespace
}  // namespace graspd
