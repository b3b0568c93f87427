// benchmark_table.h — the closed-loop benchmark's pooled table as text, read from its
// results.json (server/experiment/benchmark_report.h says the shape): one line per planner with
// success@1 and success@k, each with its Wilson 95% interval, and the median planning time; the
// best-candidate upper bound last. `graspd benchmark` and `graspctl benchmark` both print it.
// Pure; throws nlohmann::json::exception for JSON of another shape.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace graspd::proto {

std::string benchmark_table(const nlohmann::json& results);

}  // namespace graspd::proto
