// grid_search.cpp — (cell × fold) trainings in parallel, combined in grid order.
#include "core/learning/grid_search.h"

#include <cmath>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>

#include "core/common/parallel.h"
#include "core/learning/group_folds.h"
#include "core/learning/roc.h"

namespace graspd {

namespace {

// The largest training set whose kernel is precomputed: 16·n² bytes, 256 MB at 4000.
constexpr std::size_t kMaxKernelAttempts = 4000;

std::vector<double> progression(double first, double ratio, int count) {
  std::vector<double> values;
  for (int i = 0; i < count; ++i) values.push_back(first * std::pow(ratio, i));
  return values;
}

void check_search(const LabelledSet& set, const GridSearchParams& params) {
  check_labelled_set(set);
  if (params.grid.c_values.empty() || params.grid.gamma_values.empty())
    throw std::invalid_argument("grid search: the grid is empty");
  if (set.size() == 0) throw std::invalid_argument("grid search: the training set is empty");
}

GroupFolds folds_of(const LabelledSet& set, const GridSearchParams& params) {
  check_search(set, params);
  return stratified_group_folds(set.labels, set.groups, params.folds, params.seed);
}

SvmParams cell_params(const GridSearchParams& params, std::size_t cell) {
  const std::size_t n_gamma = params.grid.gamma_values.size();
  SvmParams out = params.base;
  out.c = params.grid.c_values[cell / n_gamma];
  out.gamma = params.grid.gamma_values[cell % n_gamma];
  return out;
}

}  // namespace

SvmGrid SvmGrid::authors() {
  return {progression(0.1, 5.0, 6), progression(1e-5, 15.0, 5)};
}
SvmGrid SvmGrid::extended() {
  return {progression(0.1, 5.0, 10), progression(1e-5, 15.0, 10)};
}

std::optional<SvmGrid> svm_grid_named(std::string_view name) {
  if (name == "authors") return SvmGrid::authors();
  if (name == "extended") return SvmGrid::extended();
  return std::nullopt;
}

GridSearchSize grid_search_size(const LabelledSet& set, const GridSearchParams& params) {
  const GroupFolds folds = folds_of(set, params);
  return {params.grid.c_values.size() * params.grid.gamma_values.size(), folds.folds,
          folds.requested};
}

std::vector<std::optional<double>> score_grid_tasks(const LabelledSet& set,
                                                    const GridSearchParams& params,
                                                    const std::vector<std::size_t>& tasks) {
  const GroupFolds folds = folds_of(set, params);
  const auto n_folds = static_cast<std::size_t>(folds.folds);
  const std::size_t n_tasks =
      params.grid.c_values.size() * params.grid.gamma_values.size() * n_folds;
  for (const std::size_t task : tasks)
    if (task >= n_tasks)
      throw std::invalid_argument("grid search: task " + std::to_string(task) +
                                  " is not one of the " + std::to_string(n_tasks));

  // Each fold's training and validation columns, copied once for all the cells.
  std::vector<LabelledSet> train_of, validate_of;
  for (int f = 0; f < folds.folds; ++f) {
    std::vector<std::size_t> train, validate;
    for (std::size_t i = 0; i < set.size(); ++i)
      (folds.fold_of[i] == f ? validate : train).push_back(i);
    train_of.push_back(select_columns(set, train));
    validate_of.push_back(select_columns(set, validate));
  }

  // The tasks of one fold and one γ share their training set's kernel (svm_classifier.h's
  // RbfKernel: the same models, each kernel value computed once for all the C of that γ).
  const std::size_t n_gamma = params.grid.gamma_values.size();
  std::map<std::pair<std::size_t, std::size_t>, std::vector<std::size_t>> groups;  // → k
  for (std::size_t k = 0; k < tasks.size(); ++k)
    groups[{tasks[k] % n_folds, (tasks[k] / n_folds) % n_gamma}].push_back(k);
  std::vector<std::vector<std::size_t>> group_tasks;
  for (auto& [key, members] : groups) group_tasks.push_back(std::move(members));

  std::vector<std::optional<double>> auc(tasks.size());
  std::vector<std::string> errors(tasks.size());  // thrown after the loop
#pragma omp parallel for schedule(dynamic, 1) num_threads(resolve_thread_count(params.threads))
  for (std::size_t g = 0; g < group_tasks.size(); ++g) {
    const std::vector<std::size_t>& members = group_tasks[g];
    const std::size_t fold = tasks[members.front()] % n_folds;
    const LabelledSet& validation = validate_of[fold];
    const std::size_t successes = validation.positives();
    if (successes == 0 || successes == validation.size()) continue;  // not scored
    std::unique_ptr<RbfKernel> kernel;
    for (const std::size_t k : members) {
      if (stop_requested(params.stop)) break;  // thrown after the loop
      try {
        const SvmParams svm = cell_params(params, tasks[k] / n_folds);
        // One training alone is cheaper without the whole kernel; a kernel too large for
        // memory is computed by libsvm as it goes.
        if (!kernel && members.size() > 1 && train_of[fold].size() <= kMaxKernelAttempts)
          kernel = std::make_unique<RbfKernel>(train_of[fold], svm.gamma);
        const SvmModel model = kernel ? kernel->train(svm) : train_svm(train_of[fold], svm);
        auc[k] = roc_curve(model.decision_values(validation.features), validation.labels).auc;
      } catch (const std::exception& e) {
        errors[k] = e.what();
      }
    }
  }
  throw_if_stopped(params.stop);
  for (const std::string& error : errors)
    if (!error.empty()) throw std::invalid_argument("grid search: " + error);
  return auc;
}

GridSearchResult finish_grid_search(const LabelledSet& set, const GridSearchParams& params,
                                    const std::vector<std::optional<double>>& task_auc) {
  const GridSearchSize size = grid_search_size(set, params);
  if (task_auc.size() != size.tasks())
    throw std::invalid_argument("grid search: " + std::to_string(task_auc.size()) + " scores for " +
                                std::to_string(size.tasks()) + " trainings");
  GridSearchResult result;
  result.folds = size.folds;
  result.requested_folds = size.requested_folds;
  for (std::size_t cell = 0; cell < size.cells; ++cell) {
    const SvmParams svm = cell_params(params, cell);
    GridCell g;
    g.c = svm.c;
    g.gamma = svm.gamma;
    double sum = 0.0;
    for (int f = 0; f < size.folds; ++f) {
      const std::optional<double>& auc = task_auc[cell * static_cast<std::size_t>(size.folds) + f];
      if (!auc) continue;
      sum += *auc;
      ++g.folds_scored;
    }
    g.mean_auc = g.folds_scored > 0 ? sum / g.folds_scored : 0.0;
    result.cells.push_back(g);
    // Strictly greater: on a tie the earlier cell (smaller C, then smaller γ) stays.
    if (cell == 0 || g.mean_auc > result.best.mean_auc) result.best = g;
  }
  if (result.best.folds_scored == 0)
    throw std::invalid_argument("grid search: no validation fold had both classes");
  throw_if_stopped(params.stop);
  SvmParams best = params.base;
  best.c = result.best.c;
  best.gamma = result.best.gamma;
  result.model = train_svm(set, best);
  return result;
}

GridSearchResult train_with_grid_search(const LabelledSet& set, const GridSearchParams& params) {
  std::vector<std::size_t> every(grid_search_size(set, params).tasks());
  for (std::size_t task = 0; task < every.size(); ++task) every[task] = task;
  return finish_grid_search(set, params, score_grid_tasks(set, params, every));
}

}  // namespace graspd
