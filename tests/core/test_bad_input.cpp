// Bad input gets a clear error that names the problem.
#include <gtest/gtest.h>

#include <fstream>

#include "core/features/compute_descriptors.h"
#include "core/io/cloud_io.h"
#include "synthetic_clouds.h"

namespace graspd {
namespace {

// Runs `f`, expects std::exception whose message contains `fragment`.
template <class F>
void expect_error(F f, const std::string& fragment) {
  try {
    f();
    ADD_FAILURE() << "expected an error mentioning '" << fragment << "'";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

const std::vector<DescriptorQuery> kOneQuery{{.point = 0}};

TEST(BadInput, EmptyCloud) {
  const PointCloud empty;
  expect_error([&] { compute_dch(empty, kOneQuery, {}); }, "empty");
  DescriptorParams shot;
  shot.method = DescriptorMethod::shot;
  expect_error([&] { compute_descriptors(empty, kOneQuery, shot); }, "empty");
}

TEST(BadInput, MissingOrNaNNormals) {
  PointCloud plane = test::plane_grid(5, 0.01f);
  PointCloud bare = plane;
  bare.normals.resize(3, 0);
  expect_error([&] { compute_dch(bare, kOneQuery, {}); }, "no normals");
  plane.normals(0, 3) = std::nanf("");
  expect_error([&] { compute_dch(plane, kOneQuery, {}); }, "1 points have NaN");
  DescriptorParams spin;
  spin.method = DescriptorMethod::spin_image;
  expect_error([&] { compute_descriptors(plane, kOneQuery, spin); }, "NaN");
}

TEST(BadInput, ParameterRanges) {
  const PointCloud plane = test::plane_grid(5, 0.01f);
  DchParams p;
  p.radius_m = 0.0;
  expect_error([&] { compute_dch(plane, kOneQuery, p); }, "radius must be a positive");
  p.radius_m = -0.01;
  expect_error([&] { compute_dch(plane, kOneQuery, p); }, "radius must be a positive");
  p = {};
  p.band_count = 0;
  expect_error([&] { compute_dch(plane, kOneQuery, p); }, "band count");
  p = {};
  p.band_half_width_m = 0.0;
  expect_error([&] { compute_dch(plane, kOneQuery, p); }, "half-width");
  p = {};
  p.bin_width_rad = -1.0;
  expect_error([&] { compute_dch(plane, kOneQuery, p); }, "bin width");
  p = {};
  p.angle_min_rad = 1.0;
  p.angle_max_rad = 0.5;
  expect_error([&] { compute_dch(plane, kOneQuery, p); }, "min < max");
  p = {};
  p.statistic = DchStatistic::mean_angle;
  p.distance_bins = 0;
  expect_error([&] { compute_dch(plane, kOneQuery, p); }, "distance bins");
  p = {};
  p.frame.global_axis = Eigen::Vector3f::Zero();
  expect_error([&] { compute_dch(plane, kOneQuery, p); }, "global frame axis");
  DescriptorParams fpfh;
  fpfh.method = DescriptorMethod::fpfh;
  fpfh.baseline.radius_m = 0.0;
  expect_error([&] { compute_descriptors(plane, kOneQuery, fpfh); }, "radius");
}

TEST(BadInput, Queries) {
  const PointCloud plane = test::plane_grid(5, 0.01f);
  const std::vector<DescriptorQuery> out_of_range{{.point = 1000}};
  expect_error([&] { compute_dch(plane, out_of_range, {}); }, "names point 1000");
  const std::vector<DescriptorQuery> nan_angle{{.point = 0, .angle_rad = std::nanf("")}};
  expect_error([&] { compute_dch(plane, nan_angle, {}); }, "non-finite angle");
  DchParams effector;
  effector.frame.kind = FrameKind::effector;
  expect_error([&] { compute_dch(plane, kOneQuery, effector); }, "effector axis");
  DescriptorParams shot;
  shot.method = DescriptorMethod::shot;
  expect_error([&] { compute_descriptors(plane, out_of_range, shot); }, "names point 1000");
}

TEST(BadInput, UnreadableFiles) {
  expect_error([] { read_point_cloud("/nonexistent/cloud.pcd"); }, "no such file");
  const std::string dir = testing::TempDir();
  const std::string empty = dir + "/empty.pcd";
  std::ofstream(empty).close();
  expect_error([&] { read_point_cloud(empty); }, "empty");
  const std::string garbage = dir + "/garbage.pcd";
  std::ofstream(garbage) << "this is not a point cloud\n";
  expect_error([&] { read_point_cloud(garbage); }, garbage);
  const std::string wrong = dir + "/cloud.xyz";
  std::ofstream(wrong) << "1 2 3\n";
  expect_error([&] { read_point_cloud(wrong); }, "unknown extension");
  const std::string truncated = dir + "/truncated.pcd";
  std::ofstream(truncated) << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                              "WIDTH 100\nHEIGHT 1\nPOINTS 100\nDATA binary\nabc";
  expect_error([&] { read_point_cloud(truncated); }, "shorter");
  const std::string all_nan = dir + "/nan.pcd";
  std::ofstream(all_nan) << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                            "WIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\nnan nan nan\nnan 0 0\n";
  expect_error([&] { read_point_cloud(all_nan); }, "no finite points");
  const std::string bad_ply = dir + "/bad.ply";
  std::ofstream(bad_ply) << "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\n"
                            "property float y\nend_header\n1 2\n3 4\n";
  expect_error([&] { read_point_cloud(bad_ply); }, "no x/y/z");
}

}  // namespace
}  // namespace graspd
