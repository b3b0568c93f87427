// experiment_report.h — the directory a person opens after an experiment:
//   results.json          every number (experiment_json.h)
//   report.md             the data tables beside the paper's, one AUC table per experiment,
//                         the conventions, and warnings (reduced folds, constant scores)
//   report.html           the tables, the plots and a 3D view of the clouds and grasps
//                         (experiment_html.h), offline
//   roc_<train>to<test>.svg  one ROC plot per experiment with the four descriptors, and a PNG
//                         copy drawn by headless Chromium (headless_browser.h) when present
//   attempts.csv          every attempt of every angle set: where, what roll, what happened
//   features/<row>.libsvm each feature row in libsvm's text format, rows as in attempts.csv
//   models/<name>.model   each trained classifier (svm_classifier.h's text form)
// so that any other tool can redo the learning. Written into a ConfinedDir (core/common/
// confined_dir.h): no symlink inside it is followed, each file appears whole through a temporary
// file and a rename, and files of the same names are replaced. The PNG plots are drawn in a
// private temporary folder and copied in.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "core/common/confined_dir.h"
#include "server/experiment/experiment_json.h"

namespace graspd {

// The rows the ROC plots show: every feature row (those the run learned appear).
const std::vector<std::string>& plotted_rows();

// One model per training angle set and feature row, named "<train angles>_<row>" (the
// experiments 4→4 and 4→5 train the same model).
std::vector<std::string> model_names(const ExperimentRun& run);

// The file name of an experiment's plot without its extension: "roc_4to5".
std::string roc_file_stem(const ExperimentSpec& spec);

struct WrittenReport {
  std::vector<std::string> notes;  // what could not be made (the PNG plots without a browser)
  std::map<std::string, std::string> model_sha256;  // model name → SHA-256 of its file's bytes
};

// Throws ConfinedFileError naming the file that could not be written (its kind says whether the
// disk is full), and Cancelled once features.stop() is set.
WrittenReport write_experiment_report(const ExperimentRun& run, ExperimentCache& features,
                                      const ConfinedDir& dir);

// The PNG copy of an SVG plot (kRocSvgWidth × kRocSvgHeight), drawn by headless Chromium in a
// private temporary folder; "" with `error` set when there is no browser or it failed.
std::string png_of_svg(const std::string& svg, std::string& error);

// A table as text cells, which report.md and report.html each render.
struct ReportTable {
  std::string caption;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

// The table in Markdown: the caption (when there is one) as a paragraph, then the table and a
// blank line.
std::string markdown_table(const ReportTable& table);

// The grasp data: attempts per object and angle set (the paper's Table 2) and per angle set
// (Table 1), with the paper's counts beside ours in the paper configuration of its objects.
std::vector<ReportTable> grasp_data_tables(const ExperimentRun& run);

// report.md's text, for printing.
std::string experiment_markdown(const ExperimentRun& run);

// The precision at the threshold as the tables show it: "—" when nothing was predicted a
// success (undefined), else two decimals.
std::string precision_text(const ThresholdMetrics& m);

}  // namespace graspd
