// grasp_experiment.h — the paper's learning experiment (Section 7) on a grasp data set: train a
// classifier on some objects' attempts, rank a held-out object's attempts, and measure the
// ranking by its ROC curve.
//
// The data set is one sweep per angle set (the paper's "4" and "5"), each a plan and its
// records. An experiment trains on the executed attempts (success or failed; unfeasible ones
// are left out) of the training objects in one angle set and tests on the executed attempts of
// the test objects in another (4→4, 5→5, 4→5, 5→4). For every feature row
// (attempt_features.h) it runs the grid search of core/learning (stratified folds that keep
// the rolls of a grasp point together), trains on the whole training set, scores the test set,
// and reports the ROC curve, its AUC with a bootstrap interval, and the confusion counts at
// the SVM's own threshold (decision value 0). Invalid descriptors are left out and counted.
//
// Deterministic for the same data set and options, whatever the thread count.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/features/descriptor.h"
#include "core/learning/grid_search.h"
#include "core/learning/roc.h"
#include "physics/simulation/grasp_attempt.h"
#include "physics/sweeps/sweep.h"

namespace graspd {

struct AngleSetData {
  AngleSet angles = AngleSet::four;
  SweepPlan plan;
  std::vector<GraspRecord> records;  // one per planned attempt, in plan order
};

struct ExperimentSpec {
  std::string name;  // "4→4"
  AngleSet train_angles = AngleSet::four, test_angles = AngleSet::four;
};

// The paper's four: 4→4, 5→5, 4→5, 5→4.
std::vector<ExperimentSpec> paper_experiments();

struct ExperimentOptions {
  std::vector<std::string> train_objects{"can", "drill"};
  std::vector<std::string> test_objects{"hammer"};
  std::vector<std::string> rows;  // feature rows; empty: all of feature_row_names()
  GridSearchParams search;        // its threads are set from `threads`
  int bootstrap_resamples = 2000;
  int top_k = 3;           // grasps the model picks per test pose (TopPicks)
  std::uint64_t seed = 1;  // of the folds and the bootstrap
  int threads = 0;         // ≤ 0: all cores
};

// The trained model used as a grasp planner on the test set: per test pose, the top k of all
// candidate (point, roll) pairs by decision value, unfeasible ones included; picking at random
// would succeed at candidate_successes / candidates.
struct TopPicks {
  int k = 3;
  std::size_t picked = 0, picked_successes = 0;
  std::size_t candidates = 0, candidate_successes = 0;
};

struct RowResult {
  std::string row;
  std::size_t n_train = 0, n_test = 0;  // attempts used
  std::size_t train_successes = 0, test_successes = 0;
  std::size_t train_excluded = 0, test_excluded = 0;  // invalid descriptors left out
  int dim = 0;
  GridSearchResult search;  // cells, best cell, folds used, the trained model
  RocCurve roc;             // on the test set
  AucInterval auc_ci;
  RocBand roc_band;                 // the curve's pointwise interval, same resamples as auc_ci
  ThresholdMetrics at_threshold;    // decision value 0
  std::vector<double> test_scores;  // decision values of the test attempts used, in plan order
  std::vector<std::uint8_t> test_labels;  // their outcomes (1 success), in the same order
  TopPicks top;
};

struct ExperimentResult {
  ExperimentSpec spec;
  std::vector<RowResult> rows;
};

// What the four experiments share, computed once on first use: each feature row of each angle
// set, and each training set's grid search (4→4 and 4→5 train the same model). With a `stop`
// flag, the feature computation (between poses) and the grid searches (between trainings)
// throw Cancelled once it is set. Not thread-safe; the data must outlive it.
class ExperimentCache {
 public:
  explicit ExperimentCache(int threads = 0, StopFlag stop = nullptr)
      : threads_(threads), stop_(stop) {}
  [[nodiscard]] StopFlag stop() const { return stop_; }
  const DescriptorSet& features(const AngleSetData& set, const std::string& row);
  // The grid search of (train_angles, row) on `train`: from the scores given to use_scores when
  // there are some (search_shard.h), else by train_with_grid_search.
  const GridSearchResult& search(AngleSet train_angles, const std::string& row,
                                 const LabelledSet& train, const GridSearchParams& params);
  // Forgets the grid searches (not the features): for another choice of training objects.
  void forget_searches() {
    searches_.clear();
    scores_.clear();
  }
  // Every training's score of the search of (train_angles, row), computed elsewhere.
  void use_scores(AngleSet train_angles, const std::string& row,
                  std::vector<std::optional<double>> task_auc);

 private:
  using Key = std::pair<AngleSet, std::string>;  // (angle set, row)
  int threads_;
  StopFlag stop_;
  std::map<Key, DescriptorSet> features_;
  std::map<Key, GridSearchResult> searches_;
  std::map<Key, std::vector<std::optional<double>>> scores_;
};

// The grid searches the experiments of `specs` run, as (training angle set, row) pairs: the
// training angle sets in the order the specs first name them, each with every row of `options`.
std::vector<std::pair<AngleSet, std::string>> experiment_searches(
    const std::vector<ExperimentSpec>& specs, const ExperimentOptions& options);

// The training set of a search: the executed attempts of the training objects in the angle set
// `train_angles`, with finite features of `row` (invalid descriptors counted and left out).
ValidColumns experiment_training_set(const std::vector<AngleSetData>& data, AngleSet train_angles,
                                     const std::string& row, const ExperimentOptions& options,
                                     ExperimentCache& cache);

// options.search with the experiment's seed and thread count.
GridSearchParams experiment_search_params(const ExperimentOptions& options);

// One experiment. Throws std::invalid_argument on an unknown angle set or row, and passes on
// what learning throws (one class only in the training or test attempts, too few grasp points
// for two folds).
ExperimentResult run_experiment(const std::vector<AngleSetData>& data, const ExperimentSpec& spec,
                                const ExperimentOptions& options, ExperimentCache& cache);

// Every experiment of `specs` on `data`.
std::vector<ExperimentResult> run_experiments(const std::vector<AngleSetData>& data,
                                              const std::vector<ExperimentSpec>& specs,
                                              const ExperimentOptions& options,
                                              ExperimentCache& cache);

// The grasp point an attempt belongs to, as a group id for the folds: (pose, point).
std::int64_t grasp_point_group(const SweepPlan& plan, std::size_t attempt);

}  // namespace graspd
