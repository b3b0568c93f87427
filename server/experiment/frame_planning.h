// frame_planning.h — a trained model as a grasp planner on a sensed frame: candidate grasps
// (cloud points × rolls) scored by the model's SVM decision value, the best k that are not
// near-copies of each other returned. What grasp.plan serves and the benchmark's model planners
// rank with.
//
// With object_only, the support plane (the table, support_plane.h) is found and only the points
// clear of it are candidates; the features are then computed on those points alone, as the
// experiment computed them on the object's points (its clouds never hold the table). With
// spacing_m > 0 the candidate points are thinned to one per cube (voxel_sampling.h). A
// candidate whose point has no normal, or whose descriptor fails, scores null. Two candidates
// are near-copies when their points lie within distinct_m and their rolls within
// distinct_deg (rolls modulo 180°: a parallel-jaw grasp turned half a turn is the same grasp);
// the best are chosen greedily, best first, skipping near-copies of one already chosen.
//
// Deterministic: the same cloud, model and parameters give the same candidates, scores and
// picks for any thread count. Units: metres, degrees.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/features/descriptor.h"
#include "core/filters/support_plane.h"
#include "core/geometry/point_cloud.h"
#include "core/learning/svm_classifier.h"

namespace graspd {

struct FramePlanParams {
  std::vector<double> angles_deg{0.0, 45.0, 90.0, 135.0};
  bool object_only = false;
  SupportPlaneParams support{0.005f, 0.005f};  // clearance as the experiment's 3–5 mm
  float spacing_m = 0.0f;                      // 0: every candidate point
  int top_k = 3;
  float distinct_m = 0.02f;    // 0: no suppression
  double distinct_deg = 45.0;  // below the 4-roll set's spacing: other rolls stay distinct
  int threads = 1;
};

struct FramePlan {
  std::vector<std::uint32_t> points;  // candidate columns: as asked, or increasing when thinned
  std::vector<std::optional<double>> scores;  // point-major: points × angles_deg
  std::vector<std::size_t> best;              // candidate indices into scores, best first
  std::optional<SupportPlane> support;        // with object_only
};

// `points`: the candidate columns asked for (empty: every finite point). Throws
// std::invalid_argument when the model's dimension is not the row's, or for an unknown row.
FramePlan plan_frame(const PointCloud& cloud, std::vector<std::uint32_t> points,
                     const SvmModel& model, const std::string& row,
                     const FramePlanParams& params = {});

// The model's decision value per feature column; NaN where the column is not finite. Throws
// std::invalid_argument naming the row when the dimensions differ.
std::vector<double> model_scores(const SvmModel& model, const DescriptorSet& features,
                                 const std::string& row);

}  // namespace graspd
