// Points whose normal is NaN, PCL's mark for an unknown normal, get invalid_normal descriptors
// and are nobody's neighbour, for every method; a broken normal is refused naming its point.
#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>

#include "core/features/compute_descriptors.h"
#include "synthetic_clouds.h"

namespace graspd {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
bool unknown(Eigen::Index i) {
  return i % 5 == 2;
}

class MissingNormals : public ::testing::TestWithParam<DescriptorMethod> {
 protected:
  DescriptorParams params() const {
    DescriptorParams p;
    p.method = GetParam();
    p.baseline.radius_m = 0.02;
    p.dch.radius_m = 0.02;
    return p;
  }
};

TEST_P(MissingNormals, AreInvalidAndLeftOutOfEveryNeighbourhood) {
  const PointCloud ball = test::sphere(3000, 0.05f);
  PointCloud gappy = ball;  // every fifth normal unknown
  std::vector<Eigen::Index> kept;
  for (Eigen::Index i = 0; i < ball.normals.cols(); ++i) {
    if (unknown(i))
      gappy.normals.col(i).setConstant(kNaN);
    else
      kept.push_back(i);
  }
  PointCloud without;  // the same cloud without those points
  without.points = ball.points(Eigen::all, kept);
  without.normals = ball.normals(Eigen::all, kept);

  std::vector<DescriptorQuery> queries, same_queries;
  for (std::uint32_t p = 0; p < 40; ++p)
    for (const float angle : {0.0f, 0.7f}) {
      queries.push_back({.point = p, .angle_rad = angle});
      if (!unknown(p))
        same_queries.push_back(
            {.point = p - (p + 2) / 5, .angle_rad = angle});  // its index in `without`
    }
  const DescriptorSet a = compute_descriptors(gappy, queries, params());
  const DescriptorSet b = compute_descriptors(without, same_queries, params());
  EXPECT_EQ(a.count(DescriptorStatus::invalid_normal), 16u);  // 8 points × 2 angles
  std::size_t s = 0, compared = 0;
  for (std::size_t q = 0; q < queries.size(); ++q) {
    const auto column = a.values.col(static_cast<Eigen::Index>(q));
    if (unknown(queries[q].point)) {
      EXPECT_EQ(a.status[q], DescriptorStatus::invalid_normal) << q;
      EXPECT_TRUE(column.array().isNaN().all()) << q;
      continue;
    }
    const auto expected = b.values.col(static_cast<Eigen::Index>(s));
    ASSERT_EQ(a.status[q], b.status[s]) << q;
    ++s;
    if (a.status[q] != DescriptorStatus::ok) continue;
    ++compared;
    // Neighbours may be visited in another order (another grid or k-d tree), so sums may differ
    // in their last bits, never more.
    EXPECT_LT((column - expected).cwiseAbs().maxCoeff(),
              1e-4f * std::max(1.0f, expected.cwiseAbs().maxCoeff()))
        << q;
  }
  EXPECT_GE(compared, 40u);
}

TEST_P(MissingNormals, ABrokenNormalIsRefusedNamingItsPoint) {
  PointCloud ball = test::sphere(500, 0.05f);
  ball.normals.col(3).setConstant(kNaN);    // unknown: fine
  ball.normals.col(7) << 0.0f, 0.0f, 2.0f;  // not unit: an error in the data
  const std::vector<DescriptorQuery> queries = {{.point = 0}};
  try {
    compute_descriptors(ball, queries, params());
    FAIL() << "a normal of length 2 was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("1 points have infinite or non-unit normals, the first "
                                         "point 7 (file index 7) with (0, 0, 2)"),
              std::string::npos)
        << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(EveryMethod, MissingNormals,
                         ::testing::Values(DescriptorMethod::dch, DescriptorMethod::shot,
                                           DescriptorMethod::spin_image, DescriptorMethod::fpfh),
                         [](const auto& test_info) {
                           return std::string(to_string(test_info.param));
                         });

}  // namespace
}  // namespace graspd
