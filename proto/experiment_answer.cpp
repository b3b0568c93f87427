// experiment_answer.cpp — see experiment_answer.h.
#include "proto/experiment_answer.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>

namespace graspd::proto {
namespace {

std::string joined(const nlohmann::json& names) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i)
    out += (i == 0 ? "" : i + 1 == names.size() ? " and " : ", ") + names[i].get<std::string>();
  return out;
}

}  // namespace

ExperimentAnswer experiment_answer(const nlohmann::json& results) {
  const nlohmann::json& experiments = results["experiments"];
  if (experiments.empty()) return {};
  for (const char* row : {"dch", "shot", "spin", "fpfh"})
    if (!experiments[0]["descriptors"].contains(row)) return {};
  double dch_low = 1.0, dch_high = 0.0, baseline_high = 0.0, widest = 0.0;
  std::size_t above = 0, fewest = SIZE_MAX, most = 0;
  for (const nlohmann::json& e : experiments) {
    const nlohmann::json& d = e["descriptors"];
    const double dch = d["dch"]["auc"], lower = d["dch"]["auc_ci"][0],
                 upper = d["dch"]["auc_ci"][1];
    const double best = std::max({d["shot"]["auc"].get<double>(), d["spin"]["auc"].get<double>(),
                                  d["fpfh"]["auc"].get<double>()});
    dch_low = std::min(dch_low, dch), dch_high = std::max(dch_high, dch);
    baseline_high = std::max(baseline_high, best);
    widest = std::max(widest, upper - lower);
    above += lower > best;
    fewest = std::min(fewest, d["dch"]["n_test"].get<std::size_t>());
    most = std::max(most, d["dch"]["n_test"].get<std::size_t>());
  }
  const nlohmann::json& configuration = results["configuration"];
  ExperimentAnswer out;
  out.question = "trained on " + joined(configuration["train_objects"]) +
                 ", does an SVM on DCH rank the grasps of " +
                 joined(configuration["test_objects"]) +
                 " better than one on SHOT, Spin Images or FPFH?";
  const std::size_t n = experiments.size();
  const char* verdict = above == n ? "Yes" : above > 0 ? "In part" : "Not shown by these data";
  char text[512];
  std::snprintf(text, sizeof text,
                "%s. DCH scores AUC %.2f-%.2f, the best baseline %.2f at most; DCH's 95%% "
                "interval lies above every baseline's AUC in %zu of %zu experiments.",
                verdict, dch_low, dch_high, baseline_high, above, n);
  out.answer = text;
  if (configuration.value("name", "") == "paper") {
    std::snprintf(text, sizeof text,
                  "the paper-size configuration tests on %zu-%zu attempts, so DCH's intervals "
                  "are up to %.2f wide; --scaled (clients/quickstart.sh's default) has about ten "
                  "times the data.",
                  fewest, most, widest);
    out.caution = text;
  }
  return out;
}

std::string experiment_answer_text(const nlohmann::json& results) {
  const ExperimentAnswer a = experiment_answer(results);
  if (a.answer.empty()) return "";
  std::string out = "Question: " + a.question + "\nAnswer: " + a.answer + "\n";
  if (!a.caution.empty()) out += "Caution: " + a.caution + "\n";
  return out;
}

}  // namespace graspd::proto
