// grasp_planners.h — ways to pick grasps among a pose's candidates (cloud points × rolls), for
// the closed-loop benchmark (benchmark.h): uniform random, the antipodal heuristic that GPD and
// Dex-Net sample with, a trained model's decision values, and the two stages together.
//
// The antipodal test of a candidate: the fingers close along the effector frame's Y axis
// (grasp_attempt.h) about the centre halfway along the pads (the point moved grasp_depth_m −
// finger_length_m / 2 along the approach); the cloud points inside the closing slab (along the
// approach within half a finger length of the centre, across it within pad_half_width_m) give
// one contact at each end, the outermost point on either side. A side without a point, or
// whose outermost point lies beyond half the opening (the object is wider than the open
// fingers), gives no grasp. It passes when both contact normals (outward) lie
// inside the friction cone of the closing line: within friction_cone_deg of +Y on the +Y side
// and of −Y on the other. Its score is the mean cosine of those two angles (1: perfectly
// antipodal); a candidate without two contacts scores −1.
//
// Rankings are candidate indices, best first; ties keep the candidates' order. Deterministic
// and thread-safe.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/geometry/point_cloud.h"
#include "physics/simulation/grasp_attempt.h"

namespace graspd {

struct AntipodalParams {
  double friction_cone_deg = 20.0;  // GPD's; Dex-Net's mu = 0.8 is atan(0.8) = 38.7 deg
  double max_opening_m = 0.09;      // the gripper's (PhysicsParams::max_opening_m)
  double finger_length_m = 0.05;
  double grasp_depth_m = 0.045;
  double pad_half_width_m = 0.01;
};

struct AntipodalScore {
  bool passes = false;
  double alignment = -1.0;  // mean cosine of the contact normals to the closing line
};

// One score per candidate; `cloud` is the pose's sensed object points with normals.
std::vector<AntipodalScore> antipodal_scores(const PointCloud& cloud,
                                             const std::vector<GraspInput>& candidates,
                                             const AntipodalParams& params);

// The candidates in a seeded uniform random order (the same on every platform).
std::vector<std::size_t> random_ranking(std::size_t candidates, std::uint64_t seed);

// Highest score first; NaN scores last. Ties keep the candidates' order.
std::vector<std::size_t> score_ranking(const std::vector<double>& scores);

// Passing candidates first, each group by `scores` (the alignment for the heuristic alone, a
// model's decision values for the two stages), NaN last within its group.
std::vector<std::size_t> filtered_ranking(const std::vector<AntipodalScore>& filter,
                                          const std::vector<double>& scores);

// Wilson's 95% score interval of `successes` out of `trials` ({0, 1} for no trials).
std::pair<double, double> wilson_interval(std::size_t successes, std::size_t trials);

}  // namespace graspd
