// roc.cpp — ROC by sorting once and walking the tie groups.
#include "core/learning/roc.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>

namespace graspd {
namespace {

void check_inputs(const Eigen::VectorXd& scores, const std::vector<std::uint8_t>& labels) {
  if (static_cast<std::size_t>(scores.size()) != labels.size())
    throw std::invalid_argument("roc: " + std::to_string(scores.size()) + " scores for " +
                                std::to_string(labels.size()) + " labels");
  if (!scores.allFinite()) throw std::invalid_argument("roc: a score is NaN or infinite");
  for (std::uint8_t label : labels)
    if (label > 1) throw std::invalid_argument("roc: a label is neither 0 nor 1");
}

// The area under the curve only, without the points (the bootstrap's inner loop).
double auc_of_sorted(const std::vector<std::pair<double, std::uint8_t>>& by_score,
                     std::size_t positives, std::size_t negatives) {
  double area = 0.0, tp = 0.0;
  for (std::size_t i = 0; i < by_score.size();) {
    double tie_tp = 0.0, tie_fp = 0.0;
    const double score = by_score[i].first;
    for (; i < by_score.size() && by_score[i].first == score; ++i)
      (by_score[i].second ? tie_tp : tie_fp) += 1.0;
    area += tie_fp * (tp + tie_tp / 2.0);
    tp += tie_tp;
  }
  return area / (static_cast<double>(positives) * static_cast<double>(negatives));
}

std::vector<std::pair<double, std::uint8_t>> sorted_by_score(
    const Eigen::VectorXd& scores, const std::vector<std::uint8_t>& labels) {
  std::vector<std::pair<double, std::uint8_t>> by_score(labels.size());
  for (std::size_t i = 0; i < labels.size(); ++i)
    by_score[i] = {scores[static_cast<Eigen::Index>(i)], labels[i]};
  std::sort(by_score.begin(), by_score.end(),
            [](const auto& a, const auto& b) { return a.first > b.first; });
  return by_score;
}

// The true positive rate of a sorted sample's curve at each rate of `grid` (increasing), into
// `out[g]`: the curve's points are walked once; between two points (a tie group) the curve is
// the straight line.
void tpr_on_grid(const std::vector<std::pair<double, std::uint8_t>>& by_score, double positives,
                 double negatives, const std::vector<double>& grid, std::vector<double>& out) {
  double tp = 0.0, fp = 0.0;
  std::size_t g = 0;
  for (std::size_t i = 0; i < by_score.size() && g < grid.size();) {
    double tie_tp = 0.0, tie_fp = 0.0;
    const double score = by_score[i].first;
    for (; i < by_score.size() && by_score[i].first == score; ++i)
      (by_score[i].second ? tie_tp : tie_fp) += 1.0;
    const double x0 = fp / negatives, y0 = tp / positives;
    const double x1 = (fp + tie_fp) / negatives, y1 = (tp + tie_tp) / positives;
    // Every grid rate up to x1 lies on this segment. A rate equal to x1 is written again by
    // the segments that follow at the same rate, so it ends at the highest (the top of a
    // vertical run).
    for (std::size_t at = g; at < grid.size() && grid[at] <= x1; ++at)
      out[at] = x1 > x0 ? y0 + (y1 - y0) * (grid[at] - x0) / (x1 - x0) : y1;
    while (g < grid.size() && grid[g] < x1) ++g;
    tp += tie_tp;
    fp += tie_fp;
  }
  for (; g < grid.size(); ++g) out[g] = 1.0;
}

// The nearest-rank percentile of sorted values, so every bound is a value some resample had.
double nearest_rank(const std::vector<double>& sorted, double q) {
  const double position = std::ceil(q * static_cast<double>(sorted.size())) - 1.0;
  return sorted[static_cast<std::size_t>(
      std::clamp(position, 0.0, static_cast<double>(sorted.size()) - 1.0))];
}

// An index in [0, n) from a 64-bit draw. The modulo's bias (n / 2^64) is far below anything a
// bootstrap can show, and unlike std::uniform_int_distribution it is the same in every
// standard library.
std::size_t draw_index(std::mt19937_64& rng, std::size_t n) {
  return static_cast<std::size_t>(rng() % n);
}

}  // namespace

RocCurve roc_curve(const Eigen::VectorXd& scores, const std::vector<std::uint8_t>& labels) {
  check_inputs(scores, labels);
  RocCurve curve;
  for (std::uint8_t label : labels) (label ? curve.positives : curve.negatives) += 1;
  if (curve.positives == 0 || curve.negatives == 0)
    throw std::invalid_argument(std::string("roc: the scored set has no ") +
                                (curve.positives == 0 ? "successes" : "failures"));
  const auto by_score = sorted_by_score(scores, labels);
  const double p = static_cast<double>(curve.positives), n = static_cast<double>(curve.negatives);
  curve.points.push_back({0.0, 0.0, std::numeric_limits<double>::infinity()});
  double tp = 0.0, fp = 0.0;
  for (std::size_t i = 0; i < by_score.size();) {
    const double score = by_score[i].first;
    for (; i < by_score.size() && by_score[i].first == score; ++i)
      (by_score[i].second ? tp : fp) += 1.0;
    curve.points.push_back({fp / n, tp / p, score});
  }
  curve.auc = auc_of_sorted(by_score, curve.positives, curve.negatives);
  curve.constant_scores = by_score.front().first == by_score.back().first;
  return curve;
}

AucInterval bootstrap_auc_interval(const Eigen::VectorXd& scores,
                                   const std::vector<std::uint8_t>& labels, int resamples,
                                   std::uint64_t seed, double level) {
  return bootstrap_roc(scores, labels, resamples, seed, level, 2).auc;
}

RocBootstrap bootstrap_roc(const Eigen::VectorXd& scores, const std::vector<std::uint8_t>& labels,
                           int resamples, std::uint64_t seed, double level, int band_points) {
  check_inputs(scores, labels);
  if (resamples < 1) throw std::invalid_argument("bootstrap: at least one resample");
  if (!(level > 0.0 && level < 1.0)) throw std::invalid_argument("bootstrap: level in (0, 1)");
  if (band_points < 2) throw std::invalid_argument("bootstrap: a band of at least 2 rates");
  std::vector<double> success_scores, failure_scores;
  for (std::size_t i = 0; i < labels.size(); ++i)
    (labels[i] ? success_scores : failure_scores).push_back(scores[static_cast<Eigen::Index>(i)]);
  if (success_scores.empty() || failure_scores.empty())
    throw std::invalid_argument("bootstrap: the scored set needs successes and failures");
  const auto points = static_cast<std::size_t>(band_points);
  RocBootstrap out;
  out.band.fpr.resize(points);
  for (std::size_t g = 0; g < points; ++g)
    out.band.fpr[g] = static_cast<double>(g) / static_cast<double>(points - 1);

  std::mt19937_64 rng(seed);
  const auto n = static_cast<std::size_t>(resamples);
  std::vector<double> aucs(n);
  std::vector<std::vector<double>> tpr_at(points, std::vector<double>(n));  // [rate][resample]
  std::vector<double> curve(points);
  std::vector<std::pair<double, std::uint8_t>> sample(labels.size());
  for (std::size_t r = 0; r < n; ++r) {
    std::size_t k = 0;
    for (std::size_t i = 0; i < success_scores.size(); ++i)
      sample[k++] = {success_scores[draw_index(rng, success_scores.size())], 1};
    for (std::size_t i = 0; i < failure_scores.size(); ++i)
      sample[k++] = {failure_scores[draw_index(rng, failure_scores.size())], 0};
    std::sort(sample.begin(), sample.end(),
              [](const auto& a, const auto& b) { return a.first > b.first; });
    aucs[r] = auc_of_sorted(sample, success_scores.size(), failure_scores.size());
    tpr_on_grid(sample, static_cast<double>(success_scores.size()),
                static_cast<double>(failure_scores.size()), out.band.fpr, curve);
    for (std::size_t g = 0; g < points; ++g) tpr_at[g][r] = curve[g];
  }
  const double tail = (1.0 - level) / 2.0;
  std::sort(aucs.begin(), aucs.end());
  out.auc = {nearest_rank(aucs, tail), nearest_rank(aucs, 1.0 - tail), resamples};
  for (std::vector<double>& rates : tpr_at) {
    std::sort(rates.begin(), rates.end());
    out.band.tpr_lower.push_back(nearest_rank(rates, tail));
    out.band.tpr_upper.push_back(nearest_rank(rates, 1.0 - tail));
  }
  return out;
}

ThresholdMetrics metrics_at_threshold(const Eigen::VectorXd& scores,
                                      const std::vector<std::uint8_t>& labels, double threshold) {
  check_inputs(scores, labels);
  ThresholdMetrics m;
  m.threshold = threshold;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const bool predicted = scores[static_cast<Eigen::Index>(i)] > threshold;
    if (labels[i])
      (predicted ? m.true_positives : m.false_negatives) += 1;
    else
      (predicted ? m.false_positives : m.true_negatives) += 1;
  }
  const auto ratio = [](std::size_t a, std::size_t b) {
    return b == 0 ? 0.0 : static_cast<double>(a) / static_cast<double>(b);
  };
  m.accuracy = ratio(m.true_positives + m.true_negatives, labels.size());
  m.true_positive_rate = ratio(m.true_positives, m.true_positives + m.false_negatives);
  m.false_positive_rate = ratio(m.false_positives, m.false_positives + m.true_negatives);
  m.precision = ratio(m.true_positives, m.true_positives + m.false_positives);
  return m;
}

}  // namespace graspd
