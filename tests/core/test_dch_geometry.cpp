// DCH on analytic shapes: planes, spheres (outside and inside), cylinders, band permutation
// under rotation of the reference angle, and invariance under rigid motions.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "core/features/dch.h"
#include "synthetic_clouds.h"

namespace graspd {
namespace {

DescriptorSet one(const PointCloud& cloud, std::uint32_t point, const DchParams& params,
                  float angle = 0.0f) {
  DescriptorQuery q;
  q.point = point;
  q.angle_rad = angle;
  return compute_dch(cloud, std::span(&q, 1), params);
}

TEST(DchGeometry, PlaneGivesZeroAngleEverywhere) {
  const PointCloud plane = test::plane_grid(30, 0.002f);
  DchParams params = dch_preset("schulz2017-grasp");
  params.frame.global_axis = Eigen::Vector3f(1, 0, 0);  // −Y is fine too; any in-plane axis
  const auto queries = queries_for_all_points(plane.size(), {0.0f, 0.7f});
  const DescriptorSet set = compute_dch(plane, queries, params);
  ASSERT_EQ(set.values.rows(), 72);
  for (Eigen::Index q = 0; q < set.values.cols(); ++q)
    for (int band = 0; band < 8; ++band)
      for (int bin = 0; bin < 9; ++bin)  // θ = 0 is bin 4 ([−10°, 10°)); every band has the target
        ASSERT_EQ(set.values(band * 9 + bin, q), bin == 4 ? 1.0f : 0.0f) << "query " << q;
}

// Mean-angle statistic with fine distance bins: the mean θ in a bin must follow the sphere.
DchParams fine_mean_params(float radius) {
  DchParams params = dch_preset("schulz2017-label");
  params.radius_m = radius;
  params.distance_bins = 5;
  params.band_half_width_m = radius * 0.08;
  params.frame.global_axis = Eigen::Vector3f(1, 0, 0);
  return params;
}

TEST(DchGeometry, SphereOutsideGivesPositiveAnglesMatchingTheGeometry) {
  const float R = 0.05f, r = 0.02f;
  const PointCloud ball = test::sphere(60000, R);
  const std::uint32_t p = test::closest_point(ball, Eigen::Vector3f(0, R, 0));  // the pole
  const DchParams params = fine_mean_params(r);
  const DescriptorSet set = one(ball, p, params);
  ASSERT_EQ(set.status[0], DescriptorStatus::ok);
  const double slice = double(r) / params.distance_bins;
  for (int band = 0; band < params.band_count; ++band)
    for (int bin = 1; bin < params.distance_bins; ++bin) {
      const float mean = set.values(band * params.distance_bins + bin, 0);
      ASSERT_NE(mean, params.empty_bin_value) << "band " << band << " bin " << bin;
      // A neighbour at tangent distance d has θ = asin(d/R); the bin spans d ∈ [lo, hi).
      const double lo = std::asin(bin * slice / R), hi = std::asin((bin + 1) * slice / R);
      EXPECT_GT(mean, lo - 0.03) << "band " << band << " bin " << bin;
      EXPECT_LT(mean, hi + 0.03) << "band " << band << " bin " << bin;
      EXPECT_GT(mean, 0.0f);
    }
}

TEST(DchGeometry, SphereInsideGivesNegativeAngles) {
  const float R = 0.05f, r = 0.02f;
  const PointCloud bowl = test::sphere(60000, R, /*inward=*/true);
  const std::uint32_t p = test::closest_point(bowl, Eigen::Vector3f(0, -R, 0));
  const DchParams params = fine_mean_params(r);
  const DescriptorSet set = one(bowl, p, params);
  const double slice = double(r) / params.distance_bins;
  for (int band = 0; band < params.band_count; ++band)
    for (int bin = 1; bin < params.distance_bins; ++bin) {
      const float mean = set.values(band * params.distance_bins + bin, 0);
      const double lo = std::asin(bin * slice / R), hi = std::asin((bin + 1) * slice / R);
      EXPECT_LT(mean, -lo + 0.03);
      EXPECT_GT(mean, -hi - 0.03);
    }
}

TEST(DchGeometry, CylinderIsFlatAlongTheAxisAndCurvedAcrossIt) {
  const float R = 0.03f;
  const PointCloud tube = test::cylinder_y(R, 0.1f, 400, 200);
  const std::uint32_t p = test::closest_point(tube, Eigen::Vector3f(0, 0, R));  // normal +z
  DchParams params = fine_mean_params(0.02f);
  params.frame.global_axis = Eigen::Vector3f(0, 1, 0);  // band 0 along the axis
  const DescriptorSet set = one(tube, p, params);
  const int K = params.distance_bins;
  for (int bin = 0; bin < K; ++bin) {
    EXPECT_NEAR(set.values(0 * K + bin, 0), 0.0f, 1e-3) << "band 0 (along +y) bin " << bin;
    EXPECT_NEAR(set.values(4 * K + bin, 0), 0.0f, 1e-3) << "band 4 (along −y) bin " << bin;
  }
  for (int bin = 1; bin < K; ++bin) {
    EXPECT_GT(set.values(2 * K + bin, 0), 0.1f) << "band 2 (across) bin " << bin;
    EXPECT_GT(set.values(6 * K + bin, 0), 0.1f) << "band 6 (across) bin " << bin;
  }
}

TEST(DchGeometry, RotatingTheReferenceByOneBandStepPermutesBandsCyclically) {
  const PointCloud tube = test::cylinder_y(0.03f, 0.1f, 300, 150);
  const std::uint32_t p = test::closest_point(tube, Eigen::Vector3f(0.01f, 0.02f, 0.028f));
  DchParams params = dch_preset("schulz2017-grasp");
  params.band_half_width_m = 0.004;
  const float step = static_cast<float>(2.0 * M_PI / params.band_count);
  const float alpha = 0.3f;
  const DescriptorSet base = one(tube, p, params, alpha);
  const DescriptorSet turned = one(tube, p, params, alpha + step);
  const int per_band = dch_bin_count(params);
  for (int band = 0; band < params.band_count; ++band) {
    const int next = (band + 1) % params.band_count;
    // Band j of the turned descriptor is band j+1 of the base one (same direction in space);
    // allow one neighbour's worth of rounding at a band edge.
    const Eigen::VectorXf a = turned.values.block(band * per_band, 0, per_band, 1);
    const Eigen::VectorXf b = base.values.block(next * per_band, 0, per_band, 1);
    EXPECT_LT((a - b).cwiseAbs().sum(), 0.05f) << "band " << band;
  }
  // The permutation is not the identity: the cylinder is anisotropic.
  EXPECT_GT((base.values - turned.values).cwiseAbs().sum(), 0.5f);
}

TEST(DchGeometry, ANeighbourOnTheLineBetweenOppositeBandsBelongsToBoth) {
  // Half-line band j holds the neighbours with d_j·(q − p) ≥ 0, so one with d_j·(q − p) = 0
  // exactly lies in band j and in its opposite band j + B/2. On this plane the global frame's
  // e1 is −y and e2 is +x: the two neighbours on the x axis have u = 0 exactly, and bands 0
  // (along e1) and 4 (along −e1) each hold them and the point itself. Band 2 (along +x) holds
  // the point and the neighbour at +x, band 6 the point and the one at −x.
  PointCloud line;
  line.points.resize(3, 3);
  line.points << 0.0f, 0.002f, -0.002f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f;
  line.normals = Eigen::Matrix3Xf::Zero(3, 3);
  line.normals.row(2).setOnes();
  DchParams params = dch_preset("schulz2017-grasp");
  params.normalize_bands = false;
  const DescriptorSet counts = one(line, 0, params);
  const int per_band = dch_bin_count(params);
  const auto members = [&](int band) {
    return counts.values.block(band * per_band, 0, per_band, 1).sum();
  };
  EXPECT_EQ(members(0), 3.0f);
  EXPECT_EQ(members(4), 3.0f);
  EXPECT_EQ(members(2), 2.0f);
  EXPECT_EQ(members(6), 2.0f);
}

TEST(DchGeometry, RigidMotionOfCloudAndFrameLeavesTheDescriptorUnchanged) {
  const PointCloud tube = test::cylinder_y(0.03f, 0.1f, 300, 150);
  const std::uint32_t p = test::closest_point(tube, Eigen::Vector3f(0.01f, 0.02f, 0.028f));
  DchParams params = dch_preset("schulz2017-grasp");
  params.band_half_width_m = 0.004;
  const Eigen::Matrix3f rotation =
      Eigen::AngleAxisf(0.7f, Eigen::Vector3f(0.3f, -0.5f, 0.8f).normalized()).toRotationMatrix();
  const Eigen::Vector3f translation(0.4f, -1.2f, 2.0f);
  PointCloud moved = tube;
  moved.points = (rotation * tube.points).colwise() + translation;
  moved.normals = rotation * tube.normals;
  DchParams moved_params = params;
  moved_params.frame.global_axis = rotation * params.frame.global_axis;
  for (const float angle : {0.0f, 1.1f}) {
    const DescriptorSet a = one(tube, p, params, angle);
    const DescriptorSet b = one(moved, p, moved_params, angle);
    EXPECT_LT((a.values - b.values).cwiseAbs().sum(), 0.05f) << "angle " << angle;
  }
}

TEST(DchGeometry, FullLineBandsSeeTheSphereAsConvexOnBothHalves) {
  const float R = 0.05f;
  const PointCloud ball = test::sphere(60000, R);
  const std::uint32_t p = test::closest_point(ball, Eigen::Vector3f(0, R, 0));
  DchParams params = fine_mean_params(0.02f);
  params.band_shape = BandShape::full_line;
  params.band_count = 4;
  const DescriptorSet set = one(ball, p, params);
  for (int band = 0; band < 4; ++band)
    for (int bin = 1; bin < params.distance_bins; ++bin)
      EXPECT_GT(set.values(band * params.distance_bins + bin, 0), 0.0f);
}

TEST(DchGeometry, EffectorFrameAlongMinusYEqualsTheGlobalPreset) {
  const PointCloud tube = test::cylinder_y(0.03f, 0.1f, 300, 150);
  const DchParams global = dch_preset("schulz2017-grasp");
  DchParams effector = global;
  effector.frame.kind = FrameKind::effector;
  std::vector<DescriptorQuery> a = queries_for_all_points(tube.size(), {0.0f, 0.8f});
  std::vector<DescriptorQuery> b = a;
  for (auto& q : b) q.effector_axis = Eigen::Vector3f(0, -1, 0);
  const DescriptorSet x = compute_dch(tube, a, global);
  const DescriptorSet y = compute_dch(tube, b, effector);
  ASSERT_EQ(x.status, y.status);
  // Same directions up to rounding of the frame angle: allow a few boundary flips in total.
  EXPECT_LT((x.values - y.values).cwiseAbs().sum() / static_cast<float>(a.size()), 1e-3f);
}

TEST(DchGeometry, LrfFrameFollowsTheCylinderAxisAndReportsDegenerateCases) {
  // On a long thin strip the direction of largest variance is the strip's length.
  PointCloud strip = test::plane_grid(40, 0.001f);
  std::vector<int> keep;
  for (Eigen::Index i = 0; i < strip.points.cols(); ++i)
    if (std::fabs(strip.points(1, i)) <= 0.0025f) keep.push_back(static_cast<int>(i));
  PointCloud thin;
  thin.points = strip.points(Eigen::all, keep);
  thin.normals = strip.normals(Eigen::all, keep);
  DchParams lrf = dch_preset("schulz2017-grasp");
  lrf.radius_m = 0.02;
  lrf.frame.kind = FrameKind::lrf;
  DchParams along_x = lrf;
  along_x.frame.kind = FrameKind::global;
  along_x.frame.global_axis = Eigen::Vector3f(1, 0, 0);
  DchParams along_minus_x = along_x;
  along_minus_x.frame.global_axis = Eigen::Vector3f(-1, 0, 0);
  const std::uint32_t centre = test::closest_point(thin, Eigen::Vector3f(0.004f, 0, 0));
  const auto l = one(thin, centre, lrf), gx = one(thin, centre, along_x),
             gmx = one(thin, centre, along_minus_x);
  ASSERT_EQ(l.status[0], DescriptorStatus::ok);
  EXPECT_TRUE(l.values.isApprox(gx.values) || l.values.isApprox(gmx.values));

  // An isolated point has no neighbourhood to define a frame.
  PointCloud lonely = thin;
  lonely.points.conservativeResize(3, lonely.points.cols() + 1);
  lonely.normals.conservativeResize(3, lonely.normals.cols() + 1);
  lonely.points.col(lonely.points.cols() - 1) << 5.0f, 5.0f, 5.0f;
  lonely.normals.col(lonely.normals.cols() - 1) << 0.0f, 0.0f, 1.0f;
  const auto isolated = one(lonely, static_cast<std::uint32_t>(lonely.points.cols() - 1), lrf);
  EXPECT_EQ(isolated.status[0], DescriptorStatus::too_few_neighbours);
  EXPECT_TRUE(isolated.values.array().isNaN().all());

  // A global axis parallel to the normal cannot orient the bands.
  DchParams vertical = along_x;
  vertical.frame.global_axis = Eigen::Vector3f(0, 0, 1);
  const auto degenerate = one(thin, centre, vertical);
  EXPECT_EQ(degenerate.status[0], DescriptorStatus::degenerate_frame);
}

}  // namespace
}  // namespace graspd
