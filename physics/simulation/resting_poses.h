// resting_poses.h — the ways an object comes to rest on a table: drop it from seeded random
// orientations in Bullet until it is still, merge the rests that are the same pose, keep the K
// most frequent with how often each came up (Dex-Net's stable poses, found by simulation
// rather than by the convex hull's faces, so friction and the centre of mass decide).
//
// Two rests are the same pose when the object lies on the table the same way up to a turn
// about the vertical: their rested vertex sets, centred in x and y, match within
// merge_distance_m (mean nearest-vertex distance both ways, at the best of 72 yaws). So a can
// lying on its side is one pose whichever way round it fell, while a hammer on its left and on
// its right side are two unless they look alike. Drops that never come to rest within
// max_time_s, or fall off the support or roll farther than max_travel_m, are counted, not kept.
//
// Units: metres, seconds, degrees. Deterministic: the same object, parameters and seed give the
// same poses and counts for any thread count (each drop is independent; merging runs in drop
// order). Thread-safe.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "physics/objects/triangle_mesh.h"
#include "physics/simulation/grasp_attempt.h"

namespace graspd {

struct RestingPoseParams {
  int drops = 32;                   // seeded uniform random start orientations
  int max_poses = 4;                // K: the most frequent distinct rests kept
  double drop_clearance_m = 0.02;   // lowest point above the support when released
  double max_time_s = 4.0;          // a drop not at rest by then never settled
  double rolling_friction = 0.001;  // m (Bullet's, PyBullet YCB's): round things stop rolling
  double max_travel_m = 1.0;        // a rest farther (x, y) from where it was dropped rolled away
  // Rests closer than this are one pose; 0: 2% of the object's bounding-box diagonal, at
  // least 2 mm.
  double merge_distance_m = 0.0;
  std::uint64_t seed = 1;
};

struct RestingPose {
  Eigen::Matrix3f rotation;  // model frame → world at rest (the first drop that found it)
  Eigen::Vector3f up_model;  // world +Z seen in the model frame
  int count = 0;             // drops that ended in this pose
  double frequency = 0.0;    // count / drops
  int first_drop = 0;        // the drop whose rest is `rotation`
};

struct RestingPoseSurvey {
  std::vector<RestingPose> poses;  // at most max_poses: most frequent first, ties by first drop
  int drops = 0;
  int settled = 0;                // drops that came to rest on the support
  int never_settled = 0;          // still moving after max_time_s
  int rolled_off = 0;             // fell off the support or travelled beyond max_travel_m
  int distinct = 0;               // distinct poses found, kept or not
  double merge_distance_m = 0.0;  // the threshold used
};

// `mesh`: the object's surface in the model frame (the one the sweeps sense), to place the
// drops and compare the rests. Throws std::invalid_argument on parameters out of range (drops
// 1…10000, max_poses 1…100, positive times and distances).
RestingPoseSurvey find_resting_poses(const SimulatedObject& object, const TriangleMesh& mesh,
                                     double support_height_m, const RestingPoseParams& params,
                                     const PhysicsParams& physics = {}, int threads = 0);

// Drop `index`'s start orientation for `seed`: uniform over the rotations (Shoemake's
// quaternion), from the seed and the index alone.
Eigen::Matrix3f drop_orientation(std::uint64_t seed, int index);

}  // namespace graspd
