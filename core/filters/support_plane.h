// support_plane.h — finding the table a sensed object rests on, so that grasps are planned on
// the object alone: the dominant plane of the cloud by RANSAC, and the points that stand clear
// of it on the sensor's side (what the camera sees of the objects on the table).
//
// RANSAC draws `iterations` seeded triples of finite points (a 64-bit Mersenne Twister read
// raw, so that the same cloud and seed give the same plane on any machine), counts the points
// within inlier_distance_m of each triple's plane, and refines the best by least squares over
// its inliers. Kept: finite points more than clearance_m from the plane, on the side of
// cloud.sensor_origin (the frame's origin when it has none, as a camera-frame cloud). Units:
// metres. Pure; single-threaded (a few milliseconds on a frame).
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/geometry/point_cloud.h"

namespace graspd {

struct SupportPlaneParams {
  float inlier_distance_m = 0.005f;  // a point this close to a plane supports it
  float clearance_m = 0.01f;         // kept points stand at least this far above the plane
  int iterations = 200;
  std::uint64_t seed = 1;
  // A plane with fewer inliers than this fraction of the finite points is no support.
  float min_inlier_fraction = 0.1f;
};

struct SupportPlane {
  bool found = false;
  Eigen::Vector3f normal = Eigen::Vector3f::UnitZ();  // unit, toward the sensor
  float offset_m = 0.0f;                              // plane: normal · x = offset_m
  std::size_t inliers = 0;
  std::vector<std::uint32_t> above;  // cloud columns clear of it, increasing; all finite ones
                                     // when no plane was found
};

// Throws std::invalid_argument for non-positive distances, iterations < 1 or a fraction
// outside [0, 1].
SupportPlane find_support_plane(const PointCloud& cloud, const SupportPlaneParams& params = {});

}  // namespace graspd
