// gaussian_smoothing.h — position smoothing for noisy sensor clouds (paper Section 5).
//
// Each point is replaced by the Gaussian-weighted mean of its neighbours within radius_m
// (itself included), weight exp(−d²/2σ²). σ is a length in metres: a σ much larger than the
// radius makes this a plain box mean. Normals of the input are dropped (they no longer match
// the moved points); everything else is kept. Deterministic for any thread count.
#pragma once

#include "core/geometry/point_cloud.h"

namespace graspd {

struct SmoothingParams {
  float sigma_m = 0.005f;
  float radius_m = 0.01f;
};

// Throws std::invalid_argument when σ or the radius is not a positive finite number or the
// cloud is empty.
PointCloud gaussian_smooth(const PointCloud& cloud, const SmoothingParams& params, int threads = 0);

}  // namespace graspd
