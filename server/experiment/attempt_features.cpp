// attempt_features.cpp — per-pose descriptor batches scattered back into attempt order.
#include "server/experiment/attempt_features.h"

#include <cmath>
#include <stdexcept>

#include "core/features/compute_descriptors.h"
#include "core/geometry/angles.h"

namespace graspd {
namespace {

DescriptorParams descriptor_params(DescriptorMethod method) {
  DescriptorParams params;
  params.method = method;
  params.dch = dch_preset("schulz2017-grasp");
  params.dch.frame.kind = FrameKind::effector;
  params.baseline.radius_m = params.dch.radius_m;
  return params;
}

Eigen::MatrixXf roll_features(const std::vector<GraspQuery>& queries) {
  Eigen::MatrixXf roll(2, static_cast<Eigen::Index>(queries.size()));
  for (std::size_t q = 0; q < queries.size(); ++q) {
    const double twice = 2.0 * queries[q].roll_deg * kRadiansPerDegree;
    roll(0, static_cast<Eigen::Index>(q)) = static_cast<float>(std::sin(twice));
    roll(1, static_cast<Eigen::Index>(q)) = static_cast<float>(std::cos(twice));
  }
  return roll;
}

}  // namespace

const std::vector<FeatureRowInfo>& feature_rows() {
  using M = DescriptorMethod;
  static const std::vector<FeatureRowInfo> rows{
      {FeatureRow::dch, "dch", M::dch, false},
      {FeatureRow::shot, "shot", M::shot, false},
      {FeatureRow::spin, "spin", M::spin_image, false},
      {FeatureRow::fpfh, "fpfh", M::fpfh, false},
      {FeatureRow::shot_roll, "shot+roll", M::shot, true},
      {FeatureRow::spin_roll, "spin+roll", M::spin_image, true},
      {FeatureRow::fpfh_roll, "fpfh+roll", M::fpfh, true},
      {FeatureRow::roll, "roll", std::nullopt, true}};
  return rows;
}

const FeatureRowInfo& feature_row_info(FeatureRow row) {
  return feature_rows().at(static_cast<std::size_t>(row));
}

std::optional<FeatureRow> parse_feature_row(std::string_view name) {
  for (const FeatureRowInfo& info : feature_rows())
    if (name == info.name) return info.row;
  return std::nullopt;
}

const std::vector<std::string>& feature_row_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const FeatureRowInfo& info : feature_rows()) out.emplace_back(info.name);
    return out;
  }();
  return names;
}

bool is_feature_row(const std::string& name) {
  return parse_feature_row(name).has_value();
}

double feature_support_radius_m() {
  return dch_preset("schulz2017-grasp").radius_m;
}

Eigen::Vector3f effector_reference_axis(const Eigen::Vector3f& normal, double roll_deg) {
  return effector_axes(normal, roll_deg).col(2);
}

DescriptorSet grasp_features(const PointCloud& cloud, const std::vector<GraspQuery>& queries,
                             const std::string& row, int threads) {
  const std::optional<FeatureRow> parsed = parse_feature_row(row);
  if (!parsed) throw std::invalid_argument("unknown feature row '" + row + "'");
  const FeatureRowInfo& info = feature_row_info(*parsed);
  const Eigen::MatrixXf roll = roll_features(queries);
  if (!info.descriptor) {
    DescriptorSet out;
    out.values = roll;
    out.status.assign(queries.size(), DescriptorStatus::ok);
    return out;
  }
  std::vector<DescriptorQuery> descriptor_queries;
  for (const GraspQuery& q : queries)
    descriptor_queries.push_back({q.point, 0.0f, effector_reference_axis(q.normal, q.roll_deg)});
  DescriptorSet out = compute_descriptors(cloud, descriptor_queries,
                                          descriptor_params(*info.descriptor), {threads, {}});
  if (!info.roll) return out;
  Eigen::MatrixXf joined(out.values.rows() + 2, out.values.cols());
  joined << out.values, roll;
  out.values = std::move(joined);
  return out;
}

DescriptorSet attempt_features(const SweepPlan& plan, const std::string& row, int threads,
                               StopFlag stop) {
  if (!is_feature_row(row)) throw std::invalid_argument("unknown feature row '" + row + "'");
  DescriptorSet out;
  out.status.assign(plan.attempts.size(), DescriptorStatus::ok);
  // Pose by pose on the pose's own cloud, scattered back into attempt order.
  for (std::size_t pose = 0; pose < plan.poses.size(); ++pose) {
    throw_if_stopped(stop);
    std::vector<std::size_t> attempts;
    std::vector<GraspQuery> queries;
    for (std::size_t a = 0; a < plan.attempts.size(); ++a) {
      if (plan.attempt_pose[a] != pose) continue;
      const GraspInput& in = plan.attempts[a];
      attempts.push_back(a);
      queries.push_back({in.cloud_index, in.normal, in.roll_deg});
    }
    if (queries.empty()) continue;
    const DescriptorSet batch = grasp_features(*plan.poses[pose].cloud, queries, row, threads);
    if (out.values.size() == 0)
      out.values.resize(batch.values.rows(), static_cast<Eigen::Index>(plan.attempts.size()));
    for (std::size_t k = 0; k < attempts.size(); ++k) {
      out.values.col(static_cast<Eigen::Index>(attempts[k])) =
          batch.values.col(static_cast<Eigen::Index>(k));
      out.status[attempts[k]] = batch.status[k];
    }
  }
  return out;
}

}  // namespace graspd
