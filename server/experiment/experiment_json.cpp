// experiment_json.cpp — results.json from an experiment run.
#include "server/experiment/experiment_json.h"

#include "server/experiment/grasp_record_json.h"

namespace graspd {

std::map<std::string, std::map<std::string, std::array<int, 3>>> outcome_table(
    const std::vector<AngleSetData>& data) {
  std::map<std::string, std::map<std::string, std::array<int, 3>>> table;
  for (const AngleSetData& set : data)
    for (const GraspRecord& record : set.records)
      ++table[to_string(set.angles)][record.object][static_cast<std::size_t>(record.outcome)];
  return table;
}

namespace {

nlohmann::json row_json(const RowResult& row) {
  nlohmann::json roc = nlohmann::json::array();
  for (const RocPoint& p : row.roc.points)
    roc.push_back({p.false_positive_rate, p.true_positive_rate});
  const ThresholdMetrics& m = row.at_threshold;
  return {{"auc", row.roc.auc},
          {"auc_ci", {row.auc_ci.lower, row.auc_ci.upper}},
          {"n_train", row.n_train},
          {"n_test", row.n_test},
          {"train_successes", row.train_successes},
          {"test_successes", row.test_successes},
          {"train_excluded", row.train_excluded},
          {"test_excluded", row.test_excluded},
          {"dim", row.dim},
          {"constant_scores", row.roc.constant_scores},
          {"roc", roc},
          {"roc_band",
           {{"fpr", row.roc_band.fpr},
            {"tpr_lower", row.roc_band.tpr_lower},
            {"tpr_upper", row.roc_band.tpr_upper}}},
          {"params",
           {{"c", row.search.best.c},
            {"gamma", row.search.best.gamma},
            {"folds", row.search.folds},
            {"requested_folds", row.search.requested_folds},
            {"cv_auc", row.search.best.mean_auc},
            {"support_vectors", row.search.model.support_vectors.cols()}}},
          {"top_picks",
           {{"k", row.top.k},
            {"picked", row.top.picked},
            {"picked_successes", row.top.picked_successes},
            {"candidates", row.top.candidates},
            {"candidate_successes", row.top.candidate_successes}}},
          {"at_threshold",
           {{"threshold", m.threshold},
            {"accuracy", m.accuracy},
            {"tpr", m.true_positive_rate},
            {"fpr", m.false_positive_rate},
            {"precision", m.precision}}}};
}

}  // namespace

nlohmann::json experiment_results_json(const ExperimentRun& run) {
  nlohmann::json data = nlohmann::json::object();
  for (const auto& [set, objects] : outcome_table(run.data))
    for (const auto& [object, c] : objects)
      data[set][object] = {{"success", c[0]}, {"failed", c[1]}, {"unfeasible", c[2]}};
  nlohmann::json experiments = nlohmann::json::array();
  for (const ExperimentResult& result : run.results) {
    nlohmann::json descriptors = nlohmann::json::object();
    for (const RowResult& row : result.rows) descriptors[row.row] = row_json(row);
    experiments.push_back({{"name", result.spec.name},
                           {"train_angles", to_string(result.spec.train_angles)},
                           {"test_angles", to_string(result.spec.test_angles)},
                           {"descriptors", descriptors}});
  }
  return {{"graspd_version", GRASPD_VERSION},
          {"configuration",
           {{"name", to_string(run.configuration)},
            {"object_set", run.object_set},
            {"seed", run.seed},
            {"noise", run.noise},
            {"smoothing", run.smoothing ? nlohmann::json{{"sigma_m", run.smoothing->sigma_m},
                                                         {"radius_m", run.smoothing->radius_m}}
                                        : nlohmann::json(nullptr)},
            {"train_objects", run.options.train_objects},
            {"test_objects", run.options.test_objects},
            {"bootstrap_resamples", run.options.bootstrap_resamples},
            {"grid",
             {{"c", run.options.search.grid.c_values},
              {"gamma", run.options.search.grid.gamma_values}}},
            {"physics", physics_json(run.physics)}}},
          {"data", data},
          {"experiments", experiments}};
}

}  // namespace graspd
