// roc_svg.h — one experiment's ROC curves as a self-contained SVG plot (no scripts, no fonts
// beyond the generic sans-serif), one coloured curve per descriptor with its AUC in the legend.
#pragma once

#include <string>

#include "server/experiment/grasp_experiment.h"

namespace graspd {

// The plot's size in pixels (for rendering it to PNG).
inline constexpr int kRocSvgWidth = 660, kRocSvgHeight = 500;

// The rows named in `rows` (in that order; rows the result lacks are skipped).
std::string roc_svg(const ExperimentResult& result, const std::vector<std::string>& rows);

}  // namespace graspd
