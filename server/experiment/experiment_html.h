// experiment_html.h — report.html: the experiment's tables and ROC plots, and the 3D view of
// every object's sensed cloud with the attempted grasps, one angle set or all of them
// (report_html.h). It works offline from the report directory alone.
#pragma once

#include <string>

#include "server/experiment/experiment_json.h"
#include "server/experiment/experiment_report.h"

namespace graspd {

// What a page that is not the plain experiment's (leave one out) puts in place of its heading
// and its question and answer (`intro_html`, already HTML), and after the results.
struct ExperimentPage {
  std::string heading;  // empty: "graspd experiment: <configuration> configuration"
  std::string intro_html;
  std::string after_html;
  // The results are pooled over folds that each trained their own models: the tables show the
  // ranking's AUC, interval and test counts only (no training set, grid choice, threshold or
  // top picks of one model).
  bool pooled = false;
};

std::string experiment_html(const ExperimentRun& run, const ExperimentPage& page = {});

// One table: its caption (when there is one) as a paragraph, then the table, cells escaped.
std::string report_table_html(const ReportTable& table);

}  // namespace graspd
