// report_html.h — the pieces the report pages share (report.html of the experiment and of the
// benchmark): text escaping, and the 3D view of sensed clouds with grasps drawn as small
// grippers at their roll, coloured by outcome (green success, red failed, grey unfeasible), that
// a person can turn (drag) and zoom (wheel), one pose and one group of grasps at a time, chosen
// by the pickers or by the page's URL (report.html#object=hammer&pose=upright&set=model:dch).
//
// The view works offline from the report directory alone: three.js (the npm package `three`,
// vendored into the build by CMake) is inlined and loaded as a module from a blob URL, which
// file:// pages allow. When the vendored copy is missing the page keeps its tables and says why
// the 3D view is absent. Clouds are thinned to at most 4000 points per pose. Pure functions.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/geometry/point_cloud.h"
#include "physics/simulation/grasp_attempt.h"

namespace graspd {

// The vendored three.module.min.js: $GRASPD_THREE_JS when set, else the build's copy.
std::string three_js_path();

std::string escape_html(const std::string& text);

// `value` with `digits` after the point ("0.750").
std::string decimal(double value, int digits);

// "can and drill", "a, b and c".
std::string listed(const std::vector<std::string>& names);

// The document up to and including <body>: title, the error recorder a headless check reads
// (console errors counted on <html>), the shared style.
std::string report_page_start(const std::string& title);

struct SceneCloud {
  std::string object, pose;
  const PointCloud* cloud = nullptr;  // world frame, metres; borrowed for the call
};

// One grasp drawn: at `point` approaching along −normal, rolled by roll_deg (grasp_attempt.h's
// effector frame), in the group a picker selects (an angle set, a planner).
struct SceneGrasp {
  std::string group;
  std::size_t cloud = 0;  // index into the clouds
  Eigen::Vector3f point, normal;
  double roll_deg = 0.0;
  GraspOutcome outcome = GraspOutcome::unfeasible;
};

// The view's heading, pickers (pose; `group_label` over `groups`, with an "all" choice first
// when `all_choice`), colour key, canvas, its data and its script.
std::string scene_view_html(const std::vector<SceneCloud>& clouds,
                            const std::vector<SceneGrasp>& grasps, const std::string& heading,
                            const std::string& group_label, const std::vector<std::string>& groups,
                            bool all_choice);

}  // namespace graspd
