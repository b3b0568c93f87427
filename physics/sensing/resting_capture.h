// resting_capture.h — sensing one object resting on a support, the scene `graspd capture` and
// the server's cloud.capture share: the object placed by resting_pose on the support's top
// (the highest vertex of the support mesh, or z = 0 without one), the camera by default
// kDefaultCameraOffset from the object's centre, looking at it.
//
// A capture can keep the whole view, or crop it: to the points whose rays hit the object (the
// simulation knows them exactly), or without the support's plane as a robot would remove it from
// a real frame (seeded RANSAC, core/filters/support_plane.h, the filter grasp.plan's
// object_only uses). The kept points keep their pixel's source index.
//
// Units: metres and radians (SDF roll-pitch-yaw). Pure; thread-safe.
#pragma once

#include <optional>
#include <string>
#include <vector>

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

enum class CaptureCrop {
  none,        // everything the camera sees: the object, the support, the table's legs
  object,      // only the points on the object
  drop_plane,  // the view without the dominant plane and what lies under it (RANSAC)
};
// "none", "object", "drop_plane"; parse_capture_crop throws std::invalid_argument otherwise.
const char* to_string(CaptureCrop crop);
CaptureCrop parse_capture_crop(const std::string& name);
const std::vector<std::string>& capture_crop_names();

struct RestingCapture {
  PointCloud cloud;
  RigidPose object_pose;  // model frame → world
  CameraPose camera;
  std::size_t cropped_points = 0;  // points of the view the crop removed
};

// `support` may be null (the plane z = 0, not sensed). Throws std::invalid_argument on bad
// camera parameters, a degenerate camera pose (see DepthCamera::capture), or drop_plane
// without a support.
RestingCapture capture_resting_object(const TriangleMesh& object, const TriangleMesh* support,
                                      const RestingPlacement& placement,
                                      const std::optional<Eigen::Vector3f>& camera_position,
                                      const std::optional<Eigen::Vector3f>& look_at,
                                      const DepthCameraParams& params, int threads = 0,
                                      CaptureCrop crop = CaptureCrop::none);

}  // namespace graspd
