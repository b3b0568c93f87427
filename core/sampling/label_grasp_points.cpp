// label_grasp_points.cpp — see label_grasp_points.h.
#include "core/sampling/label_grasp_points.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/features/dch.h"
#include "core/sampling/dbscan.h"
#include "core/sampling/kmeans.h"

namespace graspd {
namespace {

// Mean of the normals whose x and y lie within one (population) standard deviation of the mean.
Eigen::Vector3f filtered_mean_normal(const PointCloud& cloud,
                                     const std::vector<std::uint32_t>& members) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero(), square = Eigen::Vector3d::Zero();
  for (const std::uint32_t i : members) {
    const Eigen::Vector3d n = cloud.normals.col(i).cast<double>();
    mean += n;
    square += n.cwiseProduct(n);
  }
  const auto count = static_cast<double>(members.size());
  mean /= count;
  const Eigen::Vector3d deviation =
      (square / count - mean.cwiseProduct(mean)).cwiseMax(0.0).cwiseSqrt();
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const std::uint32_t i : members) {
    const Eigen::Vector3d n = cloud.normals.col(i).cast<double>();
    if (std::abs(n.x() - mean.x()) <= deviation.x() && std::abs(n.y() - mean.y()) <= deviation.y())
      sum += n;
  }
  if (sum.norm() < 1e-9) sum = mean;  // every normal filtered out (or they cancel): plain mean
  return sum.normalized().cast<float>();
}

}  // namespace

LabelGraspPoints sample_grasp_points_by_labels(const PointCloud& cloud,
                                               const LabelGraspPointParams& params, int threads) {
  if (!cloud.has_normals()) throw std::invalid_argument("grasp points: the cloud has no normals");
  if (params.label_classes < 1 || params.dbscan_min_points < 1 || !(params.dbscan_eps_m > 0.0f) ||
      !(params.min_class_fraction >= 0.0 && params.min_class_fraction <= 1.0) ||
      !(params.min_cluster_fraction >= 0.0 && params.min_cluster_fraction <= 1.0))
    throw std::invalid_argument(
        "grasp points: label classes and DBSCAN points must be >= 1, eps > 0, fractions in 0…1");
  LabelGraspPoints out;
  out.point_class.assign(cloud.size(), -1);
  if (cloud.empty()) return out;

  const DescriptorSet labels = compute_dch(cloud, queries_for_all_points(cloud.size()),
                                           dch_preset("schulz2017-label"), {threads, {}});
  std::vector<std::uint32_t> valid;
  for (std::uint32_t i = 0; i < cloud.size(); ++i)
    if (labels.status[i] == DescriptorStatus::ok) valid.push_back(i);
  out.invalid_descriptors = cloud.size() - valid.size();
  if (valid.empty()) return out;
  const KMeansResult classes =
      kmeans(labels.values(Eigen::all, valid), {params.label_classes, 30, params.seed});
  for (std::size_t v = 0; v < valid.size(); ++v) out.point_class[valid[v]] = classes.labels[v];

  const auto class_floor = std::max(static_cast<double>(params.min_class_points),
                                    params.min_class_fraction * static_cast<double>(valid.size()));
  for (int c = 0; c < static_cast<int>(classes.centres.cols()); ++c) {
    std::vector<std::uint32_t> members;
    for (std::size_t v = 0; v < valid.size(); ++v)
      if (classes.labels[v] == c) members.push_back(valid[v]);
    if (static_cast<double>(members.size()) < class_floor) continue;
    ++out.classes_kept;
    const Eigen::Matrix3Xf positions = cloud.points(Eigen::all, members);
    const std::vector<int> cluster =
        dbscan(positions, params.dbscan_eps_m, params.dbscan_min_points);
    int clusters = 0;
    for (const int l : cluster) clusters = std::max(clusters, l + 1);
    for (int k = 0; k < clusters; ++k) {
      std::vector<std::uint32_t> in_cluster;
      Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
      for (std::size_t m = 0; m < members.size(); ++m)
        if (cluster[m] == k) {
          in_cluster.push_back(members[m]);
          centroid += cloud.points.col(members[m]).cast<double>();
        }
      if (static_cast<double>(in_cluster.size()) <
          params.min_cluster_fraction * static_cast<double>(members.size()))
        continue;
      GraspPoint g;
      g.position = (centroid / static_cast<double>(in_cluster.size())).cast<float>();
      g.normal = filtered_mean_normal(cloud, in_cluster);
      g.label_class = c;
      g.members = static_cast<std::uint32_t>(in_cluster.size());
      float best = std::numeric_limits<float>::max();
      for (const std::uint32_t i : in_cluster) {
        const float d = (cloud.points.col(i) - g.position).squaredNorm();
        if (d < best) {
          best = d;
          g.nearest = i;
        }
      }
      out.points.push_back(g);
    }
  }
  return out;
}

}  // namespace graspd
