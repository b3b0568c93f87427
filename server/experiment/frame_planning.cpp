// frame_planning.cpp — see frame_planning.h.
#include "server/experiment/frame_planning.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/sampling/voxel_sampling.h"
#include "server/experiment/attempt_features.h"

namespace graspd {
namespace {

bool near_copy(const Eigen::Vector3f& a, double roll_a, const Eigen::Vector3f& b, double roll_b,
               const FramePlanParams& params) {
  if (!((a - b).norm() < params.distinct_m)) return false;
  double apart = std::fmod(std::abs(roll_a - roll_b), 180.0);
  apart = std::min(apart, 180.0 - apart);
  return apart < params.distinct_deg;
}

}  // namespace

std::vector<double> model_scores(const SvmModel& model, const DescriptorSet& features,
                                 const std::string& row) {
  if (features.values.cols() > 0 && features.values.rows() != model.dim())
    throw std::invalid_argument("the model expects " + std::to_string(model.dim()) +
                                " features, the row '" + row + "' gives " +
                                std::to_string(features.values.rows()));
  std::vector<double> scores(static_cast<std::size_t>(features.values.cols()),
                             std::numeric_limits<double>::quiet_NaN());
  std::vector<Eigen::Index> finite;
  for (Eigen::Index c = 0; c < features.values.cols(); ++c)
    if (features.values.col(c).allFinite()) finite.push_back(c);
  Eigen::MatrixXf kept(features.values.rows(), static_cast<Eigen::Index>(finite.size()));
  for (std::size_t i = 0; i < finite.size(); ++i)
    kept.col(static_cast<Eigen::Index>(i)) = features.values.col(finite[i]);
  if (finite.empty()) return scores;
  const Eigen::VectorXd values = model.decision_values(kept);
  for (std::size_t i = 0; i < finite.size(); ++i)
    scores[static_cast<std::size_t>(finite[i])] = values(static_cast<Eigen::Index>(i));
  return scores;
}

FramePlan plan_frame(const PointCloud& cloud, std::vector<std::uint32_t> points,
                     const SvmModel& model, const std::string& row, const FramePlanParams& params) {
  FramePlan plan;
  if (points.empty())
    for (Eigen::Index i = 0; i < cloud.points.cols(); ++i)
      if (cloud.points.col(i).allFinite()) points.push_back(static_cast<std::uint32_t>(i));

  // The cloud the features see: the whole frame, or the points clear of the support.
  const PointCloud* features_cloud = &cloud;
  PointCloud object;
  std::vector<std::uint32_t> object_column;  // cloud column → column in `object`
  if (params.object_only) {
    plan.support = find_support_plane(cloud, params.support);
    const std::vector<std::uint32_t>& above = plan.support->above;
    object.points = cloud.points(Eigen::all, above);
    if (cloud.has_normals()) object.normals = cloud.normals(Eigen::all, above);
    object.sensor_origin = cloud.sensor_origin;
    object_column.assign(static_cast<std::size_t>(cloud.points.cols()),
                         std::numeric_limits<std::uint32_t>::max());
    for (std::size_t k = 0; k < above.size(); ++k)
      object_column[above[k]] = static_cast<std::uint32_t>(k);
    std::erase_if(points, [&](std::uint32_t p) {
      return object_column[p] == std::numeric_limits<std::uint32_t>::max();
    });
    features_cloud = &object;
  }
  if (params.spacing_m > 0.0f) points = voxel_representatives(cloud, points, params.spacing_m);
  plan.points = points;

  std::vector<GraspQuery> scorable;
  std::vector<std::size_t> scorable_candidate;
  for (std::size_t p = 0; p < points.size(); ++p)
    for (std::size_t a = 0; a < params.angles_deg.size(); ++a) {
      const Eigen::Vector3f normal = cloud.normals.col(points[p]);
      if (!normal.allFinite()) continue;  // no direction to approach along
      const std::uint32_t column = params.object_only ? object_column[points[p]] : points[p];
      scorable.push_back({column, normal, params.angles_deg[a]});
      scorable_candidate.push_back(p * params.angles_deg.size() + a);
    }
  plan.scores.assign(points.size() * params.angles_deg.size(), std::nullopt);
  if (!scorable.empty()) {
    const std::vector<double> scores =
        model_scores(model, grasp_features(*features_cloud, scorable, row, params.threads), row);
    for (std::size_t k = 0; k < scores.size(); ++k)
      if (std::isfinite(scores[k])) plan.scores[scorable_candidate[k]] = scores[k];
  }

  std::vector<std::pair<double, std::size_t>> order;  // (−score, candidate): best first, stable
  for (std::size_t c = 0; c < plan.scores.size(); ++c)
    if (plan.scores[c]) order.emplace_back(-*plan.scores[c], c);
  std::sort(order.begin(), order.end());
  const std::size_t angles = params.angles_deg.size();
  for (const auto& [negative_score, c] : order) {
    if (plan.best.size() >= static_cast<std::size_t>(std::max(params.top_k, 0))) break;
    const Eigen::Vector3f at = cloud.points.col(points[c / angles]);
    const double roll = params.angles_deg[c % angles];
    const bool copy = std::any_of(plan.best.begin(), plan.best.end(), [&](std::size_t b) {
      return near_copy(at, roll, cloud.points.col(points[b / angles]),
                       params.angles_deg[b % angles], params);
    });
    if (!copy) plan.best.push_back(c);
  }
  return plan;
}

}  // namespace graspd
