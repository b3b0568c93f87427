// roc.h — ROC curves, their area, a bootstrap interval, and the confusion counts at a threshold.
//
// Scores rank attempts (larger = more likely a success); labels are 1 success, 0 failure.
// Tied scores are one step of the curve: the curve goes diagonally across a tie, so the AUC is
// the trapezoid over it (a tie between a success and a failure counts one half, as in the
// Mann–Whitney statistic). All functions are deterministic; the bootstrap draws from a seeded
// std::mt19937_64 and maps each draw to an index by its remainder, so its result is the same
// on every platform.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace graspd {

struct RocPoint {
  double false_positive_rate = 0.0;
  double true_positive_rate = 0.0;
  double threshold = 0.0;  // attempts scoring >= threshold are called successes here
};

struct RocCurve {
  std::vector<RocPoint> points;  // from (0, 0) to (1, 1), one point per distinct score
  double auc = 0.0;
  std::size_t positives = 0, negatives = 0;
  bool constant_scores = false;  // every score equal: the ranking says nothing (AUC 0.5)
};

// Throws std::invalid_argument on size mismatch, a non-finite score, a label that is not 0/1,
// or when either class is missing (the curve is undefined then).
RocCurve roc_curve(const Eigen::VectorXd& scores, const std::vector<std::uint8_t>& labels);

struct AucInterval {
  double lower = 0.0, upper = 0.0;  // percentile interval
  int resamples = 0;
};

// The curve's pointwise interval: at each false positive rate of `fpr` (an even grid from 0 to
// 1), the percentile interval of the resampled curves' true positive rates there (vertical
// averaging; a curve crosses a tie diagonally, so its rate between two points is interpolated).
struct RocBand {
  std::vector<double> fpr, tpr_lower, tpr_upper;
};

struct RocBootstrap {
  AucInterval auc;
  RocBand band;
};

// Stratified bootstrap: each resample draws the successes and the failures with replacement
// from their own class, so every resample has both. `level` is the coverage (0.95).
AucInterval bootstrap_auc_interval(const Eigen::VectorXd& scores,
                                   const std::vector<std::uint8_t>& labels, int resamples = 2000,
                                   std::uint64_t seed = 1, double level = 0.95);
// The same resamples (the same seed gives the same AUC interval) with the curve's band on
// `band_points` rates (>= 2).
RocBootstrap bootstrap_roc(const Eigen::VectorXd& scores, const std::vector<std::uint8_t>& labels,
                           int resamples = 2000, std::uint64_t seed = 1, double level = 0.95,
                           int band_points = 51);

struct ThresholdMetrics {
  double threshold = 0.0;  // predicted success when score > threshold
  std::size_t true_positives = 0, false_positives = 0, true_negatives = 0, false_negatives = 0;
  double accuracy = 0.0, true_positive_rate = 0.0, false_positive_rate = 0.0;
  double precision = 0.0;  // 0 when nothing is predicted a success
};

ThresholdMetrics metrics_at_threshold(const Eigen::VectorXd& scores,
                                      const std::vector<std::uint8_t>& labels,
                                      double threshold = 0.0);

}  // namespace graspd
