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

namespace {

std::string tally_text(const nlohmann::json& t) {
  char text[96];
  std::snprintf(text, sizeof text, "%zu/%zu, %.2f-%.2f", t["top_successes"].get<std::size_t>(),
                t["n_poses"].get<std::size_t>(), t["success_at_1_ci"][0].get<double>(),
                t["success_at_1_ci"][1].get<double>());
  return text;
}

// Which model planners' success@1 intervals lie wholly above `baseline`'s, in words.
std::string above(const nlohmann::json& planners, const std::string& baseline) {
  const double top = planners[baseline]["success_at_1_ci"][1].get<double>();
  std::vector<std::string> names;
  for (const auto& [name, t] : planners.items())
    if (name != "random" && name != "antipodal" && t["success_at_1_ci"][0].get<double>() > top)
      names.push_back(name);
  const std::string theirs = baseline + "'s (" + tally_text(planners[baseline]) + ")";
  if (names.empty()) return "no model's interval lies above " + theirs;
  std::string listed;
  for (std::size_t i = 0; i < names.size(); ++i)
    listed += (i == 0 ? "" : i + 1 == names.size() ? " and " : ", ") + names[i];
  return listed + (names.size() == 1 ? "'s interval lies" : "'s intervals lie") + " above " +
         theirs;
}

}  // namespace

BenchmarkAnswer benchmark_answer(const nlohmann::json& results) {
  const nlohmann::json& planners = results["planners"];
  if (!planners.contains("random") && !planners.contains("antipodal")) return {};
  std::string objects;
  for (const nlohmann::json& o : results["test_objects"])
    objects += (objects.empty() ? "" : ", ") + o.get<std::string>();
  BenchmarkAnswer a;
  a.question = "on " + std::to_string(results["poses"].size()) + " resting poses of " + objects +
               ", objects the models never saw, does a model planner's top pick succeed more "
               "often than random or antipodal picking?";
  // The most successful top pick; of equal ones the first by name.
  std::string best;
  for (const auto& [name, t] : planners.items())
    if (best.empty() ||
        t["top_successes"].get<std::size_t>() > planners[best]["top_successes"].get<std::size_t>())
      best = name;
  a.answer = best + "'s top pick succeeds most often (" + tally_text(planners[best]) + ")";
  for (const char* baseline : {"random", "antipodal"})
    if (planners.contains(baseline)) a.answer += "; " + above(planners, baseline);
  a.answer += ". Best candidate (the bound): " + tally_text(results["upper_bound"]) + ".";
  return a;
}

std::string benchmark_answer_text(const nlohmann::json& results) {
  const BenchmarkAnswer a = benchmark_answer(results);
  if (a.answer.empty()) return "";
  return "Question: " + a.question + "\nAnswer: " + a.answer + "\n";
}

}  // namespace graspd::proto
