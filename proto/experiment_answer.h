// experiment_answer.h — the question the experiment asks and its answer in one sentence, read
// from its results.json (server/experiment/experiment_json.h gives the shape): DCH's AUC range,
// the best baseline's, and in how many experiments DCH's 95% interval lies above every
// baseline's AUC; for the paper-size configuration, the caution its small test sets call for.
// What graspctl experiment and graspd experiment print and what the reports open with. Pure.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace graspd::proto {

struct ExperimentAnswer {
  std::string question, answer, caution;  // caution: "" unless the paper-size configuration
};

// Empty strings when DCH and the three baselines were not all learned (nothing to compare).
ExperimentAnswer experiment_answer(const nlohmann::json& results);

// "Question: …\nAnswer: …\n[Caution: …\n]", or "" when there is no answer.
std::string experiment_answer_text(const nlohmann::json& results);

}  // namespace graspd::proto
