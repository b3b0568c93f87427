// search_shard.cpp — numbering the experiments' trainings across searches, scoring a shard's,
// and checking that the shards' scores are every training exactly once.
#include "server/experiment/search_shard.h"

#include <algorithm>
#include <map>
#include <stdexcept>

namespace graspd {
namespace {

std::string search_name(AngleSet train_angles, const std::string& row) {
  return "the search of row '" + row + "' on angle set " + to_string(train_angles);
}

}  // namespace

std::vector<SearchScores> score_search_shard(const std::vector<AngleSetData>& data,
                                             const std::vector<ExperimentSpec>& specs,
                                             const ExperimentOptions& options,
                                             ExperimentCache& cache, const SweepShard& shard) {
  const GridSearchParams params = experiment_search_params(options);
  std::vector<SearchScores> out;
  std::size_t first = 0;  // the number of the search's first training
  for (const auto& [train_angles, row] : experiment_searches(specs, options)) {
    SearchScores scores{train_angles, row, {}, {}, {}};
    const ValidColumns train = experiment_training_set(data, train_angles, row, options, cache);
    scores.size = grid_search_size(train.set, params);
    for (std::size_t task = 0; task < scores.size.tasks(); ++task)
      if (shard.holds(first + task)) scores.tasks.push_back(task);
    first += scores.size.tasks();
    scores.auc = score_grid_tasks(train.set, params, scores.tasks);
    out.push_back(std::move(scores));
  }
  return out;
}

void use_search_scores(const std::vector<AngleSetData>& data,
                       const std::vector<ExperimentSpec>& specs, const ExperimentOptions& options,
                       ExperimentCache& cache, const std::vector<SearchScores>& scores) {
  using Key = std::pair<AngleSet, std::string>;
  std::map<Key, std::vector<const SearchScores*>> given;
  for (const SearchScores& s : scores) given[Key(s.train_angles, s.row)].push_back(&s);
  const std::vector<Key> searches = experiment_searches(specs, options);
  for (const auto& [key, parts] : given)
    if (std::find(searches.begin(), searches.end(), key) == searches.end())
      throw std::invalid_argument("scores for " + search_name(key.first, key.second) +
                                  ", which these experiments do not run (other options?)");

  const GridSearchParams params = experiment_search_params(options);
  std::map<Key, std::vector<std::optional<double>>> complete;
  for (const Key& key : searches) {
    const std::string name = search_name(key.first, key.second);
    const ValidColumns train = experiment_training_set(data, key.first, key.second, options, cache);
    const GridSearchSize size = grid_search_size(train.set, params);
    std::vector<std::optional<double>> auc(size.tasks());
    std::vector<char> seen(size.tasks(), 0);
    for (const SearchScores* part : given[key]) {
      if (part->size.cells != size.cells || part->size.folds != size.folds)
        throw std::invalid_argument(
            "scores for " + name + " count " + std::to_string(part->size.cells) + " cells × " +
            std::to_string(part->size.folds) + " folds, the search has " +
            std::to_string(size.cells) + " × " + std::to_string(size.folds) +
            ": they come from other records or options");
      if (part->auc.size() != part->tasks.size())
        throw std::invalid_argument("scores for " + name + ": tasks and scores differ in number");
      for (std::size_t k = 0; k < part->tasks.size(); ++k) {
        const std::size_t task = part->tasks[k];
        if (task >= size.tasks() || seen[task])
          throw std::invalid_argument("scores for " + name + ": training " + std::to_string(task) +
                                      (task >= size.tasks() ? " does not exist" : " given twice"));
        seen[task] = 1;
        auc[task] = part->auc[k];
      }
    }
    for (std::size_t task = 0; task < size.tasks(); ++task)
      if (!seen[task])
        throw std::invalid_argument("no score for training " + std::to_string(task) + " of " +
                                    name + ": a grid shard is missing");
    complete.emplace(key, std::move(auc));
  }
  for (auto& [key, auc] : complete) cache.use_scores(key.first, key.second, std::move(auc));
}

}  // namespace graspd
