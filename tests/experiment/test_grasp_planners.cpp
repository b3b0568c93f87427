// The benchmark's planners on clouds built by hand: the antipodal test across and along a
// cylinder, the rankings' order and ties, the seeded random order, Wilson's interval.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "../core/synthetic_clouds.h"
#include "server/experiment/grasp_planners.h"

namespace graspd {
namespace {

// A candidate on top of a cylinder lying along y (radius 4 cm, 10 cm long): approached from
// above. At roll 0 the fingers close along y, the cylinder's axis; at 90° across it.
GraspInput on_top(double roll_deg) {
  GraspInput in;
  in.point = Eigen::Vector3f(0.0f, 0.0f, 0.04f);
  in.normal = Eigen::Vector3f::UnitZ();
  in.roll_deg = roll_deg;
  return in;
}

TEST(GraspPlanners, AntipodalPassesAcrossACylinderAndNotAlongIt) {
  const PointCloud cylinder = test::cylinder_y(0.04f, 0.05f, 120, 60);
  const std::vector<AntipodalScore> scores =
      antipodal_scores(cylinder, {on_top(0.0), on_top(90.0), on_top(45.0)}, AntipodalParams{});
  ASSERT_EQ(scores.size(), 3u);
  // Across: the two contacts face each other along the closing line.
  EXPECT_TRUE(scores[1].passes);
  EXPECT_GT(scores[1].alignment, 0.95);
  // Along the axis: the outermost points within the 9 cm opening have radial normals,
  // perpendicular to the closing line.
  EXPECT_FALSE(scores[0].passes);
  EXPECT_LT(scores[0].alignment, 0.5);
  // At 45° the chord across the cylinder (11.3 cm) is wider than the opening.
  EXPECT_FALSE(scores[2].passes);
  EXPECT_EQ(scores[2].alignment, -1.0);
  // At 75° the side normals are 15° off the closing line (the contacts, with the pads' 2 cm
  // width, 8.8 cm apart): outside a 10° cone, inside the default 20° one.
  AntipodalParams narrow;
  narrow.friction_cone_deg = 10.0;
  EXPECT_FALSE(antipodal_scores(cylinder, {on_top(75.0)}, narrow)[0].passes);
  const AntipodalScore tilted = antipodal_scores(cylinder, {on_top(75.0)}, AntipodalParams{})[0];
  EXPECT_TRUE(tilted.passes);
  EXPECT_NEAR(tilted.alignment, std::cos(15.0 * 3.14159265358979 / 180.0), 0.02);
  // A cylinder wider than the opening gives no pair of contacts.
  const PointCloud wide_cylinder = test::cylinder_y(0.06f, 0.05f, 120, 60);
  GraspInput top = on_top(90.0);
  top.point.z() = 0.06f;
  const AntipodalScore none = antipodal_scores(wide_cylinder, {top}, AntipodalParams{})[0];
  EXPECT_FALSE(none.passes);
  EXPECT_EQ(none.alignment, -1.0);
}

TEST(GraspPlanners, RankingsPutTheBestFirstAndKeepTiesInOrder) {
  EXPECT_EQ(score_ranking({0.1, 0.9, std::nan(""), 0.9, -2.0}),
            (std::vector<std::size_t>{1, 3, 0, 4, 2}));
  std::vector<AntipodalScore> filter(4);
  filter[1].passes = filter[3].passes = true;
  // Passing ones first (3 before 1 by score), then the others by score.
  EXPECT_EQ(filtered_ranking(filter, {5.0, 1.0, 4.0, 2.0}), (std::vector<std::size_t>{3, 1, 0, 2}));
}

TEST(GraspPlanners, TheRandomOrderIsASeededPermutation) {
  const std::vector<std::size_t> a = random_ranking(50, 7), b = random_ranking(50, 7);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, random_ranking(50, 8));
  std::vector<std::size_t> sorted = a;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 0; i < sorted.size(); ++i) EXPECT_EQ(sorted[i], i);
  // Each candidate comes first about equally often over seeds.
  std::vector<int> first(10, 0);
  for (std::uint64_t seed = 0; seed < 5000; ++seed) ++first[random_ranking(10, seed)[0]];
  for (const int count : first) EXPECT_NEAR(count, 500, 100);
}

TEST(GraspPlanners, WilsonIntervalsMatchTheirFormula) {
  // 7 of 9: 0.4526–0.9368 (Wilson's score interval, z = 1.96).
  const auto [low, high] = wilson_interval(7, 9);
  EXPECT_NEAR(low, 0.4526, 1e-4);
  EXPECT_NEAR(high, 0.9368, 1e-4);
  const auto [zero_low, zero_high] = wilson_interval(0, 10);
  EXPECT_EQ(zero_low, 0.0);
  EXPECT_NEAR(zero_high, 0.2775, 1e-4);
  EXPECT_EQ(wilson_interval(0, 0), (std::pair<double, double>{0.0, 1.0}));
}

}  // namespace
}  // namespace graspd
