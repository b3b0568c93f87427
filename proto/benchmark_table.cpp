// benchmark_table.cpp — see benchmark_table.h.
#include "proto/benchmark_table.h"

#include <algorithm>
#include <cstdio>
#include <vector>

#include "proto/requests.h"

namespace graspd::proto {
namespace {

std::string line_of(const std::string& name, const nlohmann::json& t) {
  char line[256];
  std::snprintf(line, sizeof line, "%-24s %3zu/%-3zu %.2f-%.2f %4zu/%-4zu %.2f-%.2f", name.c_str(),
                t["top_successes"].get<std::size_t>(), t["n_poses"].get<std::size_t>(),
                t["success_at_1_ci"][0].get<double>(), t["success_at_1_ci"][1].get<double>(),
                t["pick_successes"].get<std::size_t>(), t["n_picks"].get<std::size_t>(),
                t["success_at_k_ci"][0].get<double>(), t["success_at_k_ci"][1].get<double>());
  std::string out = line;
  if (t.contains("plan_time_s")) {
    std::snprintf(line, sizeof line, " %12.3f", t["plan_time_s"]["median"].get<double>() * 1e3);
    out += line;
  } else {
    out += "            -";
  }
  return out + "\n";
}

}  // namespace

std::string benchmark_table(const nlohmann::json& results) {
  std::size_t candidates = 0, successes = 0;
  for (const nlohmann::json& pose : results["poses"]) {
    candidates += pose["candidates"].get<std::size_t>();
    successes += pose["candidate_successes"].get<std::size_t>();
  }
  char line[256];
  std::snprintf(
      line, sizeof line,
      "%zu test poses of %zu objects, %zu candidates executed, %zu successful (%.0f%%)\n",
      results["poses"].size(), results["test_objects"].size(), candidates, successes,
      candidates ? 100.0 * static_cast<double>(successes) / static_cast<double>(candidates) : 0.0);
  std::string out = line;
  const std::string k = "success@" + std::to_string(results["k"].get<int>());
  std::snprintf(line, sizeof line, "%-24s %18s %20s %12s\n", "planner", "success@1", k.c_str(),
                "plan ms p50");
  out += line;
  // In the order of the kinds (random, antipodal, model:…, antipodal+model:…), not the JSON's.
  std::vector<std::string> names;
  for (const auto& [name, tally] : results["planners"].items()) names.push_back(name);
  const auto rank = [](const std::string& name) {
    const std::string kind = name.substr(0, name.find(':'));
    const auto& kinds = benchmark_planner_kinds();
    return std::find(kinds.begin(), kinds.end(), kind) - kinds.begin();
  };
  std::stable_sort(names.begin(), names.end(),
                   [&](const std::string& a, const std::string& b) { return rank(a) < rank(b); });
  for (const std::string& name : names) out += line_of(name, results["planners"][name]);
  out += line_of("best candidate (bound)", results["upper_bound"]);
  return out;
}

}  // namespace graspd::proto
