// resting_capture.cpp — see resting_capture.h.
#include "physics/sensing/resting_capture.h"

#include <Eigen/Geometry>
#include <stdexcept>

#include "core/filters/support_plane.h"
#include "core/geometry/rotations.h"
#include "physics/objects/gazebo_model.h"
#include "physics/objects/object_library.h"

namespace graspd {
namespace {

PointCloud kept_columns(const PointCloud& view, const std::vector<std::uint32_t>& columns) {
  PointCloud kept;
  kept.points.resize(3, static_cast<Eigen::Index>(columns.size()));
  kept.source_index.reserve(columns.size());
  for (std::size_t k = 0; k < columns.size(); ++k) {
    kept.points.col(static_cast<Eigen::Index>(k)) = view.points.col(columns[k]);
    kept.source_index.push_back(view.original_index(columns[k]));
  }
  kept.sensor_origin = view.sensor_origin;
  return kept;
}

}  // namespace

const std::vector<std::string>& capture_crop_names() {
  static const std::vector<std::string> names = {"none", "object", "drop_plane"};
  return names;
}

const char* to_string(CaptureCrop crop) {
  return capture_crop_names()[static_cast<std::size_t>(crop)].c_str();
}

CaptureCrop parse_capture_crop(const std::string& name) {
  const auto& names = capture_crop_names();
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<CaptureCrop>(i);
  throw std::invalid_argument("crop must be none, object or drop_plane, not '" + name + "'");
}

RestingCapture capture_resting_object(const TriangleMesh& object, const TriangleMesh* support,
                                      const RestingPlacement& placement,
                                      const std::optional<Eigen::Vector3f>& camera_position,
                                      const std::optional<Eigen::Vector3f>& look_at,
                                      const DepthCameraParams& params, int threads,
                                      CaptureCrop crop) {
  if (crop == CaptureCrop::drop_plane && !support)
    throw std::invalid_argument(
        "crop drop_plane removes the support's plane, and this view has no support (the "
        "object rests on z = 0 unseen): use crop object");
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
  std::vector<std::uint32_t> mesh_of_point;
  const PointCloud view = DepthCamera(scene).capture(out.camera, params, threads, &mesh_of_point);
  std::vector<std::uint32_t> keep;
  switch (crop) {
    case CaptureCrop::none:
      out.cloud = view;
      return out;
    case CaptureCrop::object: {
      const auto object_mesh = static_cast<std::uint32_t>(scene.size() - 1);
      for (std::size_t i = 0; i < view.size(); ++i)
        if (mesh_of_point[i] == object_mesh) keep.push_back(static_cast<std::uint32_t>(i));
      break;
    }
    case CaptureCrop::drop_plane:
      keep = find_support_plane(view).above;
      break;
  }
  out.cloud = kept_columns(view, keep);
  out.cropped_points = view.size() - keep.size();
  return out;
}

}  // namespace graspd
