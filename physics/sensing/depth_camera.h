// depth_camera.h — a synthetic depth camera (Kinect-like pinhole) that ray-casts a
// static scene of triangle meshes and returns the partial, single-view cloud descriptors are
// computed on.
//
// Frames: scene meshes are placed in the world frame by their poses; the returned cloud is in
// the world frame, with sensor_origin = the camera position, so core's normal estimation
// orients normals toward the sensor. Depth is measured along the optical axis, as a Kinect
// does. Pixel (u, v) has source_index v·width + u, so the organised layout survives the
// dropping of misses. Units: metres, degrees where named.
//
// The noise model (off by default): axial Gaussian noise σ(z) = a + b·(z − 0.4 m)² (the
// Kinect fit of Nguyen, Izadi & Lovell 2012), depth quantisation proportional to z², and
// dropouts where the ray meets the surface at more than a grazing angle. Noise is a pure
// function of (seed, pixel), so captures are bit-identical for any thread count.
//
// Thread safety: a DepthCamera is immutable after construction; capture() may run from
// several threads at once, and parallelises internally (Bullet ray tests on private state).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "core/geometry/point_cloud.h"
#include "physics/objects/gazebo_model.h"
#include "physics/objects/triangle_mesh.h"

namespace graspd {

struct PlacedMesh {
  TriangleMesh mesh;  // in its own (model) frame
  RigidPose pose;     // model frame → world frame
};

struct CameraPose {
  Eigen::Vector3f position = Eigen::Vector3f(-0.8f, 0.0f, 1.6f);
  Eigen::Vector3f look_at = Eigen::Vector3f(0.0f, 0.0f, 1.1f);
  Eigen::Vector3f up = Eigen::Vector3f::UnitZ();  // world direction that appears up in the image
};

struct DepthNoise {
  bool enabled = false;
  double axial_sigma_a_m = 0.0012;       // σ at 0.4 m
  double axial_sigma_b_per_m = 0.0019;   // growth with (z − 0.4)²
  double quantisation_at_1m_m = 0.0025;  // depth step at 1 m; scales with z²; 0 disables
  double grazing_dropout_deg = 80.0;     // rays this far from the surface normal return nothing
  std::uint64_t seed = 1;
};

struct DepthCameraParams {
  int width = 640;
  int height = 480;
  double horizontal_fov_deg = 58.0;
  double vertical_fov_deg = 45.0;
  double min_range_m = 0.4;  // depth (optical axis) limits, as a Kinect's
  double max_range_m = 4.0;
  DepthNoise noise;
};

// Throws std::invalid_argument naming the bad field.
void validate(const DepthCameraParams& params);

class DepthCamera {
 public:
  // Builds one bounding-volume hierarchy per mesh. Throws std::invalid_argument on an empty
  // scene or a mesh without triangles.
  explicit DepthCamera(const std::vector<PlacedMesh>& scene);
  ~DepthCamera();
  DepthCamera(const DepthCamera&) = delete;
  DepthCamera& operator=(const DepthCamera&) = delete;

  // Throws std::invalid_argument on bad parameters or a degenerate pose (look_at at the
  // position, up parallel to the view direction). With `mesh_of_point`, it receives for each
  // point of the cloud the index (into the constructor's scene) of the mesh its ray hit.
  [[nodiscard]] PointCloud capture(const CameraPose& pose, const DepthCameraParams& params = {},
                                   int threads = 0,
                                   std::vector<std::uint32_t>* mesh_of_point = nullptr) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace graspd
