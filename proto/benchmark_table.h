// benchmark_table.h — the closed-loop benchmark's pooled table as text, read from its
// results.json (server/experiment/benchmark_report.h says the shape): one line per planner with
// success@1 and success@k, each with its Wilson 95% interval, and the median planning time; the
// best-candidate upper bound last. `graspd benchmark` and `graspctl benchmark` both print it,
// after the question and the answer the reports open with too (benchmark_answer_text).
// Pure; throws nlohmann::json::exception for JSON of another shape.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace graspd::proto {

std::string benchmark_table(const nlohmann::json& results);

// The benchmark's question and its answer in one sentence: which planner's top pick succeeds
// most often, and whose success@1 interval lies above random's and above antipodal's (the
// separations the data show, not the rankings they do not). Empty when the run had no random
// and no antipodal planner to compare with.
struct BenchmarkAnswer {
  std::string question, answer;
};
BenchmarkAnswer benchmark_answer(const nlohmann::json& results);

// "Question: …\nAnswer: …\n", or "" when there is no answer.
std::string benchmark_answer_text(const nlohmann::json& results);

}  // namespace graspd::proto
