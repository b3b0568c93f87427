// benchmark_report.cpp — see benchmark_report.h.
#include "server/experiment/benchmark_report.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "proto/benchmark_table.h"
#include "server/experiment/grasp_planners.h"
#include "server/experiment/report_html.h"

namespace graspd {
namespace {

double fraction(std::size_t part, std::size_t whole) {
  return whole ? static_cast<double>(part) / static_cast<double>(whole) : 0.0;
}

nlohmann::json tally_json(const PlannerTally& t) {
  const auto [top_low, top_high] = wilson_interval(t.top_successes, t.poses);
  const auto [k_low, k_high] = wilson_interval(t.pick_successes, t.picks);
  return {{"n_poses", t.poses},
          {"top_successes", t.top_successes},
          {"success_at_1", fraction(t.top_successes, t.poses)},
          {"success_at_1_ci", {top_low, top_high}},
          {"n_picks", t.picks},
          {"pick_successes", t.pick_successes},
          {"success_at_k", fraction(t.pick_successes, t.picks)},
          {"success_at_k_ci", {k_low, k_high}}};
}

// The q-quantile of `values` (nearest rank); 0 for none.
double quantile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(values.size())));
  return values[std::min(values.size() - 1, rank == 0 ? 0 : rank - 1)];
}

nlohmann::json planner_json(const PlannerResult& planner, bool timed) {
  nlohmann::json entry = tally_json(planner.pooled);
  entry["per_object"] = nlohmann::json::object();
  for (const auto& [object, t] : planner.by_object) entry["per_object"][object] = tally_json(t);
  if (timed)
    entry["plan_time_s"] = {{"median", quantile(planner.planning_s, 0.5)},
                            {"p95", quantile(planner.planning_s, 0.95)}};
  entry["picks_per_pose"] = planner.picks;
  return entry;
}

std::string interval(std::size_t successes, std::size_t trials) {
  const auto [low, high] = wilson_interval(successes, trials);
  return std::to_string(successes) + "/" + std::to_string(trials) + " (" +
         decimal(fraction(successes, trials), 2) + ", " + decimal(low, 2) + "–" + decimal(high, 2) +
         ")";
}

std::vector<const PlannerResult*> every_planner(const BenchmarkResult& result) {
  std::vector<const PlannerResult*> all;
  for (const PlannerResult& p : result.planners) all.push_back(&p);
  all.push_back(&result.upper_bound);
  return all;
}

std::string planner_label(const BenchmarkResult& result, const PlannerResult& p) {
  return &p == &result.upper_bound ? "best candidate (upper bound)" : p.planner;
}

// What was measured, in words: the first lines of both reports.
std::string summary_text(const BenchmarkResult& result) {
  std::size_t candidates = 0, successes = 0;
  for (const BenchmarkPose& pose : result.poses)
    candidates += pose.candidates.size(), successes += pose.successes();
  std::ostringstream text;
  text << "Each planner picked its " << result.request.top_k << " best of the candidates ("
       << result.request.candidate_points
       << " k-means grasp points × the rolls 0, 45, 90, 135°) on each of " << result.poses.size()
       << " resting poses of " << listed(result.test_objects)
       << ", objects the models never saw; every candidate was executed once with the "
          "experiment's protocol ("
       << candidates << " attempts, " << successes << " successful, "
       << decimal(100.0 * fraction(successes, candidates), 0) << "%). ";
  if (!result.request.leave_one_out.empty())
    text << "Each object was held out in turn, the models trained on the others.";
  else if (!result.request.model.empty())
    text << "The model planners used " << result.request.model << ".";
  else if (!result.train_objects.empty())
    text << "The models were trained on " << listed(result.train_objects) << " ("
         << result.training_executed << " executed attempts).";
  else
    text << "No planner needed a model.";
  return text.str();
}

}  // namespace

nlohmann::json benchmark_json(const BenchmarkResult& result) {
  nlohmann::json poses = nlohmann::json::array();
  for (const BenchmarkPose& p : result.poses)
    poses.push_back({{"object", p.object},
                     {"pose", p.pose},
                     {"candidates", p.candidates.size()},
                     {"candidate_successes", p.successes()},
                     {"unfeasible", p.unfeasible()}});
  nlohmann::json planners = nlohmann::json::object();
  for (const PlannerResult& planner : result.planners)
    planners[planner.planner] = planner_json(planner, /*timed=*/true);
  return {{"graspd_version", GRASPD_VERSION},
          {"configuration", proto::request_json(proto::benchmark_request_table(), result.request,
                                                /*all=*/true)},
          {"k", result.request.top_k},
          {"train_objects", result.train_objects},
          {"test_objects", result.test_objects},
          {"training_attempts", result.training_attempts},
          {"training_executed", result.training_executed},
          {"poses", poses},
          {"planners", planners},
          {"upper_bound", planner_json(result.upper_bound, /*timed=*/false)}};
}

std::string benchmark_markdown(const BenchmarkResult& result) {
  std::ostringstream md;
  const int k = result.request.top_k;
  md << "# graspd closed-loop benchmark\n\n";
  if (const proto::BenchmarkAnswer a = proto::benchmark_answer(benchmark_json(result));
      !a.answer.empty())
    md << "**Question:** " << a.question << "\n\n**Answer:** " << a.answer << "\n\n";
  md << summary_text(result) << "\n\n";
  md << "success@1: the top pick of each pose succeeded; success@" << k << ": each of the " << k
     << " picks (n = poses × " << k
     << "), unfeasible picks counted as failures. Wilson 95% intervals in parentheses. "
        "Planning time: the ranking alone, per pose.\n\n";
  md << "| planner | success@1 | success@" << k << " | planning median (ms) | p95 (ms) |\n";
  md << "|---|---|---|---|---|\n";
  for (const PlannerResult* p : every_planner(result)) {
    const bool timed = p != &result.upper_bound;
    md << "| " << planner_label(result, *p) << " | "
       << interval(p->pooled.top_successes, p->pooled.poses) << " | "
       << interval(p->pooled.pick_successes, p->pooled.picks) << " | "
       << (timed ? decimal(quantile(p->planning_s, 0.5) * 1e3, 2) : "—") << " | "
       << (timed ? decimal(quantile(p->planning_s, 0.95) * 1e3, 2) : "—") << " |\n";
  }
  md << "\n## Per object (success@1)\n\n| planner |";
  for (const std::string& object : result.test_objects) md << ' ' << object << " |";
  md << "\n|---|";
  for (std::size_t i = 0; i < result.test_objects.size(); ++i) md << "---|";
  md << '\n';
  for (const PlannerResult* p : every_planner(result)) {
    md << "| " << planner_label(result, *p) << " |";
    for (const std::string& object : result.test_objects) {
      const auto it = p->by_object.find(object);
      const PlannerTally t = it == p->by_object.end() ? PlannerTally{} : it->second;
      md << ' ' << t.top_successes << '/' << t.poses << " |";
    }
    md << '\n';
  }
  md << "\n## Poses\n\n| object | pose | candidates | successful | unfeasible |\n|---|---|---|---|"
        "---|\n";
  for (const BenchmarkPose& pose : result.poses)
    md << "| " << pose.object << " | " << pose.pose << " | " << pose.candidates.size() << " | "
       << pose.successes() << " | " << pose.unfeasible() << " |\n";
  md << "\nEvery number is in `results.json`; every candidate with its outcome in "
        "`candidates.csv`; `report.html` draws each planner's picks on the sensed clouds.\n";
  return md.str();
}

std::string benchmark_html(const BenchmarkResult& result) {
  std::vector<SceneCloud> clouds;
  std::vector<SceneGrasp> grasps;
  std::vector<std::string> groups;
  for (const PlannerResult* p : every_planner(result)) groups.push_back(planner_label(result, *p));
  groups.emplace_back("all candidates");
  for (std::size_t i = 0; i < result.poses.size(); ++i) {
    const BenchmarkPose& pose = result.poses[i];
    clouds.push_back({pose.object, pose.pose, pose.cloud.get()});
    for (const PlannerResult* p : every_planner(result))
      for (const std::size_t c : p->picks.at(i)) {
        const BenchmarkCandidate& cand = pose.candidates.at(c);
        grasps.push_back(
            {planner_label(result, *p), i, cand.point, cand.normal, cand.roll_deg, cand.outcome});
      }
    for (const BenchmarkCandidate& cand : pose.candidates)
      grasps.push_back({"all candidates", i, cand.point, cand.normal, cand.roll_deg, cand.outcome});
  }
  const int k = result.request.top_k;
  std::ostringstream html;
  html << report_page_start("graspd benchmark") << "<h1>graspd closed-loop benchmark</h1>";
  if (const proto::BenchmarkAnswer a = proto::benchmark_answer(benchmark_json(result));
      !a.answer.empty())
    html << "<p class=\"answer\"><b>Question:</b> " << escape_html(a.question)
         << "<br><b>Answer:</b> " << escape_html(a.answer) << "</p>";
  html << "<p>" << escape_html(summary_text(result))
       << " Every number is in <code>results.json</code>, every candidate in "
          "<code>candidates.csv</code>.</p>\n<h2>Results</h2><table><tr><th>planner</th>"
          "<th>success@1</th><th>95% CI</th><th>success@"
       << k << "</th><th>95% CI</th><th>planning median (ms)</th></tr>";
  for (const PlannerResult* p : every_planner(result)) {
    const auto [a_low, a_high] = wilson_interval(p->pooled.top_successes, p->pooled.poses);
    const auto [k_low, k_high] = wilson_interval(p->pooled.pick_successes, p->pooled.picks);
    html << "<tr><td>" << escape_html(planner_label(result, *p)) << "</td><td>"
         << p->pooled.top_successes << "/" << p->pooled.poses << "</td><td>" << decimal(a_low, 2)
         << "–" << decimal(a_high, 2) << "</td><td>" << p->pooled.pick_successes << "/"
         << p->pooled.picks << "</td><td>" << decimal(k_low, 2) << "–" << decimal(k_high, 2)
         << "</td><td>"
         << (p == &result.upper_bound ? "—" : decimal(quantile(p->planning_s, 0.5) * 1e3, 2))
         << "</td></tr>";
  }
  html << "</table>\n"
       << scene_view_html(clouds, grasps, "Each planner's picks, executed", "planner", groups,
                          /*all_choice=*/false)
       << "</body></html>\n";
  return html.str();
}

std::string candidates_csv(const BenchmarkResult& result) {
  std::ostringstream csv;
  csv << "object,pose,candidate,cloud_index,x_m,y_m,z_m,normal_x,normal_y,normal_z,roll_deg,"
         "outcome\n";
  for (const BenchmarkPose& pose : result.poses)
    for (std::size_t c = 0; c < pose.candidates.size(); ++c) {
      const BenchmarkCandidate& cand = pose.candidates[c];
      csv << pose.object << ',' << pose.pose << ',' << c << ',' << cand.cloud_index;
      for (const float v : {cand.point.x(), cand.point.y(), cand.point.z()})
        csv << ',' << decimal(v, 5);
      for (const float v : {cand.normal.x(), cand.normal.y(), cand.normal.z()})
        csv << ',' << decimal(v, 4);
      csv << ',' << decimal(cand.roll_deg, 1) << ',' << to_string(cand.outcome) << '\n';
    }
  return csv.str();
}

void write_benchmark_report(const BenchmarkResult& result, const ConfinedDir& dir) {
  dir.write_file("results.json", benchmark_json(result).dump(1) + "\n");
  dir.write_file("report.md", benchmark_markdown(result));
  dir.write_file("report.html", benchmark_html(result));
  dir.write_file("candidates.csv", candidates_csv(result));
  if (result.models.empty()) return;
  const ConfinedDir models = dir.make_subdir("models");
  for (const auto& [row, model] : result.models)
    models.write_file("4_" + row + ".model", serialize_svm_model(model));
}

}  // namespace graspd
