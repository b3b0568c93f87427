// experiment_html.h — report.html: the experiment's tables and ROC plots, and the 3D view of
// every object's sensed cloud with the attempted grasps, one angle set or all of them
// (report_html.h). It works offline from the report directory alone.
#pragma once

#include <string>

#include "server/experiment/experiment_json.h"

namespace graspd {

std::string experiment_html(const ExperimentRun& run);

}  // namespace graspd
