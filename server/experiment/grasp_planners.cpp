// grasp_planners.cpp — see grasp_planners.h.
#include "server/experiment/grasp_planners.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "core/geometry/angles.h"

namespace graspd {
namespace {

AntipodalScore antipodal_score(const PointCloud& cloud, const GraspInput& candidate,
                               const AntipodalParams& p) {
  const Eigen::Matrix3f axes = effector_axes(candidate.normal, candidate.roll_deg);
  const Eigen::Vector3f approach = axes.col(0), closing = axes.col(1), across = axes.col(2);
  const Eigen::Vector3f centre =
      candidate.point + approach * static_cast<float>(p.grasp_depth_m - p.finger_length_m / 2.0);
  const float half_length = static_cast<float>(p.finger_length_m / 2.0);
  const float half_width = static_cast<float>(p.pad_half_width_m);
  const float half_opening = static_cast<float>(p.max_opening_m / 2.0);
  // The outermost point on either side of the centre, along the closing line.
  Eigen::Index plus = -1, minus = -1;
  float plus_y = 0.0f, minus_y = 0.0f;
  for (Eigen::Index i = 0; i < cloud.points.cols(); ++i) {
    const Eigen::Vector3f d = cloud.points.col(i) - centre;
    const float y = d.dot(closing);
    if (std::abs(d.dot(approach)) > half_length || std::abs(d.dot(across)) > half_width) continue;
    if (y > plus_y) plus = i, plus_y = y;
    if (y < minus_y) minus = i, minus_y = y;
  }
  AntipodalScore score;
  // No contact on a side, or the object wider than the open fingers there.
  if (plus < 0 || minus < 0 || plus_y > half_opening || -minus_y > half_opening) return score;
  const float cos_plus = cloud.normals.col(plus).dot(closing);
  const float cos_minus = -cloud.normals.col(minus).dot(closing);
  if (!std::isfinite(cos_plus) || !std::isfinite(cos_minus)) return score;
  score.alignment = 0.5 * (static_cast<double>(cos_plus) + cos_minus);
  const double cone = std::cos(p.friction_cone_deg * kRadiansPerDegree);
  score.passes = cos_plus >= cone && cos_minus >= cone;
  return score;
}

// Stable: higher first, NaN after every number.
void sort_by_score(std::vector<std::size_t>& order, const std::vector<double>& scores) {
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const bool a_nan = std::isnan(scores[a]), b_nan = std::isnan(scores[b]);
    if (a_nan != b_nan) return b_nan;
    return !a_nan && scores[a] > scores[b];
  });
}

}  // namespace

std::vector<AntipodalScore> antipodal_scores(const PointCloud& cloud,
                                             const std::vector<GraspInput>& candidates,
                                             const AntipodalParams& params) {
  std::vector<AntipodalScore> out;
  out.reserve(candidates.size());
  for (const GraspInput& candidate : candidates)
    out.push_back(antipodal_score(cloud, candidate, params));
  return out;
}

std::vector<std::size_t> random_ranking(std::size_t candidates, std::uint64_t seed) {
  std::vector<std::size_t> order(candidates);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::mt19937_64 rng(seed);
  // Fisher–Yates with a plain modulo of 64 random bits (bias below 1e-15 for these sizes):
  // <random>'s distributions differ between standard libraries.
  for (std::size_t i = candidates; i > 1; --i) std::swap(order[i - 1], order[rng() % i]);
  return order;
}

std::vector<std::size_t> score_ranking(const std::vector<double>& scores) {
  std::vector<std::size_t> order(scores.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  sort_by_score(order, scores);
  return order;
}

std::vector<std::size_t> filtered_ranking(const std::vector<AntipodalScore>& filter,
                                          const std::vector<double>& scores) {
  std::vector<std::size_t> passing, failing;
  for (std::size_t i = 0; i < filter.size(); ++i)
    (filter[i].passes ? passing : failing).push_back(i);
  sort_by_score(passing, scores);
  sort_by_score(failing, scores);
  passing.insert(passing.end(), failing.begin(), failing.end());
  return passing;
}

std::pair<double, double> wilson_interval(std::size_t successes, std::size_t trials) {
  if (trials == 0) return {0.0, 1.0};
  constexpr double z = 1.959963984540054;
  const double n = static_cast<double>(trials);
  const double p = static_cast<double>(successes) / n;
  const double centre = (p + z * z / (2 * n)) / (1 + z * z / n);
  const double half = z / (1 + z * z / n) * std::sqrt(p * (1 - p) / n + z * z / (4 * n * n));
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

}  // namespace graspd
