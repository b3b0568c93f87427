// attempt_features.h — the feature vector of every attempt of a sweep plan, for learning.
//
// Each attempt is described at the sensed cloud point nearest its grasp point (GraspInput::
// cloud_index), on the cloud that point was sampled from (the pose's sensed object points, with
// the sensor noise model when it was on), with that cloud's normals:
//   dch:  the `schulz2017-grasp` preset in the effector frame of the attempt, so the descriptor
//         encodes the roll: band 0 runs along the gripper's Z axis Z_eff (grasp_attempt.h) and
//         the fingers close along the band at 90°. The query angle is 0; the roll is in Z_eff.
//         A roll α turns Z_eff by −α about the surface normal (it turns right-handedly about
//         the approach axis −n), so this equals the global-frame DCH with axis Z_eff(0) at
//         angle −α.
//   shot, spin, fpfh: PCL's descriptors with the same normals and support radius (0.03 m);
//         rotation invariant, so every roll of a point gets the same vector.
//   X+roll: X followed by (sin 2α, cos 2α): the roll as plain features, period 180° because a
//         two-finger gripper turned by 180° makes the same grasp.
//   roll: (sin 2α, cos 2α) alone.
// Columns follow the plan's attempt order; a column whose descriptor failed holds NaN and its
// status says why. Deterministic for any thread count (the descriptors are).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/cancellation.h"
#include "core/features/compute_descriptors.h"
#include "core/features/descriptor.h"
#include "core/geometry/point_cloud.h"
#include "physics/sweeps/sweep.h"

namespace graspd {

// The feature rows of the experiment, in report order, and what each is made of: a descriptor,
// the roll, or both. Their names (the one table of them) are what results, reports, models
// and requests call them.
enum class FeatureRow { dch, shot, spin, fpfh, shot_roll, spin_roll, fpfh_roll, roll };
struct FeatureRowInfo {
  FeatureRow row;
  const char* name;                            // "shot+roll"
  std::optional<DescriptorMethod> descriptor;  // none for the roll alone
  bool roll;                                   // (sin 2α, cos 2α) appended
};
const std::vector<FeatureRowInfo>& feature_rows();
const FeatureRowInfo& feature_row_info(FeatureRow row);
std::optional<FeatureRow> parse_feature_row(std::string_view name);

const std::vector<std::string>& feature_row_names();  // dch, shot, spin, fpfh, shot+roll, …
bool is_feature_row(const std::string& name);

// Throws std::invalid_argument for an unknown row name, and Cancelled (core/common/
// cancellation.h) between poses once `stop` is set.
DescriptorSet attempt_features(const SweepPlan& plan, const std::string& row, int threads = 0,
                               StopFlag stop = nullptr);

// One candidate grasp on a cloud: the point (a column of the cloud), the approach normal the
// effector frame is built from (grasp_attempt.h's effector_axes), and the roll.
struct GraspQuery {
  std::uint32_t point = 0;
  Eigen::Vector3f normal = Eigen::Vector3f::UnitZ();
  double roll_deg = 0.0;
};

// The features of `row` for candidates on one cloud with normals (what attempt_features
// computes pose by pose): for scoring new candidates with a trained model.
DescriptorSet grasp_features(const PointCloud& cloud, const std::vector<GraspQuery>& queries,
                             const std::string& row, int threads = 0);

// The support radius of every feature row's descriptor (the schulz2017-grasp preset's), metres.
double feature_support_radius_m();

// The gripper's Z axis for a grasp at `normal` with `roll_deg` (the effector frame's reference
// axis: effector_axes' third column), in the normal's frame.
Eigen::Vector3f effector_reference_axis(const Eigen::Vector3f& normal, double roll_deg);

}  // namespace graspd
