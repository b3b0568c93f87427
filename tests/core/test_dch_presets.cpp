// The published presets on a small hand-built cloud whose expected vectors were worked out by
// hand (the derivation is in the comments).
//
// Target p = origin, n = +z. Global axis −Y ⇒ e1 = (0,−1,0), e2 = n × e1 = (1,0,0).
// Half-line bands every 45°: band 0 → −Y, band 2 → +X, band 4 → +Y, band 6 → −X.
// Band half-width 0.0026 m, radius 0.03 m. Every other band is at ≥ 0.0085 m from each
// neighbour below, so each neighbour is in exactly one band; the target is in all of them.
//   q1 (0, −0.010, 0): normal tilted 30° toward −Y → band 0, θ = +30°
//   q2 (0.020, 0, 0): normal tilted 50° away from +X → band 2, θ = −50°
//   q3 (0, 0.016, 0): normal tilted 95° away from +Y → band 4, θ = −95°
//   q4 (−0.012, 0, 0): normal tilted 115° away from −X → band 6, θ = −115°
//   q5 (0, −0.031, 0): outside the radius, never counted
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <set>

#include "core/features/dch.h"

namespace graspd {
namespace {

constexpr double kDeg = M_PI / 180.0;

PointCloud hand_built_cloud() {
  auto tilt = [](double deg, const Eigen::Vector3d& toward) {  // n tilted from +z toward a dir
    return Eigen::Vector3f(
        (std::cos(deg * kDeg) * Eigen::Vector3d::UnitZ() + std::sin(deg * kDeg) * toward)
            .cast<float>());
  };
  PointCloud c;
  c.points.resize(3, 6);
  c.normals.resize(3, 6);
  c.points.col(0) << 0, 0, 0;
  c.normals.col(0) << 0, 0, 1;
  c.points.col(1) << 0, -0.010f, 0;
  c.normals.col(1) = tilt(30, -Eigen::Vector3d::UnitY());
  c.points.col(2) << 0.020f, 0, 0;
  c.normals.col(2) = tilt(50, -Eigen::Vector3d::UnitX());  // away from +X
  c.points.col(3) << 0, 0.016f, 0;
  c.normals.col(3) = tilt(95, -Eigen::Vector3d::UnitY());  // away from +Y
  c.points.col(4) << -0.012f, 0, 0;
  c.normals.col(4) = tilt(115, Eigen::Vector3d::UnitX());  // away from −X
  c.points.col(5) << 0, -0.031f, 0;
  c.normals.col(5) = tilt(40, -Eigen::Vector3d::UnitY());
  return c;
}

Eigen::VectorXf compute(const DchParams& params, float angle = 0.0f) {
  const PointCloud cloud = hand_built_cloud();
  DescriptorQuery q;
  q.point = 0;
  q.angle_rad = angle;
  const DescriptorSet set = compute_dch(cloud, std::span(&q, 1), params);
  EXPECT_EQ(set.status[0], DescriptorStatus::ok);
  return set.values.col(0);
}

TEST(DchPresets, GraspPresetMatchesTheHandComputedVector) {
  const DchParams params = dch_preset("schulz2017-grasp");
  ASSERT_EQ(dch_length(params), 72);
  // Bins are (θ + 90°)/20° truncated toward zero: θ = 0 → 4, +30° → 6, −50° → 2,
  // −95° → trunc(−0.25) = 0 (the published quirk), −115° → trunc(−1.25) = −1: not counted.
  Eigen::VectorXf expected = Eigen::VectorXf::Zero(72);
  for (int band = 0; band < 8; ++band) expected[band * 9 + 4] = 1.0f;  // the target alone
  expected[0 * 9 + 4] = 0.5f, expected[0 * 9 + 6] = 0.5f;              // band 0: target, q1
  expected[2 * 9 + 4] = 0.5f, expected[2 * 9 + 2] = 0.5f;              // band 2: target, q2
  expected[4 * 9 + 4] = 0.5f, expected[4 * 9 + 0] = 0.5f;  // band 4: target, q3 in bin 0
  // band 6: q4 is a member but outside the histogram range, so the target is alone: 1.0.
  const Eigen::VectorXf got = compute(params);
  for (int i = 0; i < 72; ++i) EXPECT_FLOAT_EQ(got[i], expected[i]) << "value " << i;
}

TEST(DchPresets, StrictRangeDropsTheAngleJustBelowMinus90) {
  DchParams params = dch_preset("schulz2017-grasp");
  params.truncate_toward_zero = false;
  const Eigen::VectorXf got = compute(params);
  EXPECT_FLOAT_EQ(got[4 * 9 + 0], 0.0f);
  EXPECT_FLOAT_EQ(got[4 * 9 + 4], 1.0f);
}

TEST(DchPresets, LabelPresetMatchesTheHandComputedVector) {
  const DchParams params = dch_preset("schulz2017-label");
  ASSERT_EQ(dch_length(params), 32);
  // Distance bins of 0.03/4 = 0.0075 m by forward distance: the target (0 m) → bin 0 with θ 0;
  // q1 0.010 → 1; q2 0.020 → 2; q3 0.016 → 2; q4 0.012 → 1. Empty bins hold 5.0. The mean
  // statistic has no angle range, so q4's −115° counts.
  Eigen::VectorXf expected = Eigen::VectorXf::Constant(32, 5.0f);
  for (int band = 0; band < 8; ++band) expected[band * 4 + 0] = 0.0f;
  expected[0 * 4 + 1] = static_cast<float>(30 * kDeg);
  expected[2 * 4 + 2] = static_cast<float>(-50 * kDeg);
  expected[4 * 4 + 2] = static_cast<float>(-95 * kDeg);
  expected[6 * 4 + 1] = static_cast<float>(-115 * kDeg);
  const Eigen::VectorXf got = compute(params);
  for (int i = 0; i < 32; ++i) EXPECT_NEAR(got[i], expected[i], 2e-6) << "value " << i;
}

TEST(DchPresets, RollingBy90DegreesMovesTheBandsByTwo) {
  // α = 90° turns e1 from −Y to +X (right-handed about +z), so band 0 now sees q2.
  const Eigen::VectorXf got = compute(dch_preset("schulz2017-grasp"), static_cast<float>(M_PI / 2));
  EXPECT_FLOAT_EQ(got[0 * 9 + 2], 0.5f);  // q2, θ = −50°
  EXPECT_FLOAT_EQ(got[2 * 9 + 0], 0.5f);  // q3, θ = −95° → quirk bin 0
  EXPECT_FLOAT_EQ(got[6 * 9 + 6], 0.5f);  // q1, θ = +30°
}

TEST(DchPresets, CountsWithoutNormalisation) {
  DchParams params = dch_preset("schulz2017-grasp");
  params.normalize_bands = false;
  const Eigen::VectorXf got = compute(params);
  EXPECT_FLOAT_EQ(got[0 * 9 + 4], 1.0f);
  EXPECT_FLOAT_EQ(got[0 * 9 + 6], 1.0f);
  EXPECT_FLOAT_EQ(got[1 * 9 + 4], 1.0f);
}

TEST(DchPresets, UnknownPresetIsAClearError) {
  try {
    dch_preset("schulz2018");
    FAIL() << "expected an exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("schulz2017-grasp"), std::string::npos) << e.what();
  }
}

// The engine cache's key: equal for equal parameters, different when any one field differs
// (however little), and nothing else of a request in it.
TEST(DchParamsKey, DiffersExactlyWhenTheParametersDo) {
  const DchParams grasp = dch_preset("schulz2017-grasp");
  EXPECT_EQ(dch_params_key(grasp), dch_params_key(DchParams{}));
  EXPECT_NE(dch_params_key(grasp), dch_params_key(dch_preset("schulz2017-label")));
  const std::vector<std::function<void(DchParams&)>> changes = {
      [](DchParams& p) { p.radius_m = std::nextafter(p.radius_m, 1.0); },
      [](DchParams& p) { p.band_count += 1; },
      [](DchParams& p) { p.band_half_width_m *= 2.0; },
      [](DchParams& p) { p.band_shape = BandShape::full_line; },
      [](DchParams& p) { p.statistic = DchStatistic::mean_angle; },
      [](DchParams& p) { p.bin_width_rad *= 0.5; },
      [](DchParams& p) { p.angle_min_rad = -1.0; },
      [](DchParams& p) { p.angle_max_rad = 1.0; },
      [](DchParams& p) { p.truncate_toward_zero = false; },
      [](DchParams& p) { p.normalize_bands = false; },
      [](DchParams& p) { p.distance_bins = 5; },
      [](DchParams& p) { p.empty_bin_value = 4.0f; },
      [](DchParams& p) { p.frame.kind = FrameKind::lrf; },
      [](DchParams& p) { p.frame.global_axis.x() = 1e-30f; },
      [](DchParams& p) { p.frame.global_axis.z() = 1.0f; },
      [](DchParams& p) { p.frame.lrf_distance_weighted = true; },
      [](DchParams& p) { p.frame.lrf_min_anisotropy = 2e-3f; },
  };
  std::set<std::string> keys = {dch_params_key(grasp)};
  for (std::size_t i = 0; i < changes.size(); ++i) {
    DchParams changed = grasp;
    changes[i](changed);
    EXPECT_TRUE(keys.insert(dch_params_key(changed)).second) << "change " << i;
  }
}

}  // namespace
}  // namespace graspd
