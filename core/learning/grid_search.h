// grid_search.h — choosing C and γ by stratified group cross-validation, then training on all.
//
// Each (C, γ) cell of the grid is scored by its mean validation AUC over the folds of
// group_folds.h (a fold whose validation part lacks a class is not scored and not counted);
// each fold's model is trained, scaling included, on the other folds only. The best cell has
// the highest mean AUC; ties go to the smaller C, then the smaller γ (the smoother model). The
// final model is trained with it on the whole set.
//
// The (cell, fold) trainings run in parallel on `threads` OpenMP threads (≤ 0: all cores),
// grouped by fold and γ: a group's trainings share one precomputed kernel (svm_classifier.h's
// RbfKernel, the same models as training each alone), computed once for its C values. Each
// training is deterministic and their results are combined in a fixed order, so the result is
// bit-identical for any thread count.
//
// The search also runs in parts, for a cluster: grid_search_size numbers its trainings (task =
// cell · folds + fold), score_grid_tasks runs any subset of them wherever, and
// finish_grid_search combines every task's score into the result train_with_grid_search gives,
// bit for bit.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "core/common/cancellation.h"
#include "core/learning/labelled_set.h"
#include "core/learning/svm_classifier.h"

namespace graspd {

struct SvmGrid {
  std::vector<double> c_values;
  std::vector<double> gamma_values;
  // C = 0.1·5^i for i < 6 and γ = 1e-5·15^j for j < 5: OpenCV's train_auto defaults (values up
  // to 500 and 0.6), the search that chose the paper authors' published models.
  static SvmGrid authors();
  // The same progressions with i, j = 0…9 (100 cells; the largest γ make every kernel value
  // vanish away from a support vector, which cross-validation then rejects).
  static SvmGrid extended();
};

// The grids by the names requests and flags give them ("authors", "extended"); nullopt for
// another name.
std::optional<SvmGrid> svm_grid_named(std::string_view name);

struct GridSearchParams {
  SvmGrid grid = SvmGrid::authors();
  int folds = 10;
  std::uint64_t seed = 1;  // of the fold assignment
  int threads = 0;         // ≤ 0: all cores
  SvmParams base;          // tolerance, cache and class balancing; C and γ come from the grid
  // Read before each training: once set, no new training starts and the search throws
  // Cancelled (cancellation.h). Not part of the result.
  StopFlag stop = nullptr;
};

struct GridCell {
  double c = 0.0, gamma = 0.0;
  double mean_auc = 0.0;  // over the scored folds
  int folds_scored = 0;
};

struct GridSearchResult {
  std::vector<GridCell> cells;  // C-major, in grid order
  GridCell best;
  int folds = 0, requested_folds = 0;  // folds used (fewer when there are few grasp points)
  SvmModel model;                      // trained on the whole set with the best cell
};

// Throws std::invalid_argument on an empty grid, a set check_labelled_set refuses, one class
// only, or too few grasp points for two folds (as do the three functions below).
GridSearchResult train_with_grid_search(const LabelledSet& set, const GridSearchParams& params);

// The trainings a search on `set` runs: cells × folds, the folds being those the data allows.
struct GridSearchSize {
  std::size_t cells = 0;
  int folds = 0, requested_folds = 0;
  std::size_t tasks() const { return cells * static_cast<std::size_t>(folds); }
};
GridSearchSize grid_search_size(const LabelledSet& set, const GridSearchParams& params);

// The validation AUC of each of `tasks` (each < grid_search_size(set, params).tasks()), in the
// order given; nullopt where the fold's validation part lacks a class and is not scored.
std::vector<std::optional<double>> score_grid_tasks(const LabelledSet& set,
                                                    const GridSearchParams& params,
                                                    const std::vector<std::size_t>& tasks);

// The search's result from every task's score (task_auc[task], as score_grid_tasks gives it):
// the cells' means, the best cell, and the final model trained on the whole set. Throws
// std::invalid_argument when task_auc does not hold one score per task.
GridSearchResult finish_grid_search(const LabelledSet& set, const GridSearchParams& params,
                                    const std::vector<std::optional<double>>& task_auc);

}  // namespace graspd
