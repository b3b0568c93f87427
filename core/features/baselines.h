// baselines.h — the paper's comparison descriptors through PCL: SHOT (352 values),
// Spin Images (153, image width 8) and FPFH (33).
//
// Same inputs as DCH: a cloud with normals, queries naming its points, a support radius in
// metres. These descriptors are rotation invariant, so a query's angle and effector axis are
// ignored and a point asked for at several angles gets identical columns. PCL marks failures
// (no neighbours, an invalid local frame) with NaN; such columns get status invalid_result.
// Thread safety: reentrant; parallel over options.threads; deterministic for any thread count.
#pragma once

#include <span>

#include "core/features/descriptor.h"
#include "core/geometry/point_cloud.h"

namespace graspd {

struct BaselineParams {
  double radius_m = 0.03;    // support radius (all three methods)
  int spin_image_width = 8;  // spin image resolution: (width + 1) × (2·width + 1) = 153 bins
  double spin_support_angle_cos = 0.0;  // 0 disables PCL's support-angle filter
};

int shot_length();                                    // 352
int spin_image_length(const BaselineParams& params);  // (w + 1)(2w + 1)
int fpfh_length();                                    // 33

// Each throws std::invalid_argument on a cloud without normals, infinite or non-unit normals, a
// query out of range or a non-positive radius. A query whose point's normal is NaN gets status
// invalid_normal, and points with NaN normals are left out of every neighbourhood (as in DCH).
DescriptorSet compute_shot(const PointCloud& cloud, std::span<const DescriptorQuery> queries,
                           const BaselineParams& params, const ComputeOptions& options = {});
DescriptorSet compute_spin_image(const PointCloud& cloud, std::span<const DescriptorQuery> queries,
                                 const BaselineParams& params, const ComputeOptions& options = {});
DescriptorSet compute_fpfh(const PointCloud& cloud, std::span<const DescriptorQuery> queries,
                           const BaselineParams& params, const ComputeOptions& options = {});

}  // namespace graspd
