// Determinism: DCH output is bit-identical for 1 and 2 threads, for a query computed alone or
// in a batch, and between the AVX-512 and the portable neighbour-collection paths.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "core/features/dch.h"
#include "core/features/dch_kernel.h"
#include "core/features/normals.h"
#include "core/io/cloud_io.h"

namespace graspd {
namespace {

bool bit_identical(const Eigen::MatrixXf& a, const Eigen::MatrixXf& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(float) * static_cast<std::size_t>(a.size())) == 0;
}

PointCloud milk_with_normals() {
  PointCloud cloud = read_point_cloud(GRASPD_DATA_DIR "/clouds/milk.pcd");
  estimate_normals(cloud, {}, 1);
  return cloud;
}

class DchThreads : public ::testing::TestWithParam<const char*> {};

TEST_P(DchThreads, OneAndTwoThreadsGiveBitIdenticalOutput) {
  const PointCloud cloud = milk_with_normals();
  DchParams params = dch_preset(GetParam());
  params.radius_m = 0.02;
  const auto queries = queries_for_all_points(cloud.size(), {0.0f, 0.785f, 2.0f});
  for (const FrameKind kind : {FrameKind::global, FrameKind::lrf, FrameKind::effector}) {
    params.frame.kind = kind;
    auto q = queries;
    for (auto& query : q) query.effector_axis = Eigen::Vector3f(0.2f, -1.0f, 0.1f);
    ComputeOptions one, two;
    one.threads = 1;
    two.threads = 2;
    const DescriptorSet a = compute_dch(cloud, q, params, one);
    const DescriptorSet b = compute_dch(cloud, q, params, two);
    EXPECT_EQ(a.status, b.status);
    // NaN columns compare bitwise too: they are the same quiet NaN.
    EXPECT_TRUE(bit_identical(a.values, b.values)) << "frame " << static_cast<int>(kind);
  }
}
INSTANTIATE_TEST_SUITE_P(Presets, DchThreads,
                         ::testing::Values("schulz2017-grasp", "schulz2017-label"));

TEST(DchDeterminism, AQueryAloneEqualsTheSameQueryInABatch) {
  const PointCloud cloud = milk_with_normals();
  const DchParams params = dch_preset("schulz2017-grasp");
  const auto batch = queries_for_all_points(cloud.size(), {0.0f, 1.0f});
  const DescriptorSet all = compute_dch(cloud, batch, params);
  for (const std::size_t q : {std::size_t{0}, std::size_t{5001}, batch.size() - 1}) {
    const DescriptorSet alone = compute_dch(cloud, std::span(&batch[q], 1), params);
    EXPECT_TRUE(bit_identical(alone.values, all.values.col(static_cast<Eigen::Index>(q))));
  }
}

TEST(DchDeterminism, RepeatedRunsAreBitIdentical) {
  const PointCloud cloud = milk_with_normals();
  const auto queries = queries_for_all_points(cloud.size());
  const DchParams params = dch_preset("schulz2017-grasp");
  EXPECT_TRUE(bit_identical(compute_dch(cloud, queries, params).values,
                            compute_dch(cloud, queries, params).values));
}

TEST(DchKernel, VectorAndPortableNeighbourCollectionAgree) {
  if (!dch_kernel::collect_neighbours_is_vectorised())
    GTEST_SKIP() << "this processor has neither AVX-512 nor AVX2: collect_neighbours is the "
                    "portable path";
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> coord(-0.05f, 0.05f);
  dch_kernel::Block block;
  const std::size_t m = 1003;  // not a multiple of 16 or 8: exercises the tail
  for (auto* v : {&block.x, &block.y, &block.z, &block.nx, &block.ny, &block.nz}) v->resize(m);
  for (std::size_t k = 0; k < m; ++k) {
    block.x[k] = coord(rng), block.y[k] = coord(rng), block.z[k] = coord(rng);
    block.nx[k] = coord(rng), block.ny[k] = coord(rng), block.nz[k] = coord(rng);
  }
  block.size = m;
  dch_kernel::Neighbourhood fast, avx2, portable;
  const Eigen::Vector3f p(0.01f, -0.02f, 0.0f);
  dch_kernel::collect_neighbours(block, p, 0.03f * 0.03f, fast);
  dch_kernel::collect_neighbours_portable(block, p, 0.03f * 0.03f, portable);
  ASSERT_GT(portable.size, 10u);
  // The path collect_neighbours takes (AVX-512 where there is one), and the AVX2 path itself.
  std::vector<const dch_kernel::Neighbourhood*> vector_paths = {&fast};
  if (dch_kernel::collect_neighbours_avx2(block, p, 0.03f * 0.03f, avx2))
    vector_paths.push_back(&avx2);
  for (const dch_kernel::Neighbourhood* path : vector_paths) {
    ASSERT_EQ(path->size, portable.size);
    for (std::size_t i = 0; i < portable.size; ++i) {
      ASSERT_EQ(path->dx[i], portable.dx[i]);
      ASSERT_EQ(path->dy[i], portable.dy[i]);
      ASSERT_EQ(path->dz[i], portable.dz[i]);
      ASSERT_EQ(path->qnx[i], portable.qnx[i]);
      ASSERT_EQ(path->qny[i], portable.qny[i]);
      ASSERT_EQ(path->qnz[i], portable.qnz[i]);
    }
  }
}

}  // namespace
}  // namespace graspd

namespace graspd {
namespace {

TEST(DchKernel, FusedNineBinPathsAgreeWithTheGenericPath) {
  // The 9-bin preset histogram has its own fused loops: opposite half-line bands counted in
  // pairs (an even band count), one band at a time otherwise. Extending the range by one bin
  // sends the same data through the generic loop; with raw counts the first nine bins must
  // agree. With the preset's 3 cm radius and bands 1.6 cm wide, single bins count more than 255
  // neighbours: the paired loop's blocks of 255 (its 8-bit counters) are crossed.
  const PointCloud cloud = milk_with_normals();
  DchParams nine = dch_preset("schulz2017-grasp");
  nine.normalize_bands = false;
  nine.band_half_width_m = 0.008;
  DchParams ten = nine;
  ten.angle_max_rad += ten.bin_width_rad;
  ASSERT_EQ(dch_bin_count(ten), 10);
  const auto queries = queries_for_all_points(cloud.size(), {0.0f, 0.4f});
  for (const BandShape shape : {BandShape::half_line, BandShape::full_line})
    for (const int bands : {8, 7}) {
      nine.band_shape = ten.band_shape = shape;
      nine.band_count = ten.band_count = bands;
      const DescriptorSet a = compute_dch(cloud, queries, nine);
      const DescriptorSet b = compute_dch(cloud, queries, ten);
      for (Eigen::Index q = 0; q < a.values.cols(); ++q)
        for (int band = 0; band < bands; ++band) {
          for (int bin = 0; bin < 9; ++bin)
            ASSERT_EQ(a.values(band * 9 + bin, q), b.values(band * 10 + bin, q))
                << "query " << q << " band " << band << " bin " << bin << " of " << bands;
        }
      EXPECT_GT(a.values.maxCoeff(), 255.0f);
    }
}

}  // namespace
}  // namespace graspd
