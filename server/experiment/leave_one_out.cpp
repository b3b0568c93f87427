// leave_one_out.cpp — see leave_one_out.h.
#include "server/experiment/leave_one_out.h"

#include <algorithm>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "server/experiment/experiment_html.h"
#include "server/experiment/experiment_report.h"
#include "server/experiment/headless_browser.h"
#include "server/experiment/report_html.h"
#include "server/experiment/roc_svg.h"

namespace graspd {
namespace {

nlohmann::json auc_json(const RowResult& row) {
  return {{"auc", row.roc.auc},
          {"auc_ci", {row.auc_ci.lower, row.auc_ci.upper}},
          {"n_test", row.n_test},
          {"test_successes", row.test_successes}};
}

// The pooled row: every fold's test attempts of `name` in `experiment` as one ranking.
RowResult pooled_row(const std::vector<LeaveOneOutFold>& folds, std::size_t experiment,
                     const std::string& name, const ExperimentOptions& options) {
  RowResult pooled;
  pooled.row = name;
  std::vector<double> scores;
  for (const LeaveOneOutFold& fold : folds) {
    if (!fold.error.empty()) continue;
    for (const RowResult& row : fold.results[experiment].rows) {
      if (row.row != name) continue;
      scores.insert(scores.end(), row.test_scores.begin(), row.test_scores.end());
      pooled.test_labels.insert(pooled.test_labels.end(), row.test_labels.begin(),
                                row.test_labels.end());
      pooled.n_test += row.n_test;
      pooled.test_successes += row.test_successes;
      pooled.dim = row.dim;
    }
  }
  const Eigen::VectorXd values =
      Eigen::Map<const Eigen::VectorXd>(scores.data(), static_cast<Eigen::Index>(scores.size()));
  pooled.roc = roc_curve(values, pooled.test_labels);
  RocBootstrap bootstrap =
      bootstrap_roc(values, pooled.test_labels, options.bootstrap_resamples, options.seed);
  pooled.auc_ci = bootstrap.auc;
  pooled.roc_band = std::move(bootstrap.band);
  pooled.test_scores = std::move(scores);
  return pooled;
}

}  // namespace

LeaveOneOutResult run_leave_one_out(const std::vector<AngleSetData>& data,
                                    const std::vector<ExperimentSpec>& specs,
                                    const ExperimentOptions& options,
                                    const std::vector<std::string>& objects,
                                    ExperimentCache& cache) {
  if (objects.size() < 2) throw std::invalid_argument("'leave_one_out' needs at least two objects");
  LeaveOneOutResult result;
  for (const std::string& held_out : objects) {
    ExperimentOptions fold_options = options;
    fold_options.test_objects = {held_out};
    fold_options.train_objects.clear();
    for (const std::string& other : objects)
      if (other != held_out) fold_options.train_objects.push_back(other);
    cache.forget_searches();
    LeaveOneOutFold fold;
    fold.held_out = held_out;
    try {
      fold.results = run_experiments(data, specs, fold_options, cache);
    } catch (const std::invalid_argument& e) {
      fold.error = e.what();  // one class only among its attempts, or too few grasp points
    }
    result.folds.push_back(std::move(fold));
  }
  const auto first = std::find_if(result.folds.begin(), result.folds.end(),
                                  [](const LeaveOneOutFold& fold) { return fold.error.empty(); });
  if (first == result.folds.end()) return result;  // no fold has a ROC: nothing to pool
  for (std::size_t e = 0; e < specs.size(); ++e) {
    ExperimentResult pooled{specs[e], {}};
    for (const RowResult& row : first->results[e].rows)
      pooled.rows.push_back(pooled_row(result.folds, e, row.row, options));
    result.pooled.push_back(std::move(pooled));
  }
  return result;
}

nlohmann::json leave_one_out_json(const LeaveOneOutResult& result) {
  nlohmann::json objects = nlohmann::json::object();
  for (const LeaveOneOutFold& fold : result.folds) {
    if (!fold.error.empty()) {
      objects[fold.held_out] = {{"error", fold.error}};
      continue;
    }
    for (const ExperimentResult& e : fold.results)
      for (const RowResult& row : e.rows)
        objects[fold.held_out][e.spec.name][row.row] = auc_json(row);
  }
  nlohmann::json pooled = nlohmann::json::object();
  for (const ExperimentResult& e : result.pooled)
    for (const RowResult& row : e.rows) pooled[e.spec.name][row.row] = auc_json(row);
  return {{"objects", objects}, {"pooled", pooled}};
}

std::vector<ReportTable> leave_one_out_tables(const LeaveOneOutResult& result,
                                              std::string_view strong) {
  std::vector<ReportTable> tables;
  char cell[64];
  for (const ExperimentResult& pooled : result.pooled) {
    ReportTable table{pooled.spec.name + ": each object held out", {"held out"}, {}};
    for (const RowResult& row : pooled.rows) table.header.push_back(row.row);
    for (const LeaveOneOutFold& fold : result.folds) {
      std::vector<std::string> cells{fold.held_out};
      if (!fold.error.empty()) cells.push_back("no ROC: " + fold.error);
      for (const ExperimentResult& e : fold.results)
        if (e.spec.name == pooled.spec.name)
          for (const RowResult& row : e.rows) {
            std::snprintf(cell, sizeof cell, "%.3f (%zu)", row.roc.auc, row.n_test);
            cells.emplace_back(cell);
          }
      table.rows.push_back(std::move(cells));
    }
    const std::string mark(strong);
    std::vector<std::string> cells{mark + "pooled" + mark};
    for (const RowResult& row : pooled.rows) {
      std::snprintf(cell, sizeof cell, "%.3f", row.roc.auc);
      std::string text = mark + cell + mark;
      std::snprintf(cell, sizeof cell, " %.3f–%.3f (%zu)", row.auc_ci.lower, row.auc_ci.upper,
                    row.n_test);
      cells.push_back(text + cell);
    }
    table.rows.push_back(std::move(cells));
    tables.push_back(std::move(table));
  }
  return tables;
}

std::string leave_one_out_markdown(const LeaveOneOutResult& result) {
  std::string md;
  for (ReportTable table : leave_one_out_tables(result, "**")) {
    md += "\n### " + table.caption + "\n\n";
    table.caption.clear();
    md += markdown_table(table);
  }
  return md;
}

namespace {

// The page's introduction: what leave one out is, and the run it comes from.
std::string leave_one_out_intro(const ExperimentRun& run, const LeaveOneOutResult& result) {
  std::vector<std::string> objects;
  for (const LeaveOneOutFold& fold : result.folds) objects.push_back(fold.held_out);
  return "<p>Each object is held out in turn: trained on all the others, tested on it. The "
         "results below are pooled: every fold's test attempts ranked together, each by its own "
         "fold's model, with the stratified-bootstrap 95% interval; the tables at the end give "
         "each held-out object's own AUC. Objects " +
         escape_html(listed(objects)) + "; object set <code>" + escape_html(run.object_set) +
         "</code>, seed " + std::to_string(run.seed) + ", sensor noise " +
         (run.noise ? "on" : "off") + ". Every number is in <code>results.json</code>.</p>\n";
}

std::string leave_one_out_folds_html(const LeaveOneOutResult& result) {
  std::string html = "<h2>Each object held out</h2>";
  for (ReportTable table : leave_one_out_tables(result)) {
    html += "<h3>" + escape_html(table.caption) + "</h3>";
    table.caption.clear();
    html += report_table_html(table);
  }
  return html + "\n";
}

}  // namespace

std::vector<std::string> write_leave_one_out_report(const ExperimentRun& run,
                                                    const LeaveOneOutResult& result,
                                                    const ConfinedDir& dir) {
  ExperimentRun pooled_run = run;
  pooled_run.results = result.pooled;
  nlohmann::json results = experiment_results_json(pooled_run);
  results["leave_one_out"] = leave_one_out_json(result);
  dir.write_file("results.json", results.dump(2) + "\n");
  std::string md =
      "# Leave one out\n\nEach object is held out in turn: trained on all the "
      "others, tested on it. AUC on the held-out object's executed attempts (their "
      "count in brackets); pooled: every fold's test attempts ranked together, each "
      "by its own fold's model, with the stratified-bootstrap 95% interval.\n";
  md += leave_one_out_markdown(result);
  dir.write_file("report.md", md);
  dir.write_file("report.html",
                 experiment_html(pooled_run, {"graspd experiment: leave one out",
                                              leave_one_out_intro(run, result),
                                              leave_one_out_folds_html(result), true}));
  std::vector<std::string> notes;
  for (const ExperimentResult& pooled : result.pooled) {
    const std::string svg = roc_svg(pooled, plotted_rows());
    dir.write_file(roc_file_stem(pooled.spec) + ".svg", svg);
    if (!notes.empty()) continue;
    std::string error;
    const std::string png = png_of_svg(svg, error);
    if (png.empty())
      notes.push_back("no PNG plots: " + error);
    else
      dir.write_file(roc_file_stem(pooled.spec) + ".png", png);
  }
  return notes;
}

}  // namespace graspd
