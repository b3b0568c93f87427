// RadiusGrid against brute force, and its input checks; the neighbour-count check of a radius.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "synthetic_clouds.h"

#include "core/search/knn_index.h"
#include "core/search/neighbour_counts.h"
#include "core/search/radius_grid.h"

namespace graspd {
namespace {

Eigen::Matrix3Xf random_points(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-0.2f, 0.2f);
  Eigen::Matrix3Xf p(3, n);
  for (int i = 0; i < n; ++i) p.col(i) << u(rng), u(rng), u(rng) * 0.1f;
  return p;
}

TEST(RadiusGrid, FindsExactlyThePointsWithinTheRadius) {
  const Eigen::Matrix3Xf points = random_points(5000, 1);
  const float r = 0.03f;
  const RadiusGrid grid(points, r);
  std::vector<std::uint32_t> found;
  for (int q = 0; q < 200; ++q) {
    const Eigen::Vector3f query = points.col(q * 7);
    found.clear();
    grid.radius_search(points, query, r, found);
    std::sort(found.begin(), found.end());
    std::vector<std::uint32_t> expected;
    for (int i = 0; i < points.cols(); ++i)
      if ((points.col(i) - query).squaredNorm() < r * r)
        expected.push_back(static_cast<std::uint32_t>(i));
    ASSERT_EQ(found, expected) << "query " << q;
  }
}

TEST(RadiusGrid, CellsPartitionThePointsInIncreasingOrder) {
  const Eigen::Matrix3Xf points = random_points(3000, 2);
  const RadiusGrid grid(points, 0.05f);
  std::vector<int> seen(3000, 0);
  for (std::uint32_t c = 0; c < grid.cells().size(); ++c) {
    const auto& cell = grid.cells()[c];
    for (std::uint32_t k = cell.begin; k < cell.end; ++k) {
      const std::uint32_t i = grid.point_order()[k];
      ++seen[i];
      EXPECT_EQ(grid.cell_of_point(i), c);
      if (k > cell.begin) {
        EXPECT_LT(grid.point_order()[k - 1], i);
      }
    }
  }
  EXPECT_TRUE(std::all_of(seen.begin(), seen.end(), [](int s) { return s == 1; }));
}

TEST(RadiusGrid, WideAndCompactKeysGiveTheSameGrid) {
  // A grid whose cell coordinates fit 32 bits sorts packed 64-bit words; a wider one (here
  // made so by a point 50 m away, 5,000 cells at 1 cm) sorts (key, index) entries. The points
  // they share must be ordered and found alike.
  const Eigen::Matrix3Xf near = random_points(3000, 3);
  Eigen::Matrix3Xf far(3, near.cols() + 1);
  far << near, Eigen::Vector3f(50.0f, 40.0f, 30.0f);
  const float r = 0.01f;
  const RadiusGrid compact(near, r), wide(far, r);
  ASSERT_EQ(wide.cells().size(), compact.cells().size() + 1);
  std::vector<std::uint32_t> a, b;
  for (int q = 0; q < near.cols(); q += 3) {
    a.clear();
    b.clear();
    compact.radius_search(near, near.col(q), r, a);
    wide.radius_search(far, near.col(q), r, b);
    ASSERT_EQ(a, b) << "query " << q;
  }
  for (std::size_t c = 0; c < compact.cells().size(); ++c) {
    const auto& cell = compact.cells()[c];
    for (std::uint32_t k = cell.begin; k < cell.end; ++k)
      ASSERT_EQ(compact.cell_of_point(compact.point_order()[k]), c);
  }
}

TEST(RadiusGrid, CoordinatesOfExactly32BitsAreStillPacked) {
  // 0.01 m cells over 20.46 × 20.46 × 10.22 m: 11 + 11 + 10 bits, the packed word's top bit in
  // use. The grid must still find what brute force finds.
  Eigen::Matrix3Xf points = random_points(2000, 5);
  points.col(0) << 20.25f, 20.25f, 10.2f;
  const float r = 0.01f;
  const RadiusGrid grid(points, r);
  std::vector<std::uint32_t> found;
  for (int q = 0; q < points.cols(); q += 5) {
    found.clear();
    grid.radius_search(points, points.col(q), r, found);
    std::sort(found.begin(), found.end());
    std::vector<std::uint32_t> expected;
    for (int i = 0; i < points.cols(); ++i)
      if ((points.col(i) - points.col(q)).squaredNorm() < r * r)
        expected.push_back(static_cast<std::uint32_t>(i));
    ASSERT_EQ(found, expected) << "query " << q;
  }
}

TEST(RadiusGrid, RejectsBadCellSizes) {
  const Eigen::Matrix3Xf points = random_points(10, 3);
  EXPECT_THROW(RadiusGrid(points, 0.0f), std::invalid_argument);
  EXPECT_THROW(RadiusGrid(points, -1.0f), std::invalid_argument);
  EXPECT_THROW(RadiusGrid(points, std::nanf("")), std::invalid_argument);
  EXPECT_THROW(RadiusGrid(points, 1e-9f), std::invalid_argument);  // 4e8 cells across
}

TEST(KnnIndex, ReturnsTheKNearestSorted) {
  const Eigen::Matrix3Xf points = random_points(2000, 4);
  const KnnIndex index(points);
  std::vector<std::uint32_t> idx;
  std::vector<float> d2;
  index.knn_search(points.col(10), 8, idx, d2);
  ASSERT_EQ(idx.size(), 8u);
  EXPECT_EQ(idx[0], 10u);
  EXPECT_TRUE(std::is_sorted(d2.begin(), d2.end()));
  std::vector<float> all;
  for (int i = 0; i < points.cols(); ++i)
    all.push_back((points.col(i) - points.col(10)).squaredNorm());
  std::sort(all.begin(), all.end());
  for (int k = 0; k < 8; ++k)
    EXPECT_FLOAT_EQ(d2[static_cast<std::size_t>(k)], all[static_cast<std::size_t>(k)]);
}

// A radius in metres on a cloud in millimetres gathers only the point itself: counted, and
// said plainly. One wider than the object is flagged too; a fitting one gives no warning.
TEST(NeighbourCounts, SayWhenTheRadiusDoesNotFitTheCloudsScale) {
  PointCloud plane = test::plane_grid(30, 0.002f);  // 61 × 61 points, 2 mm apart
  const NeighbourCounts fits = count_neighbours(plane, 0.005f, 500, 2);
  EXPECT_EQ(fits.sampled, 500u);
  EXPECT_EQ(fits.median, 21u);  // the disc of radius 2.5 spacings holds 21 grid points
  EXPECT_LE(fits.p5, fits.median);
  EXPECT_GE(fits.p95, fits.median);
  EXPECT_EQ(count_neighbours(plane, 0.005f, 500, 1).p5, fits.p5);
  EXPECT_EQ(radius_scale_warning(plane, fits), "");
  EXPECT_EQ(to_string(fits).rfind("neighbours within 0.005 m: median 21 (5%–95%: ", 0), 0u)
      << to_string(fits);

  PointCloud millimetres = plane;
  millimetres.points *= 1000.0f;
  const NeighbourCounts alone = count_neighbours(millimetres, 0.05f);
  EXPECT_EQ(alone.sampled, 2000u);  // the default sample
  EXPECT_EQ(alone.median, 1u);
  const std::string warning = radius_scale_warning(millimetres, alone);
  EXPECT_NE(warning.find("is the file in millimetres?"), std::string::npos) << warning;

  const NeighbourCounts everything = count_neighbours(plane, 0.5f);
  EXPECT_EQ(everything.median, plane.size());
  EXPECT_NE(radius_scale_warning(plane, everything).find("covers most of the cloud"),
            std::string::npos);
  EXPECT_THROW(count_neighbours(plane, 0.0f), std::invalid_argument);
  EXPECT_THROW(count_neighbours(PointCloud{}, 0.01f), std::invalid_argument);
}

TEST(NeighbourCounts, OnAGridBuiltBeforeAreTheSame) {
  // `graspd describe` counts on the DCH engine's grid: the same counts as on a grid of its own.
  const PointCloud plane = test::plane_grid(30, 0.002f);
  const RadiusGrid grid(plane.points, 0.006f);
  const NeighbourCounts own = count_neighbours(plane, 0.005f, 500, 1);
  const NeighbourCounts shared = count_neighbours(plane, grid, 0.005f, 500, 2);
  EXPECT_EQ(shared.p5, own.p5);
  EXPECT_EQ(shared.median, own.median);
  EXPECT_EQ(shared.p95, own.p95);
  EXPECT_THROW(count_neighbours(plane, grid, 0.007f), std::invalid_argument);  // wider than a cell
  const PointCloud other = test::plane_grid(10, 0.002f);
  EXPECT_THROW(count_neighbours(other, grid, 0.005f), std::invalid_argument);
}

}  // namespace
}  // namespace graspd
