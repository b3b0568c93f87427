// experiment_json.h — an experiment run as results.json: the same bytes whether the run was
// made in-process (`graspd experiment`) or by the server (`experiment.start`).
//
// Shape: {"graspd_version", "configuration": {name, object_set, seed, noise, smoothing,
// train_objects, test_objects, physics}, "data": {"<angle set>": {"<object>": {success, failed,
// unfeasible}}}, "experiments": [{name, train_angles, test_angles, "descriptors": {"<row>":
// {auc, auc_ci: [lower, upper], n_train, n_test, train_successes, test_successes,
// train_excluded, test_excluded, dim, constant_scores, roc: [[fpr, tpr], …], params: {c, gamma,
// folds, requested_folds, cv_auc}, at_threshold: {threshold, accuracy, tpr, fpr, precision},
// top_picks: {k, picked, picked_successes, candidates, candidate_successes}}}}]}.
// No timings: the file is a function of the inputs.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "physics/simulation/physics_params.h"
#include "physics/sweeps/paper_sweeps.h"
#include "server/experiment/grasp_experiment.h"

namespace graspd {

struct ExperimentRun {
  PaperConfiguration configuration = PaperConfiguration::paper;
  std::string object_set = "schulz2017";
  std::uint64_t seed = 1;
  bool noise = false;
  std::optional<SmoothingParams> smoothing;  // of the sensed clouds, when on
  ExperimentOptions options;
  PhysicsParams physics;
  std::vector<AngleSetData> data;
  std::vector<ExperimentResult> results;
};

nlohmann::json experiment_results_json(const ExperimentRun& run);

// (success, failed, unfeasible) per angle set and object, from the records.
std::map<std::string, std::map<std::string, std::array<int, 3>>> outcome_table(
    const std::vector<AngleSetData>& data);

}  // namespace graspd
