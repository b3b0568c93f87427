// grasp_experiment.cpp — selecting attempts, learning per feature row, scoring the held-out set.
#include "server/experiment/grasp_experiment.h"

#include <algorithm>
#include <map>
#include <stdexcept>

#include "server/experiment/attempt_features.h"

namespace graspd {
namespace {

const AngleSetData& angle_set_named(const std::vector<AngleSetData>& data, AngleSet angles) {
  for (const AngleSetData& set : data)
    if (set.angles == angles) return set;
  throw std::invalid_argument(std::string("experiment: no angle set '") + to_string(angles) +
                              "' in the data");
}

bool contains(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

// The executed attempts of `objects` in `set`, in plan order.
std::vector<std::size_t> executed_attempts(const AngleSetData& set,
                                           const std::vector<std::string>& objects) {
  if (set.records.size() != set.plan.attempts.size())
    throw std::invalid_argument(std::string("experiment: angle set '") + to_string(set.angles) +
                                "' has " + std::to_string(set.records.size()) + " records for " +
                                std::to_string(set.plan.attempts.size()) + " planned attempts");
  std::vector<std::size_t> out;
  for (std::size_t a = 0; a < set.records.size(); ++a)
    if (set.records[a].outcome != GraspOutcome::unfeasible &&
        contains(objects, set.records[a].object))
      out.push_back(a);
  return out;
}

LabelledSet labelled(const AngleSetData& set, const DescriptorSet& features,
                     const std::vector<std::size_t>& attempts) {
  LabelledSet out;
  out.features.resize(features.values.rows(), static_cast<Eigen::Index>(attempts.size()));
  for (std::size_t k = 0; k < attempts.size(); ++k) {
    out.features.col(static_cast<Eigen::Index>(k)) =
        features.values.col(static_cast<Eigen::Index>(attempts[k]));
    out.labels.push_back(set.records[attempts[k]].outcome == GraspOutcome::success ? 1 : 0);
    out.groups.push_back(grasp_point_group(set.plan, attempts[k]));
  }
  return out;
}

// The model as a grasp planner: on each test pose, the top_k of all its candidates (unfeasible
// ones included, as a planner would see them) by decision value, ties by plan order.
TopPicks top_picks(const AngleSetData& set, const DescriptorSet& features, const SvmModel& model,
                   const std::vector<std::string>& objects, int top_k) {
  TopPicks top;
  top.k = top_k;
  std::map<std::size_t, std::vector<std::pair<double, std::size_t>>> by_pose;
  for (std::size_t a = 0; a < set.records.size(); ++a) {
    const auto column = features.values.col(static_cast<Eigen::Index>(a));
    if (!contains(objects, set.records[a].object) || !column.allFinite()) continue;
    const double score = model.decision_values(column)[0];
    by_pose[set.plan.attempt_pose[a]].emplace_back(-score, a);
    ++top.candidates;
    top.candidate_successes += set.records[a].outcome == GraspOutcome::success;
  }
  for (auto& [pose, scored] : by_pose) {
    std::sort(scored.begin(), scored.end());
    for (std::size_t k = 0; k < scored.size() && k < static_cast<std::size_t>(top_k); ++k) {
      ++top.picked;
      top.picked_successes += set.records[scored[k].second].outcome == GraspOutcome::success;
    }
  }
  return top;
}

// The rows of `options` (all by default); throws on an unknown one.
const std::vector<std::string>& experiment_rows(const ExperimentOptions& options) {
  const std::vector<std::string>& rows = options.rows.empty() ? feature_row_names() : options.rows;
  for (const std::string& name : rows)
    if (!is_feature_row(name))
      throw std::invalid_argument("experiment: unknown row '" + name + "'");
  return rows;
}

}  // namespace

std::vector<ExperimentSpec> paper_experiments() {
  using A = AngleSet;
  return {{"4→4", A::four, A::four},
          {"5→5", A::five, A::five},
          {"4→5", A::four, A::five},
          {"5→4", A::five, A::four}};
}

std::int64_t grasp_point_group(const SweepPlan& plan, std::size_t attempt) {
  return static_cast<std::int64_t>(plan.attempt_pose.at(attempt)) * 1'000'000 +
         plan.attempts.at(attempt).grasp_point;
}

std::vector<std::pair<AngleSet, std::string>> experiment_searches(
    const std::vector<ExperimentSpec>& specs, const ExperimentOptions& options) {
  std::vector<AngleSet> train_sets;
  for (const ExperimentSpec& spec : specs)
    if (std::find(train_sets.begin(), train_sets.end(), spec.train_angles) == train_sets.end())
      train_sets.push_back(spec.train_angles);
  std::vector<std::pair<AngleSet, std::string>> searches;
  for (const AngleSet set : train_sets)
    for (const std::string& row : experiment_rows(options)) searches.emplace_back(set, row);
  return searches;
}

ValidColumns experiment_training_set(const std::vector<AngleSetData>& data, AngleSet train_angles,
                                     const std::string& row, const ExperimentOptions& options,
                                     ExperimentCache& cache) {
  const AngleSetData& set = angle_set_named(data, train_angles);
  return keep_finite_columns(
      labelled(set, cache.features(set, row), executed_attempts(set, options.train_objects)));
}

GridSearchParams experiment_search_params(const ExperimentOptions& options) {
  GridSearchParams search = options.search;
  search.seed = options.seed;
  search.threads = options.threads;
  return search;
}

ExperimentResult run_experiment(const std::vector<AngleSetData>& data, const ExperimentSpec& spec,
                                const ExperimentOptions& options, ExperimentCache& cache) {
  const AngleSetData& test_set = angle_set_named(data, spec.test_angles);
  const std::vector<std::size_t> test_attempts = executed_attempts(test_set, options.test_objects);
  ExperimentResult result{spec, {}};
  for (const std::string& name : experiment_rows(options)) {
    RowResult row;
    row.row = name;
    const ValidColumns train =
        experiment_training_set(data, spec.train_angles, name, options, cache);
    const ValidColumns test =
        keep_finite_columns(labelled(test_set, cache.features(test_set, name), test_attempts));
    row.dim = static_cast<int>(train.set.dim());
    row.n_train = train.set.size();
    row.n_test = test.set.size();
    row.train_successes = train.set.positives();
    row.test_successes = test.set.positives();
    row.train_excluded = train.excluded;
    row.test_excluded = test.excluded;
    row.search =
        cache.search(spec.train_angles, name, train.set, experiment_search_params(options));
    const Eigen::VectorXd scores = row.search.model.decision_values(test.set.features);
    row.roc = roc_curve(scores, test.set.labels);
    RocBootstrap bootstrap =
        bootstrap_roc(scores, test.set.labels, options.bootstrap_resamples, options.seed);
    row.auc_ci = bootstrap.auc;
    row.roc_band = std::move(bootstrap.band);
    row.at_threshold = metrics_at_threshold(scores, test.set.labels, 0.0);
    row.test_scores.assign(scores.data(), scores.data() + scores.size());
    row.test_labels = test.set.labels;
    row.top = top_picks(test_set, cache.features(test_set, name), row.search.model,
                        options.test_objects, options.top_k);
    result.rows.push_back(std::move(row));
  }
  return result;
}

const DescriptorSet& ExperimentCache::features(const AngleSetData& set, const std::string& row) {
  if (const auto it = features_.find({set.angles, row}); it != features_.end()) return it->second;
  const std::optional<FeatureRow> parsed = parse_feature_row(row);
  if (!parsed) throw std::invalid_argument("unknown feature row '" + row + "'");
  const FeatureRowInfo& info = feature_row_info(*parsed);
  if (!info.descriptor || !info.roll)
    return features_
        .emplace(std::pair(set.angles, row), attempt_features(set.plan, row, threads_, stop_))
        .first->second;
  // A descriptor with the roll: that descriptor's own row and the roll's, joined (what
  // grasp_features computes), so that SHOT, Spin Images and FPFH are computed once for both.
  std::string alone;
  for (const FeatureRowInfo& other : feature_rows())
    if (other.descriptor == info.descriptor && !other.roll) alone = other.name;
  const DescriptorSet& descriptor = features(set, alone);
  const DescriptorSet& roll = features(set, "roll");
  DescriptorSet joined;
  joined.values.resize(descriptor.values.rows() + roll.values.rows(), descriptor.values.cols());
  joined.values << descriptor.values, roll.values;
  joined.status = descriptor.status;
  return features_.emplace(std::pair(set.angles, row), std::move(joined)).first->second;
}

const GridSearchResult& ExperimentCache::search(AngleSet train_angles, const std::string& row,
                                                const LabelledSet& train,
                                                const GridSearchParams& params) {
  const Key key(train_angles, row);
  auto it = searches_.find(key);
  if (it != searches_.end()) return it->second;
  const auto scores = scores_.find(key);
  GridSearchParams stoppable = params;
  stoppable.stop = stop_;
  return searches_
      .emplace(key, scores == scores_.end() ? train_with_grid_search(train, stoppable)
                                            : finish_grid_search(train, stoppable, scores->second))
      .first->second;
}

void ExperimentCache::use_scores(AngleSet train_angles, const std::string& row,
                                 std::vector<std::optional<double>> task_auc) {
  scores_[Key(train_angles, row)] = std::move(task_auc);
}

std::vector<ExperimentResult> run_experiments(const std::vector<AngleSetData>& data,
                                              const std::vector<ExperimentSpec>& specs,
                                              const ExperimentOptions& options,
                                              ExperimentCache& cache) {
  std::vector<ExperimentResult> results;
  for (const ExperimentSpec& spec : specs)
    results.push_back(run_experiment(data, spec, options, cache));
  return results;
}

}  // namespace graspd
