// The PCL baselines behind the common interface.
#include <gtest/gtest.h>

#include "core/features/compute_descriptors.h"
#include "synthetic_clouds.h"

namespace graspd {
namespace {

class Baseline : public ::testing::TestWithParam<DescriptorMethod> {};

TEST_P(Baseline, LengthValidityAndRotationInvariance) {
  PointCloud ball = test::sphere(3000, 0.05f);
  // An isolated far point: no neighbours, so PCL cannot describe it.
  ball.points.conservativeResize(3, ball.points.cols() + 1);
  ball.normals.conservativeResize(3, ball.normals.cols() + 1);
  ball.points.col(ball.points.cols() - 1) << 3.0f, 3.0f, 3.0f;
  ball.normals.col(ball.normals.cols() - 1) << 0.0f, 0.0f, 1.0f;
  DescriptorParams params;
  params.method = GetParam();
  params.baseline.radius_m = 0.02;
  std::vector<DescriptorQuery> queries;
  for (std::uint32_t p : {0u, 100u, 2999u, 3000u})
    for (float angle : {0.0f, 1.3f}) queries.push_back({.point = p, .angle_rad = angle});
  ComputeOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const DescriptorSet a = compute_descriptors(ball, queries, params, one);
  const DescriptorSet b = compute_descriptors(ball, queries, params, two);
  EXPECT_EQ(a.values.rows(), descriptor_length(params));
  EXPECT_EQ(a.status, b.status);
  for (std::size_t q = 0; q < 6; ++q) {
    EXPECT_EQ(a.status[q], DescriptorStatus::ok) << q;
    EXPECT_TRUE(a.values.col(static_cast<Eigen::Index>(q)).allFinite());
    EXPECT_EQ(a.values.col(static_cast<Eigen::Index>(q)),
              b.values.col(static_cast<Eigen::Index>(q)));
  }
  // The angle is ignored: rotation-invariant methods give the same column for both angles.
  EXPECT_EQ(a.values.col(0), a.values.col(1));
  // The isolated point: SHOT cannot build its local frame and PCL returns NaN, which we flag;
  // Spin Images and FPFH return finite (degenerate) histograms. Either way a column is `ok`
  // exactly when it is finite, so nothing NaN reaches a learner unflagged.
  for (std::size_t q = 6; q < 8; ++q) {
    const bool finite = a.values.col(static_cast<Eigen::Index>(q)).allFinite();
    EXPECT_EQ(a.status[q] == DescriptorStatus::ok, finite);
  }
  if (GetParam() == DescriptorMethod::shot) {
    EXPECT_EQ(a.status[6], DescriptorStatus::invalid_result);
    EXPECT_EQ(a.invalid_count(), 2u);
    EXPECT_TRUE(a.values.col(6).array().isNaN().all());
  }
}

INSTANTIATE_TEST_SUITE_P(Pcl, Baseline,
                         ::testing::Values(DescriptorMethod::shot, DescriptorMethod::spin_image,
                                           DescriptorMethod::fpfh),
                         [](const auto& test_info) {
                           return std::string(to_string(test_info.param));
                         });

TEST(Baselines, LengthsAreThePapers) {
  DescriptorParams p;
  p.method = DescriptorMethod::shot;
  EXPECT_EQ(descriptor_length(p), 352);
  p.method = DescriptorMethod::spin_image;
  EXPECT_EQ(descriptor_length(p), 153);
  p.method = DescriptorMethod::fpfh;
  EXPECT_EQ(descriptor_length(p), 33);
  EXPECT_EQ(parse_descriptor_method("spin"), DescriptorMethod::spin_image);
  EXPECT_FALSE(parse_descriptor_method("sift").has_value());
}

}  // namespace
}  // namespace graspd
