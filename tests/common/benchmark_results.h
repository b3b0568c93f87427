// benchmark_results.h — test helper: a benchmark's results.json without its planning times,
// the only part allowed to differ between two runs of the same request.
#pragma once

#include <nlohmann/json.hpp>

namespace graspd::test {

inline nlohmann::json without_timings(nlohmann::json result) {
  for (auto& [name, planner] : result["planners"].items()) planner.erase("plan_time_s");
  return result;
}

}  // namespace graspd::test
