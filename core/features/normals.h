// normals.h — surface normal estimation (paper Section 5, core/README.md).
//
// Each normal is the eigenvector of the smallest eigenvalue of the covariance of the point's
// neighbourhood (k nearest points, or all points within a radius), i.e. the normal of the
// least-squares plane. Its sign is chosen to face the sensor (when the cloud has a sensor
// origin) or to point away from the cloud's centroid (closed models), per `orientation`.
// A point whose neighbourhood has fewer than 3 points or spans no plane gets a NaN normal, as in
// PCL (descriptors of it are invalid_normal), and is counted in NormalReport::degenerate.
// Deterministic for any thread count.
#pragma once

#include <cstddef>

#include "core/geometry/point_cloud.h"

namespace graspd {

enum class NormalOrientation {
  automatic,      // toward the sensor when cloud.sensor_origin is set, else outward
  toward_sensor,  // requires cloud.sensor_origin
  outward,        // away from the centroid of the whole cloud
};

struct NormalParams {
  int k_neighbours = 10;  // used when radius_m == 0; includes the point itself
  float radius_m = 0.0f;  // > 0 selects a radius neighbourhood instead of k nearest
  NormalOrientation orientation = NormalOrientation::automatic;
};

struct NormalReport {
  std::size_t degenerate = 0;  // points whose neighbourhood could not define a plane (NaN normal)
};

// Fills cloud.normals (replacing any). Throws std::invalid_argument on an empty cloud, k < 3
// with no radius, a negative/non-finite radius, or toward_sensor without a sensor origin.
void estimate_normals(PointCloud& cloud, const NormalParams& params = {}, int threads = 0,
                      NormalReport* report = nullptr);

}  // namespace graspd
