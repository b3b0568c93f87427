// experiment_html.h — report.html: the experiment's tables and ROC plots, and a 3D view of every
// object's sensed cloud with the attempted grasps drawn as small grippers at their roll,
// coloured by outcome (green success, red failed, grey unfeasible), that a person can turn
// (drag) and zoom (wheel).
//
// The page works offline from the report directory alone: three.js (the npm package `three`,
// vendored into the build by CMake) is inlined and loaded as a module from a blob URL, which
// file:// pages allow. When the vendored copy is missing the page still has the tables and
// plots, and says why the 3D view is absent. Clouds are thinned to at most 4000 points per pose.
#pragma once

#include <string>

#include "server/experiment/experiment_json.h"

namespace graspd {

// The vendored three.module.min.js: $GRASPD_THREE_JS when set, else the build's copy.
std::string three_js_path();

std::string experiment_html(const ExperimentRun& run);

}  // namespace graspd
