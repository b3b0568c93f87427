// Bad input gets a clear error that names the problem.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <fstream>
#include <limits>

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

// No normals, or a broken one, is an error; a NaN normal marks an unknown one (PCL's mark), and
// only that point's descriptors are invalid (test_missing_normals.cpp has the whole contract).
TEST(BadInput, MissingOrBrokenNormals) {
  PointCloud plane = test::plane_grid(5, 0.01f);
  PointCloud bare = plane;
  bare.normals.resize(3, 0);
  expect_error([&] { compute_dch(bare, kOneQuery, {}); }, "no normals");
  PointCloud unknown = plane;
  unknown.normals.col(static_cast<Eigen::Index>(kOneQuery[0].point)).setConstant(std::nanf(""));
  EXPECT_EQ(compute_dch(unknown, kOneQuery, {}).status[0], DescriptorStatus::invalid_normal);
  plane.normals(0, 3) = std::numeric_limits<float>::infinity();
  expect_error([&] { compute_dch(plane, kOneQuery, {}); },
               "1 points have infinite or non-unit normals, the first point 3");
  DescriptorParams spin;
  spin.method = DescriptorMethod::spin_image;
  expect_error([&] { compute_descriptors(plane, kOneQuery, spin); }, "non-unit normals");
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
  expect_error([&] { read_point_cloud(truncated); }, "has only 3 bytes");
  const std::string all_nan = dir + "/nan.pcd";
  std::ofstream(all_nan) << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                            "WIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\nnan nan nan\nnan 0 0\n";
  expect_error([&] { read_point_cloud(all_nan); }, "no finite points");
  const std::string bad_ply = dir + "/bad.ply";
  std::ofstream(bad_ply) << "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\n"
                            "property float y\nend_header\n1 2\n3 4\n";
  expect_error([&] { read_point_cloud(bad_ply); }, "no x/y/z");
  // An element with no properties and a count near 2^64 takes no bytes: skipped at once (the
  // sanitized build used to spin through the count; found by the mesh fuzzer).
  const std::string empty_element = dir + "/empty_element.ply";
  std::ofstream(empty_element) << "ply\nformat ascii 1.0\nelement junk 18446744073709551615\n"
                                  "element vertex 1\nproperty float x\nproperty float y\n"
                                  "property float z\nend_header\n1 2 3\n";
  EXPECT_EQ(read_point_cloud(empty_element).size(), 1u);
}

long peak_rss_kb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss;
}

// A small file whose header declares hundreds of millions of points fails before anything is
// allocated for them (it used to reserve 2.4 GB for 200 million PLY vertices first), and a
// count over the caller's limit says so with its own exception type.
TEST(BadInput, HeadersThatDeclareMorePointsThanTheFileHolds) {
  const std::string dir = testing::TempDir();
  const std::string pcd_head =
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
      "WIDTH 200000000\nHEIGHT 1\nPOINTS 200000000\nDATA ";
  const std::string ply_head =
      "ply\nformat FORMAT 1.0\nelement vertex 4000000000\nproperty float x\n"
      "property float y\nproperty float z\nend_header\n";
  struct Case {
    std::string name, text;
  };
  std::vector<Case> cases = {
      {"ascii.pcd", pcd_head + "ascii\n1 2 3\n4 5 6\n"},
      {"binary.pcd", pcd_head + "binary\n" + std::string(24, '\0')},
      {"compressed.pcd", pcd_head + "binary_compressed\n" + std::string(16, '\0')},
      {"ascii.ply", ply_head},
      {"binary.ply", ply_head + std::string(24, '\0')},
      {"big.ply", ply_head + std::string(24, '\0')},
  };
  cases[3].text.replace(cases[3].text.find("FORMAT"), 6, "ascii");
  cases[3].text += "1 2 3\n";
  cases[4].text.replace(cases[4].text.find("FORMAT"), 6, "binary_little_endian");
  cases[5].text.replace(cases[5].text.find("FORMAT"), 6, "binary_big_endian");
  const long before_kb = peak_rss_kb();
  for (const Case& c : cases) {
    const std::string path = dir + "/declares_" + c.name;
    std::ofstream(path, std::ios::binary) << c.text;
    SCOPED_TRACE(c.name);
    expect_error([&] { read_point_cloud(path); }, "declares");
    // Over a caller's limit: its own type, whatever the file holds.
    EXPECT_THROW(read_point_cloud(path, nullptr, 1000), PointLimitExceeded);
  }
  EXPECT_LT(peak_rss_kb() - before_kb, 200 * 1024) << "KiB of peak RSS added by the readers";
  // A file that holds what it declares still reads, at the limit.
  const std::string fits = dir + "/fits.pcd";
  std::ofstream(fits) << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                         "WIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n1 2 3\n4 5 6";
  EXPECT_EQ(read_point_cloud(fits, nullptr, 2).size(), 2u);
  EXPECT_THROW(read_point_cloud(fits, nullptr, 1), PointLimitExceeded);
}

// Inputs the fuzzers found (tests/fuzz/regressions): each once crashed a reader or leaked an
// exception the callers do not expect.
TEST(BadInput, WhatTheFuzzersFound) {
  const std::string dir = testing::TempDir();
  const std::string head =
      "VERSION 0.7\nFIELDS x y z normal_y normal_z\nSIZE 4 4 4 4 4\n"
      "TYPE F F F F F\nCOUNT 1 1 1 1 1\nWIDTH 2\nHEIGHT 1\n";
  // Two of the three normal fields: wrote past the empty normal columns (heap overflow).
  const std::string partial = dir + "/partial_normals.pcd";
  std::ofstream(partial) << head << "POINTS 2\nDATA ascii\n1 2 3 0 1\n4 5 6 0 1\n";
  CloudLoadReport report;
  const PointCloud cloud = read_point_cloud(partial, &report);
  EXPECT_EQ(cloud.size(), 2u);
  EXPECT_FALSE(cloud.has_normals());
  EXPECT_FALSE(report.file_has_normals);
  // A VIEWPOINT that is not a number: std::stof's std::invalid_argument ("stof") escaped.
  const std::string viewpoint = dir + "/viewpoint.pcd";
  std::ofstream(viewpoint) << head << "VIEWPOINT p 0 0.5 1 0 0 0\nPOINTS 2\nDATA ascii\n"
                           << "1 2 3 0 1\n4 5 6 0 1\n";
  expect_error([&] { read_point_cloud(viewpoint); }, "bad VIEWPOINT value 'p'");
  // A negative count wrapped around to 2^64 − 1 points.
  const std::string negative = dir + "/negative.pcd";
  std::ofstream(negative) << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n"
                          << "COUNT 1 1 1\nWIDTH -1\nHEIGHT 1\nDATA ascii\n1 2 3\n";
  expect_error([&] { read_point_cloud(negative); }, "WIDTH must not be negative");
}

}  // namespace
}  // namespace graspd
