// grid_search.cpp — (cell × fold) trainings in parallel, combined in grid order.
#include "core/learning/grid_search.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/common/parallel.h"
#include "core/learning/group_folds.h"
#include "core/learning/roc.h"

namespace graspd {

namespace {

std::vector<double> progression(double first, double ratio, int count) {
  std::vector<double> values;
  for (int i = 0; i < count; ++i) values.push_back(first * std::pow(ratio, i));
  return values;
}

}  // namespace

SvmGrid SvmGrid::authors() {
  return {progression(0.1, 5.0, 6), progression(1e-5, 15.0, 5)};
}
SvmGrid SvmGrid::extended() {
  return {progression(0.1, 5.0, 10), progression(1e-5, 15.0, 10)};
}

GridSearchResult train_with_grid_search(const LabelledSet& set, const GridSearchParams& params) {
  check_labelled_set(set);
  if (params.grid.c_values.empty() || params.grid.gamma_values.empty())
    throw std::invalid_argument("grid search: the grid is empty");
  if (set.size() == 0) throw std::invalid_argument("grid search: the training set is empty");
  const GroupFolds folds =
      stratified_group_folds(set.labels, set.groups, params.folds, params.seed);

  // Each fold's training and validation columns, copied once for all the cells.
  std::vector<LabelledSet> train_of, validate_of;
  for (int f = 0; f < folds.folds; ++f) {
    std::vector<std::size_t> train, validate;
    for (std::size_t i = 0; i < set.size(); ++i)
      (folds.fold_of[i] == f ? validate : train).push_back(i);
    train_of.push_back(select_columns(set, train));
    validate_of.push_back(select_columns(set, validate));
  }

  const std::size_t n_gamma = params.grid.gamma_values.size();
  const std::size_t cells = params.grid.c_values.size() * n_gamma;
  const std::size_t tasks = cells * static_cast<std::size_t>(folds.folds);
  // NaN marks a fold that could not be scored; an error is kept and thrown after the loop.
  std::vector<double> fold_auc(tasks, std::numeric_limits<double>::quiet_NaN());
  std::vector<std::string> errors(tasks);

#pragma omp parallel for schedule(dynamic, 1) num_threads(resolve_thread_count(params.threads))
  for (std::size_t task = 0; task < tasks; ++task) {
    const std::size_t cell = task / static_cast<std::size_t>(folds.folds);
    const auto fold = static_cast<std::size_t>(task % static_cast<std::size_t>(folds.folds));
    try {
      const LabelledSet& validation = validate_of[fold];
      const std::size_t successes = validation.positives();
      if (successes == 0 || successes == validation.size()) continue;
      SvmParams cell_params = params.base;
      cell_params.c = params.grid.c_values[cell / n_gamma];
      cell_params.gamma = params.grid.gamma_values[cell % n_gamma];
      const SvmModel model = train_svm(train_of[fold], cell_params);
      fold_auc[task] = roc_curve(model.decision_values(validation.features), validation.labels).auc;
    } catch (const std::exception& e) {
      errors[task] = e.what();
    }
  }
  for (const std::string& error : errors)
    if (!error.empty()) throw std::invalid_argument("grid search: " + error);

  GridSearchResult result;
  result.folds = folds.folds;
  result.requested_folds = folds.requested;
  for (std::size_t cell = 0; cell < cells; ++cell) {
    GridCell g;
    g.c = params.grid.c_values[cell / n_gamma];
    g.gamma = params.grid.gamma_values[cell % n_gamma];
    double sum = 0.0;
    for (int f = 0; f < folds.folds; ++f) {
      const double auc = fold_auc[cell * static_cast<std::size_t>(folds.folds) + f];
      if (std::isnan(auc)) continue;
      sum += auc;
      ++g.folds_scored;
    }
    g.mean_auc = g.folds_scored > 0 ? sum / g.folds_scored : 0.0;
    result.cells.push_back(g);
    // Strictly greater: on a tie the earlier cell (smaller C, then smaller γ) stays.
    if (cell == 0 || g.mean_auc > result.best.mean_auc) result.best = g;
  }
  if (result.best.folds_scored == 0)
    throw std::invalid_argument("grid search: no validation fold had both classes");
  SvmParams best = params.base;
  best.c = result.best.c;
  best.gamma = result.best.gamma;
  result.model = train_svm(set, best);
  return result;
}

}  // namespace graspd
