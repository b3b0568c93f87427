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
  check_inputs(scores, labels);
  if (resamples < 1) throw std::invalid_argument("bootstrap: at least one resample");
  if (!(level > 0.0 && level < 1.0)) throw std::invalid_argument("bootstrap: level in (0, 1)");
  std::vector<double> success_scores, failure_scores;
  for (std::size_t i = 0; i < labels.size(); ++i)
    (labels[i] ? success_scores : failure_scores).push_back(scores[static_cast<Eigen::Index>(i)]);
  if (success_scores.empty() || failure_scores.empty())
    throw std::invalid_argument("bootstrap: the scored set needs successes and failures");

  std::mt19937_64 rng(seed);
  std::vector<double> aucs(static_cast<std::size_t>(resamples));
  std::vector<std::pair<double, std::uint8_t>> sample(labels.size());
  for (double& auc : aucs) {
    std::size_t k = 0;
    for (std::size_t i = 0; i < success_scores.size(); ++i)
      sample[k++] = {success_scores[draw_index(rng, success_scores.size())], 1};
    for (std::size_t i = 0; i < failure_scores.size(); ++i)
      sample[k++] = {failure_scores[draw_index(rng, failure_scores.size())], 0};
    std::sort(sample.begin(), sample.end(),
              [](const auto& a, const auto& b) { return a.first > b.first; });
    auc = auc_of_sorted(sample, success_scores.size(), failure_scores.size());
  }
  std::sort(aucs.begin(), aucs.end());
  // Percentiles by the nearest rank, so every bound is an AUC some resample had.
  const auto rank = [&](double q) {
    const double position = std::ceil(q * static_cast<double>(resamples)) - 1.0;
    return aucs[static_cast<std::size_t>(std::clamp(position, 0.0, resamples - 1.0))];
  };
  const double tail = (1.0 - level) / 2.0;
  return {rank(tail), rank(1.0 - tail), resamples};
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
