// experiment_report.cpp — report.md, attempts.csv, the libsvm files and the plots.
#include "server/experiment/experiment_report.h"

#include <stdlib.h>  // mkdtemp

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "core/common/sha256.h"
#include "physics/sweeps/paper_sweeps.h"
#include "proto/experiment_answer.h"
#include "server/experiment/attempt_features.h"
#include "server/experiment/experiment_html.h"
#include "server/experiment/headless_browser.h"
#include "server/experiment/roc_svg.h"

namespace graspd {
namespace fs = std::filesystem;

namespace {

std::string format(const char* pattern, auto... values) {
  char text[256];
  std::snprintf(text, sizeof text, pattern, values...);
  return text;
}

std::string counts_text(const OutcomeCounts& c) {
  return std::to_string(c[0]) + " / " + std::to_string(c[1]) + " / " + std::to_string(c[2]);
}

std::vector<std::string> count_cells(const OutcomeCounts& c) {
  return {std::to_string(c[0]), std::to_string(c[1]), std::to_string(c[2]),
          std::to_string(c[0] + c[1] + c[2])};
}

}  // namespace

std::string markdown_table(const ReportTable& table) {
  std::ostringstream md;
  if (!table.caption.empty()) md << table.caption << "\n\n";
  md << '|';
  for (const std::string& h : table.header) md << ' ' << h << " |";
  md << "\n|";
  for (std::size_t i = 0; i < table.header.size(); ++i) md << "---|";
  md << "\n";
  for (const auto& row : table.rows) {
    md << '|';
    for (const std::string& cell : row) md << ' ' << cell << " |";
    md << "\n";
  }
  md << "\n";
  return md.str();
}

std::vector<ReportTable> grasp_data_tables(const ExperimentRun& run) {
  const bool paper =
      run.configuration == PaperConfiguration::paper && run.object_set == "schulz2017";
  ReportTable per_object{std::string("Attempts per object and angle set (Table 2") +
                             (paper ? "; the paper's counts beside ours" : "") +
                             "). Unfeasible attempts are left out of learning.",
                         {"object", "angles", "success", "failed", "unfeasible", "total"},
                         {}};
  ReportTable per_set{
      "Per angle set (Table 1):", {"angles", "success", "failed", "unfeasible", "total"}, {}};
  if (paper) {
    per_object.header.push_back("paper S / F / U");
    per_set.header.push_back("paper S / F / U");
  }
  OutcomeCounts all{};
  for (const auto& [set, objects] : outcome_table(run.data)) {
    OutcomeCounts ours{}, theirs{};
    for (const auto& [object, c] : objects) {
      std::vector<std::string> row = {object, set};
      for (std::string& cell : count_cells(c)) row.push_back(std::move(cell));
      const auto known = paper_table2().find({object, set});
      if (paper) row.push_back(known != paper_table2().end() ? counts_text(known->second) : "");
      per_object.rows.push_back(std::move(row));
      for (std::size_t k = 0; k < 3; ++k) {
        all[k] += c[k];
        ours[k] += c[k];
        if (known != paper_table2().end()) theirs[k] += known->second[k];
      }
    }
    std::vector<std::string> row = {set};
    for (std::string& cell : count_cells(ours)) row.push_back(std::move(cell));
    if (paper) row.push_back(counts_text(theirs));
    per_set.rows.push_back(std::move(row));
  }
  std::vector<std::string> total = {"total", "-"};
  for (std::string& cell : count_cells(all)) total.push_back(std::move(cell));
  if (paper) total.push_back("64 / 74 / 93");
  per_object.rows.push_back(std::move(total));
  return {per_object, per_set};
}

namespace {

void data_tables(std::ostringstream& md, const ExperimentRun& run) {
  md << "## The grasp data\n\n";
  for (const ReportTable& table : grasp_data_tables(run)) md << markdown_table(table);
}

}  // namespace

std::string precision_text(const ThresholdMetrics& m) {
  // Nothing predicted a success: the precision is undefined, not 0.
  if (m.true_positives + m.false_positives == 0) return "—";
  return format("%.2f", m.precision);
}

namespace {

void result_table(std::ostringstream& md, const ExperimentResult& result) {
  md << "### " << result.spec.name << ": train on " << to_string(result.spec.train_angles)
     << " angles, test on " << to_string(result.spec.test_angles) << " angles\n\n"
     << "![ROC](" << roc_file_stem(result.spec) << ".svg)\n\n"
     << "| features | AUC | 95% CI | train (succ.) | test (succ.) | C | γ | folds | CV AUC | "
        "accuracy | TPR | FPR | precision | top-3 succ. |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  std::vector<std::string> warnings;
  for (const RowResult& row : result.rows) {
    const ThresholdMetrics& m = row.at_threshold;
    md << "| " << row.row << " | " << format("%.3f", row.roc.auc) << " | "
       << format("%.3f–%.3f", row.auc_ci.lower, row.auc_ci.upper) << " | " << row.n_train << " ("
       << row.train_successes << ") | " << row.n_test << " (" << row.test_successes << ") | "
       << format("%g", row.search.best.c) << " | " << format("%g", row.search.best.gamma) << " | "
       << row.search.folds << " | " << format("%.3f", row.search.best.mean_auc) << " | "
       << format("%.2f", m.accuracy) << " | " << format("%.2f", m.true_positive_rate) << " | "
       << format("%.2f", m.false_positive_rate) << " | " << precision_text(m) << " | "
       << row.top.picked_successes << "/" << row.top.picked << " |\n";
    if (row.roc.constant_scores)
      warnings.push_back(row.row +
                         ": every test attempt got the same score; its AUC of 0.5 "
                         "says the model ranks nothing");
    if (row.search.folds < row.search.requested_folds)
      warnings.push_back(row.row + ": " + std::to_string(row.search.folds) + " folds instead of " +
                         std::to_string(row.search.requested_folds) +
                         " (too few grasp points with a success or a failure)");
    if (row.train_excluded + row.test_excluded > 0)
      warnings.push_back(row.row + ": " + std::to_string(row.train_excluded) + " training and " +
                         std::to_string(row.test_excluded) +
                         " test attempts left out (invalid descriptor)");
  }
  if (!result.rows.empty()) {
    const TopPicks& t = result.rows.front().top;
    md << "\nTop-3: the model as a grasp planner, its 3 best-scored candidates on each test pose "
          "(unfeasible ones included); picking at random succeeds at "
       << t.candidate_successes << "/" << t.candidates << " = "
       << format("%.0f%%", t.candidates ? 100.0 * static_cast<double>(t.candidate_successes) /
                                              static_cast<double>(t.candidates)
                                        : 0.0)
       << ".\n";
  }
  md << "\n";
  for (const std::string& w : warnings) md << "- " << w << "\n";
  if (!warnings.empty()) md << "\n";
}

bool valid_column(const DescriptorSet& f, std::size_t a) {
  return f.status[a] == DescriptorStatus::ok &&
         f.values.col(static_cast<Eigen::Index>(a)).allFinite();
}

std::string attempts_csv(const ExperimentRun& run, ExperimentCache& features,
                         const std::vector<std::string>& rows) {
  std::ostringstream csv;
  csv << "angle_set,attempt,object,pose,grasp_point,roll_deg,outcome,reason,x_m,y_m,z_m,"
         "normal_x,normal_y,normal_z,cloud_index,invalid_features\n";
  for (const AngleSetData& set : run.data)
    for (std::size_t a = 0; a < set.records.size(); ++a) {
      const GraspRecord& r = set.records[a];
      std::string invalid;
      for (const std::string& row : rows)
        if (!valid_column(features.features(set, row), a))
          invalid += (invalid.empty() ? "" : ";") + row;
      csv << to_string(set.angles) << ',' << a << ',' << r.object << ','
          << set.plan.poses[set.plan.attempt_pose[a]].pose_name << ',' << r.grasp_point << ','
          << r.roll_deg << ',' << to_string(r.outcome) << ',' << to_string(r.reason) << ','
          << format("%.6f,%.6f,%.6f,%.6f,%.6f,%.6f", r.point.x(), r.point.y(), r.point.z(),
                    r.normal.x(), r.normal.y(), r.normal.z())
          << ',' << r.cloud_index << ',' << invalid << "\n";
    }
  return csv.str();
}

// libsvm's format: label (+1 success, −1 failed, 0 unfeasible) then index:value for the non-zero
// features. libsvm has no missing-value marker, so an attempt whose descriptor is invalid gets
// label 0 and no features, like an unfeasible one; attempts.csv's invalid_features says which.
std::string libsvm_text(const ExperimentRun& run, ExperimentCache& features,
                        const std::string& row) {
  std::ostringstream out;
  for (const AngleSetData& set : run.data) {
    const DescriptorSet& f = features.features(set, row);
    for (std::size_t a = 0; a < set.records.size(); ++a) {
      const auto column = f.values.col(static_cast<Eigen::Index>(a));
      const bool valid = valid_column(f, a);
      const GraspOutcome outcome = set.records[a].outcome;
      out << (!valid || outcome == GraspOutcome::unfeasible
                  ? "0"
                  : (outcome == GraspOutcome::success ? "+1" : "-1"));
      if (valid)
        for (Eigen::Index r = 0; r < column.size(); ++r)
          if (column[r] != 0.0f) out << ' ' << r + 1 << ':' << format("%.9g", column[r]);
      out << "\n";
    }
  }
  return out.str();
}

}  // namespace

// The PNG copy of an SVG plot, drawn by the browser in a private temporary folder (the browser
// writes by path; the report folder is written only by descriptor). "" with `error` set when
// there is no browser or it failed.
std::string png_of_svg(const std::string& svg, std::string& error) {
  std::string folder = (fs::temp_directory_path() / "graspd-plot-XXXXXX").string();
  if (!mkdtemp(folder.data())) {
    error = "cannot create a temporary folder for the plots";
    return "";
  }
  const fs::path svg_path = fs::path(folder) / "plot.svg", png_path = fs::path(folder) / "plot.png";
  std::string png;
  {
    std::ofstream(svg_path, std::ios::binary) << svg;
    const BrowserResult drawn =
        screenshot(svg_path.string(), png_path.string(), kRocSvgWidth, kRocSvgHeight);
    if (!drawn.ok) {
      error = drawn.error;
    } else {
      std::ifstream in(png_path, std::ios::binary);
      png.assign(std::istreambuf_iterator<char>(in), {});
      if (png.empty()) error = "the browser wrote no PNG";
    }
  }
  std::error_code ignored;
  fs::remove_all(folder, ignored);
  return png;
}

const std::vector<std::string>& plotted_rows() {
  return feature_row_names();  // every row: a curve another hides is dashed (roc_svg.h)
}

std::vector<std::string> model_names(const ExperimentRun& run) {
  std::vector<std::string> names;
  for (const ExperimentResult& result : run.results)
    for (const RowResult& row : result.rows) {
      const std::string name = std::string(to_string(result.spec.train_angles)) + "_" + row.row;
      if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
    }
  return names;
}

std::string roc_file_stem(const ExperimentSpec& spec) {
  return std::string("roc_") + to_string(spec.train_angles) + "to" + to_string(spec.test_angles);
}

std::string experiment_markdown(const ExperimentRun& run) {
  std::ostringstream md;
  md << "# graspd experiment: " << to_string(run.configuration) << " configuration\n\n";
  const proto::ExperimentAnswer answer = proto::experiment_answer(experiment_results_json(run));
  if (!answer.answer.empty()) {
    md << "**Question:** " << answer.question << "\n\n**Answer:** " << answer.answer << "\n\n";
    if (!answer.caution.empty()) md << "**Caution:** " << answer.caution << "\n\n";
  }
  md << "Object set `" << run.object_set << "`, seed " << run.seed << ", sensor noise "
     << (run.noise ? "on" : "off") << ", smoothing "
     << (run.smoothing
             ? format("σ %.4g m within %.4g m", run.smoothing->sigma_m, run.smoothing->radius_m)
             : std::string("off"))
     << ". Train on ";
  for (const std::string& o : run.options.train_objects) md << o << ' ';
  md << "(" << run.options.search.folds
     << "-fold cross-validation over C and γ, folds that keep the rolls of a grasp point "
        "together); test on ";
  for (const std::string& o : run.options.test_objects) md << o << ' ';
  md << "(never seen in training).\n\n";
  data_tables(md, run);
  md << "## Results\n\nAUC of the test object's attempts ranked by the SVM's decision value, "
        "with a stratified bootstrap 95% interval ("
     << run.options.bootstrap_resamples
     << " resamples). Accuracy, TPR, FPR and precision are at the SVM's own threshold "
        "(decision value 0).\n\n";
  for (const ExperimentResult& result : run.results) result_table(md, result);
  md << "## Conventions\n\n"
     << "- **DCH** is the `schulz2017-grasp` preset (8 half-line bands, 72 values) in the "
        "effector frame of each attempt: band 0 runs along the gripper's Z axis and the fingers "
        "close along the band at 90°. A roll α turns that axis by −α about the surface normal, "
        "so our descriptor equals the global-frame DCH with the roll-0 axis at angle −α.\n"
     << "- **SHOT, Spin Images, FPFH** (PCL) at the same cloud point, with the same normals and "
        "support radius (0.03 m); they are rotation invariant, so every roll of a point has the "
        "same vector.\n"
     << "- **X+roll** adds (sin 2α, cos 2α) to X; **roll** is those two alone: what knowing "
        "the roll buys without an oriented descriptor.\n"
     << "- Every attempt is described at the sensed cloud point nearest its grasp point, on "
        "the cloud the point was sampled from.\n"
     << "- `attempts.csv` lists every attempt; `features/<row>.libsvm` has the same rows "
        "(label +1 success, −1 failed, 0 unfeasible or invalid descriptor; the CSV's "
        "`invalid_features` names the rows whose descriptor failed for that attempt).\n";
  return md.str();
}

WrittenReport write_experiment_report(const ExperimentRun& run, ExperimentCache& features,
                                      const ConfinedDir& dir) {
  WrittenReport written;
  const ConfinedDir models = dir.make_subdir("models");
  for (const ExperimentResult& result : run.results)
    for (const RowResult& row : result.rows) {
      const std::string name = std::string(to_string(result.spec.train_angles)) + "_" + row.row;
      if (written.model_sha256.count(name)) continue;  // 4→4 and 4→5 share their models
      const std::string text = serialize_svm_model(row.search.model);
      models.write_file(name + ".model", text);
      written.model_sha256[name] = sha256_hex(text);
    }
  dir.write_file("results.json", experiment_results_json(run).dump(2) + "\n");
  dir.write_file("report.md", experiment_markdown(run));
  dir.write_file("report.html", experiment_html(run));
  const std::vector<std::string>& rows =
      run.options.rows.empty() ? feature_row_names() : run.options.rows;
  throw_if_stopped(features.stop());
  dir.write_file("attempts.csv", attempts_csv(run, features, rows));
  bool drawing = true;  // until the first plot fails: said once
  for (const ExperimentResult& result : run.results) {
    const std::string svg = roc_svg(result, plotted_rows());
    dir.write_file(roc_file_stem(result.spec) + ".svg", svg);
    if (!drawing) continue;
    throw_if_stopped(features.stop());
    std::string error;
    const std::string png = png_of_svg(svg, error);
    if (png.empty()) {
      written.notes.push_back("no PNG plots: " + error);
      drawing = false;
      continue;
    }
    dir.write_file(roc_file_stem(result.spec) + ".png", png);
  }
  const ConfinedDir feature_files = dir.make_subdir("features");
  for (const std::string& row : rows) {
    throw_if_stopped(features.stop());
    feature_files.write_file(row + ".libsvm", libsvm_text(run, features, row));
  }
  return written;
}

}  // namespace graspd
