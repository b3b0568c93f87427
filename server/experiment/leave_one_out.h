// leave_one_out.h — the experiment with every object of a set held out in turn: trained on all
// the others, tested on it; per object and pooled.
//
// The data stage runs once over every object (grasp_dataset.h) and each feature row is computed
// once; each fold then runs the four train/test experiments (grasp_experiment.h) with its own
// grid searches. Pooled per experiment and row: the test attempts of every fold together,
// each scored by its own fold's model, as one ROC curve with a bootstrap interval (the folds'
// decision values are on comparable scales only roughly: each is one SVM's margin). A fold
// whose held-out object has only successes or only failures among its executed attempts has no
// ROC: it is reported with the reason and left out of the pool.
//
// Deterministic for the same data and options, whatever the thread count.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/confined_dir.h"
#include "server/experiment/experiment_json.h"
#include "server/experiment/experiment_report.h"
#include "server/experiment/grasp_experiment.h"

namespace graspd {

struct LeaveOneOutFold {
  std::string held_out;
  std::vector<ExperimentResult> results;  // empty when `error` says why
  std::string error;
};

struct LeaveOneOutResult {
  std::vector<LeaveOneOutFold> folds;
  std::vector<ExperimentResult> pooled;  // per experiment, rows with the pooled ROC and counts
};

// `options`: the rows, learning and bootstrap options (its train and test objects are set per
// fold). Throws std::invalid_argument for fewer than two objects.
LeaveOneOutResult run_leave_one_out(const std::vector<AngleSetData>& data,
                                    const std::vector<ExperimentSpec>& specs,
                                    const ExperimentOptions& options,
                                    const std::vector<std::string>& objects,
                                    ExperimentCache& cache);

// {"objects": {name: {"error"} or {experiment: {row: {auc, auc_ci, n_test, test_successes}}}},
//  "pooled": {experiment: {row: {auc, auc_ci, n_test, test_successes}}}}
nlohmann::json leave_one_out_json(const LeaveOneOutResult& result);

// Per experiment, the AUC per held-out object (its test attempts' count in brackets; a fold
// without a ROC says why) and, last, the pooled AUC with its interval: the tables report.md and
// report.html show. The pooled row's label and AUCs are wrapped in `strong` (Markdown's "**").
std::vector<ReportTable> leave_one_out_tables(const LeaveOneOutResult& result,
                                              std::string_view strong = "");

// Those tables as Markdown.
std::string leave_one_out_markdown(const LeaveOneOutResult& result);

// The report folder: results.json (the run's, its experiments the pooled ones, with a
// "leave_one_out" member), report.md, report.html (the pooled results' page, experiment_html.h,
// with the per-object tables), and the pooled ROC plots (SVG, and PNG where Chromium draws
// them). Returns notes on what could not be made.
std::vector<std::string> write_leave_one_out_report(const ExperimentRun& run,
                                                    const LeaveOneOutResult& result,
                                                    const ConfinedDir& dir);

}  // namespace graspd
