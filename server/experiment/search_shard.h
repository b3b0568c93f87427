// search_shard.h — the learning stage's cross-validation trainings as a fixed partition, for
// running the experiments' grid searches as N independent jobs whose scores combine into exactly
// the unsharded run's results.
//
// The experiments run one grid search per (training angle set, feature row), in the order of
// experiment_searches; each search numbers its (cell, fold) trainings as grid_search.h does.
// Numbered through all the searches in that order, shard i of N holds the trainings whose number
// is i modulo N: round robin, so each shard gets its share of every search and of the costly
// large-C cells. A shard computes the features and folds itself from the records (both are
// deterministic), so it needs nothing from another shard.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "physics/sweeps/sweep_shard.h"
#include "server/experiment/grasp_experiment.h"

namespace graspd {

// Some of one search's training scores.
struct SearchScores {
  AngleSet train_angles = AngleSet::four;
  std::string row;
  GridSearchSize size;                     // the search's trainings (cells × folds)
  std::vector<std::size_t> tasks;          // the trainings scored, ascending
  std::vector<std::optional<double>> auc;  // their validation AUCs (nullopt: not scored)
};

// The trainings `shard` holds of every search the experiments of `specs` run, scored on
// options.threads threads; one entry per search, in search order (an entry may hold no task).
std::vector<SearchScores> score_search_shard(const std::vector<AngleSetData>& data,
                                             const std::vector<ExperimentSpec>& specs,
                                             const ExperimentOptions& options,
                                             ExperimentCache& cache, const SweepShard& shard);

// Hands the shards' scores (every shard's entries, in any order) to `cache`, so that
// run_experiments combines them instead of training again. Throws std::invalid_argument, and
// gives the cache nothing, when the scores are not every training of every search exactly once:
// a search or training missing or given twice, a search the experiments do not run, or a size
// other than the search's own (scores of other data or options).
void use_search_scores(const std::vector<AngleSetData>& data,
                       const std::vector<ExperimentSpec>& specs, const ExperimentOptions& options,
                       ExperimentCache& cache, const std::vector<SearchScores>& scores);

}  // namespace graspd
