// The authors' grasp-point sampler and its parts: k-means, DBSCAN (clusters, noise, border
// points), label classes on a cloud with distinct surfaces, determinism and bad input.
#include <gtest/gtest.h>

#include "core/sampling/dbscan.h"
#include "core/sampling/kmeans.h"
#include "core/sampling/label_grasp_points.h"
#include "synthetic_clouds.h"

namespace graspd {
namespace {

TEST(Dbscan, SeparatesDenseBlobsAndLeavesIsolatedPointsAsNoise) {
  Eigen::Matrix3Xf points(3, 0);
  auto add = [&](const Eigen::Vector3f& p) {
    points.conservativeResize(3, points.cols() + 1);
    points.col(points.cols() - 1) = p;
  };
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j) {
      add(Eigen::Vector3f(0.002f * static_cast<float>(i), 0.002f * static_cast<float>(j), 0));
      add(Eigen::Vector3f(0.5f + 0.002f * static_cast<float>(i), 0.002f * static_cast<float>(j),
                          0));
    }
  add(Eigen::Vector3f(0.25f, 0.25f, 0.25f));  // alone
  const std::vector<int> labels = dbscan(points, 0.005f, 5);
  ASSERT_EQ(labels.size(), 201u);
  EXPECT_EQ(labels[0], 0);
  EXPECT_EQ(labels[1], 1);
  EXPECT_EQ(labels[200], kDbscanNoise);
  for (std::size_t i = 0; i < 200; ++i) EXPECT_EQ(labels[i], static_cast<int>(i % 2)) << i;
  EXPECT_EQ(dbscan(points, 0.005f, 5), labels);
  // With a larger minimum no point is a core point.
  const std::vector<int> none = dbscan(points, 0.005f, 100);
  EXPECT_EQ(std::count(none.begin(), none.end(), kDbscanNoise), 201);
  EXPECT_THROW(dbscan(points, 0.0f, 5), std::invalid_argument);
  EXPECT_THROW(dbscan(points, 0.01f, 0), std::invalid_argument);
}

TEST(KMeans, FindsTwoSeparatedGroupsDeterministically) {
  Eigen::MatrixXf features(2, 40);
  for (int i = 0; i < 40; ++i) {
    features(0, i) = i < 20 ? 0.0f : 10.0f;
    features(1, i) = 0.01f * static_cast<float>(i % 20);
  }
  const KMeansResult a = kmeans(features, {2, 30, 7}), b = kmeans(features, {2, 30, 7});
  EXPECT_EQ(a.labels, b.labels);
  for (int i = 1; i < 40; ++i) EXPECT_EQ(a.labels[i] == a.labels[0], i < 20) << i;
  EXPECT_THROW(kmeans(Eigen::MatrixXf(2, 0), {2, 30, 1}), std::invalid_argument);
}

TEST(LabelGraspPoints, EverySurfaceOfABoxCornerGetsAPointAtItsCentroid) {
  // Two faces of a box meeting at an edge, 2 mm spacing: a top (normal +z) and a front (+x).
  PointCloud cloud;
  std::vector<Eigen::Vector3f> p, n;
  for (int i = 0; i < 30; ++i)
    for (int j = 0; j < 30; ++j) {
      const float a = 0.002f * static_cast<float>(i), b = 0.002f * static_cast<float>(j);
      p.emplace_back(-a, b, 0.0f);
      n.emplace_back(0.0f, 0.0f, 1.0f);
      p.emplace_back(0.0f, b, -0.002f - a);
      n.emplace_back(1.0f, 0.0f, 0.0f);
    }
  cloud.points.resize(3, static_cast<Eigen::Index>(p.size()));
  cloud.normals.resize(3, static_cast<Eigen::Index>(n.size()));
  for (std::size_t i = 0; i < p.size(); ++i) {
    cloud.points.col(static_cast<Eigen::Index>(i)) = p[i];
    cloud.normals.col(static_cast<Eigen::Index>(i)) = n[i];
  }
  LabelGraspPointParams params;
  params.label_classes = 4;
  const LabelGraspPoints a = sample_grasp_points_by_labels(cloud, params, 1);
  const LabelGraspPoints b = sample_grasp_points_by_labels(cloud, params, 2);
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    EXPECT_EQ(a.points[i].position, b.points[i].position);  // any thread count
    EXPECT_EQ(a.points[i].nearest, b.points[i].nearest);
  }
  ASSERT_GE(a.points.size(), 2u);
  bool top = false, front = false;
  for (const GraspPoint& g : a.points) {
    EXPECT_NEAR(g.normal.norm(), 1.0f, 1e-5f);
    EXPECT_GE(g.members, 30u);
    top |= g.normal.z() > 0.9f;
    front |= g.normal.x() > 0.9f;
    // A centroid lies within its cluster's extent (off the surface where a cluster spans the
    // edge, as the authors' centroids do); `nearest` is the member closest to it.
    EXPECT_LT((cloud.points.col(g.nearest) - g.position).norm(), 0.03f);
  }
  EXPECT_TRUE(top);
  EXPECT_TRUE(front);
  PointCloud bare;
  bare.points = cloud.points;  // no normals
  EXPECT_THROW(sample_grasp_points_by_labels(bare), std::invalid_argument);
}

}  // namespace
}  // namespace graspd
