// reference_frame.h — the in-plane reference direction that orients DCH bands (core/README.md).
//
// A frame is (e1, e2) in the tangent plane of a point with unit normal n: e1 is an axis
// projected onto the plane and normalised, e2 = n × e1. The axis comes from
//   global:   a fixed axis of the cloud frame (the published code uses −Y),
//   effector: the gripper's Z axis for this grasp (band 0 along Z_eff; the fingers close along
//             the band at 90°),
//   lrf:      the neighbourhood's direction of largest variance, its sign chosen so that most
//             neighbours lie on its positive side (SHOT-style disambiguation).
// Degenerate cases (axis parallel to n, fewer than 3 neighbours, no dominant direction) are
// returned as a DescriptorStatus, never as NaN. All functions are pure and thread-safe.
#pragma once

#include <Eigen/Core>
#include <span>

#include "core/features/descriptor.h"

namespace graspd {

enum class FrameKind { global, effector, lrf };

struct FrameParams {
  FrameKind kind = FrameKind::global;
  Eigen::Vector3f global_axis{0.0f, -1.0f, 0.0f};  // FrameKind::global
  bool lrf_distance_weighted = false;  // weight neighbours by (radius − distance), as SHOT does
  // FrameKind::lrf: the two largest covariance eigenvalues must differ by at least this
  // fraction of the largest, or the principal direction is not repeatable.
  float lrf_min_anisotropy = 1e-3f;
};

struct TangentFrame {
  Eigen::Vector3f e1;  // reference direction, unit, ⟂ normal
  Eigen::Vector3f e2;  // normal × e1
};

// Projects `axis` onto the plane ⟂ `normal` (both cloud frame, normal unit). Returns
// degenerate_frame when the projection is shorter than 1e-6 × |axis|.
DescriptorStatus tangent_frame(const Eigen::Vector3f& normal, const Eigen::Vector3f& axis,
                               TangentFrame& frame);

// Any right-handed frame in the plane ⟂ `normal`; never degenerate.
TangentFrame arbitrary_tangent_frame(const Eigen::Vector3f& normal);

// The LRF axis from neighbour offsets (q − p, cloud frame, metres; the target itself may be
// among them as a zero offset) within radius_m of the target.
DescriptorStatus lrf_axis(std::span<const float> dx, std::span<const float> dy,
                          std::span<const float> dz, float radius_m, const FrameParams& params,
                          Eigen::Vector3f& axis);

}  // namespace graspd
