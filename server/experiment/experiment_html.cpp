// experiment_html.cpp — report.html: tables, inline SVG plots, and the 3D view (report_html.h).
#include "server/experiment/experiment_html.h"

#include <sstream>

#include "proto/experiment_answer.h"
#include "server/experiment/experiment_report.h"
#include "server/experiment/report_html.h"
#include "server/experiment/roc_svg.h"

namespace graspd {
namespace {

std::string grasp_data_html(const ExperimentRun& run) {
  std::string html = "<h2>The grasp data</h2><div class=\"pair\">";
  for (const ReportTable& table : grasp_data_tables(run))
    html += "<div>" + report_table_html(table) + "</div>";
  return html + "</div>\n";
}

// The pooled results of leave one out: the ranking alone (ExperimentPage::pooled).
std::string pooled_table_html(const ExperimentResult& result) {
  std::ostringstream html;
  html << "<table><tr><th>features</th><th>AUC</th><th>95% CI</th><th>test (succ.)</th></tr>";
  for (const RowResult& row : result.rows)
    html << "<tr><td>" << escape_html(row.row) << (row.roc.constant_scores ? " ⚠ constant" : "")
         << "</td><td>" << decimal(row.roc.auc, 3) << "</td><td>" << decimal(row.auc_ci.lower, 3)
         << "–" << decimal(row.auc_ci.upper, 3) << "</td><td>" << row.n_test << " ("
         << row.test_successes << ")</td></tr>";
  return html.str() + "</table>";
}

std::string tables_html(const ExperimentRun& run, bool pooled) {
  std::ostringstream html;
  html << "<h2>Results</h2><p>AUC of the held-out object's attempts ranked by the SVM's decision "
          "value, with a bootstrap 95% interval."
       << (pooled ? "" : " Accuracy, TPR, FPR and precision at decision value 0.") << "</p>";
  for (const ExperimentResult& result : run.results) {
    html << "<h3>" << escape_html(result.spec.name) << ": train on "
         << to_string(result.spec.train_angles) << " angles, test on "
         << to_string(result.spec.test_angles) << " angles</h3><div class=\"pair\">"
         << roc_svg(result, plotted_rows());
    if (pooled) {
      html << pooled_table_html(result) << "</div>";
      continue;
    }
    html << "<table><tr><th>features</th><th>AUC</th><th>95% CI</th><th>train (succ.)</th>"
            "<th>test (succ.)</th><th>C</th><th>γ</th><th>CV AUC</th><th>acc.</th><th>TPR</th>"
            "<th>FPR</th><th>prec.</th><th>top-3 succ.</th></tr>";
    for (const RowResult& row : result.rows)
      html << "<tr><td>" << escape_html(row.row) << (row.roc.constant_scores ? " ⚠ constant" : "")
           << "</td><td>" << decimal(row.roc.auc, 3) << "</td><td>" << decimal(row.auc_ci.lower, 3)
           << "–" << decimal(row.auc_ci.upper, 3) << "</td><td>" << row.n_train << " ("
           << row.train_successes << ")</td><td>" << row.n_test << " (" << row.test_successes
           << ")</td><td>" << row.search.best.c << "</td><td>" << row.search.best.gamma
           << "</td><td>" << decimal(row.search.best.mean_auc, 3) << "</td><td>"
           << decimal(row.at_threshold.accuracy, 2) << "</td><td>"
           << decimal(row.at_threshold.true_positive_rate, 2) << "</td><td>"
           << decimal(row.at_threshold.false_positive_rate, 2) << "</td><td>"
           << precision_text(row.at_threshold) << "</td><td>" << row.top.picked_successes << "/"
           << row.top.picked << "</td></tr>";
    html << "</table></div>";
    if (!result.rows.empty()) {
      const TopPicks& t = result.rows.front().top;
      html << "<p>Top-3: the model as a grasp planner, the success of its 3 best-scored "
              "candidates on each test pose (unfeasible ones included); picking at random "
              "succeeds at "
           << t.candidate_successes << "/" << t.candidates << ".</p>";
    }
  }
  return html.str();
}

// The question and its answer first, the evidence after (proto/experiment_answer.h).
std::string answer_html(const ExperimentRun& run) {
  const proto::ExperimentAnswer a = proto::experiment_answer(experiment_results_json(run));
  if (a.answer.empty()) return "";
  std::string html = "<p class=\"answer\"><b>Question:</b> " + escape_html(a.question) +
                     "<br><b>Answer:</b> " + escape_html(a.answer);
  if (!a.caution.empty()) html += "<br><b>Caution:</b> " + escape_html(a.caution);
  return html + "</p>";
}

// The attempts drawn: every angle set's, grouped by set; clouds are shared by the sets.
std::string scene_html(const ExperimentRun& run) {
  std::vector<SceneCloud> clouds;
  for (const PlannedPose& pose : run.data.front().plan.poses)
    clouds.push_back({pose.object, pose.pose_name, pose.cloud.get()});
  std::vector<SceneGrasp> grasps;
  std::vector<std::string> groups;
  for (const AngleSetData& set : run.data) {
    groups.push_back(to_string(set.angles));
    for (std::size_t a = 0; a < set.records.size(); ++a) {
      const GraspRecord& r = set.records[a];
      grasps.push_back({to_string(set.angles), set.plan.attempt_pose[a], r.point, r.normal,
                        r.roll_deg, r.outcome});
    }
  }
  return scene_view_html(clouds, grasps, "Sensed clouds and attempted grasps", "angle set", groups,
                         /*all_choice=*/true);
}

}  // namespace

std::string report_table_html(const ReportTable& table) {
  std::ostringstream html;
  if (!table.caption.empty()) html << "<p>" << escape_html(table.caption) << "</p>";
  html << "<table><tr>";
  for (const std::string& h : table.header) html << "<th>" << escape_html(h) << "</th>";
  html << "</tr>";
  for (const auto& row : table.rows) {
    html << "<tr>";
    for (const std::string& cell : row) html << "<td>" << escape_html(cell) << "</td>";
    html << "</tr>";
  }
  html << "</table>";
  return html.str();
}

std::string experiment_html(const ExperimentRun& run, const ExperimentPage& page) {
  const std::string configuration = to_string(run.configuration);
  std::ostringstream html;
  if (page.heading.empty())
    html << report_page_start("graspd experiment: " + configuration)
         << "<h1>graspd experiment: " << configuration << " configuration</h1>" << answer_html(run)
         << "<p>Object set <code>" << escape_html(run.object_set) << "</code>, seed " << run.seed
         << ", sensor noise " << (run.noise ? "on" : "off") << ". Trained on "
         << escape_html(listed(run.options.train_objects)) << ", tested on "
         << escape_html(listed(run.options.test_objects))
         << ". Every number is in "
            "<code>results.json</code>; the data set is <code>attempts.csv</code> and "
            "<code>features/</code>.</p>\n";
  else
    html << report_page_start(page.heading) << "<h1>" << escape_html(page.heading) << "</h1>"
         << page.intro_html;
  html << grasp_data_html(run) << scene_html(run) << tables_html(run, page.pooled)
       << page.after_html << "\n</body></html>\n";
  return html.str();
}

}  // namespace graspd
