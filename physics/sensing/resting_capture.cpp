// resting_capture.cpp — see resting_capture.h.
#include "physics/sensing/resting_capture.h"

#include <Eigen/Geometry>

#include "core/geometry/rotations.h"
#include "physics/objects/gazebo_model.h"
#include "physics/objects/object_library.h"

namespace graspd {

RestingCapture capture_resting_object(const TriangleMesh& object, const TriangleMesh* support,
                                      const RestingPlacement& placement,
                                      const std::optional<Eigen::Vector3f>& camera_position,
                                      const std::optional<Eigen::Vector3f>& look_at,
                                      const DepthCameraParams& params, int threads) {
  std::vector<PlacedMesh> scene;
  float support_z = 0.0f;
  if (support) {
    support_z = support->vertices.row(2).maxCoeff();
    scene.push_back({*support, {}});
  }
  const Eigen::Matrix3f rotation =
      rpy_rotation(placement.roll_rad, placement.pitch_rad, placement.yaw_rad);
  RestingCapture out;
  out.object_pose = resting_pose(object, rotation, placement.x_m, placement.y_m, support_z,
                                 placement.clearance_m);
  scene.push_back({object, out.object_pose});
  const Eigen::Vector3f centre =
      transformed(object, out.object_pose.rotation, out.object_pose.translation)
          .vertices.rowwise()
          .mean();
  out.camera.look_at = look_at.value_or(centre);
  out.camera.position = camera_position.value_or(Eigen::Vector3f(centre + kDefaultCameraOffset));
  out.cloud = DepthCamera(scene).capture(out.camera, params, threads);
  return out;
}

}  // namespace graspd
