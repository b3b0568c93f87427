// resting_capture.h — sensing one object resting on a support, the scene `graspd capture` and
// the server's cloud.capture share: the object placed by resting_pose on the support's top
// (the highest vertex of the support mesh, or z = 0 without one), the camera by default
// kDefaultCameraOffset from the object's centre, looking at it.
//
// Units: metres and radians (SDF roll-pitch-yaw). Pure; thread-safe.
#pragma once

#include <optional>

#include "core/geometry/point_cloud.h"
#include "physics/objects/triangle_mesh.h"
#include "physics/sensing/depth_camera.h"

namespace graspd {

// Where the camera sits relative to the object's centre unless told: behind and above, as a
// PR2's head sees a table (also the sweeps' default, SweepConfig::camera_offset).
inline const Eigen::Vector3f kDefaultCameraOffset{-0.8f, 0.0f, 0.5f};

struct RestingPlacement {
  float x_m = 0.0f, y_m = 0.0f;  // on the support
  float clearance_m = 0.0f;      // of the lowest point above the support's top
  float roll_rad = 0.0f, pitch_rad = 0.0f, yaw_rad = 0.0f;
};

struct RestingCapture {
  PointCloud cloud;
  RigidPose object_pose;  // model frame → world
  CameraPose camera;
};

// `support` may be null (the plane z = 0, not sensed). Throws std::invalid_argument on bad
// camera parameters or a degenerate camera pose (see DepthCamera::capture).
RestingCapture capture_resting_object(const TriangleMesh& object, const TriangleMesh* support,
                                      const RestingPlacement& placement,
                                      const std::optional<Eigen::Vector3f>& camera_position,
                                      const std::optional<Eigen::Vector3f>& look_at,
                                      const DepthCameraParams& params, int threads = 0);

}  // namespace graspd
