// gazebo_model.h — reading a Gazebo model folder (model.sdf) into the description the
// simulation needs: collision geometry with poses, mass, inertia, friction, the static flag.
//
// Frames: everything is in the model frame (z up). SDF poses are "x y z roll pitch yaw" with
// R = Rz(yaw)·Ry(pitch)·Rx(roll). Mesh URIs "model://NAME/…" resolve against the folder that
// holds the model folder; relative paths against the model folder. The first <link> is used
// (the stock models have one). Friction defaults to μ = μ2 = 1 (SDF ≥ 1.4) when absent.
// Throws std::runtime_error naming the file and element on malformed or unsupported input.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "physics/objects/triangle_mesh.h"

namespace graspd {

struct RigidPose {
  Eigen::Matrix3f rotation = Eigen::Matrix3f::Identity();
  Eigen::Vector3f translation = Eigen::Vector3f::Zero();
};

enum class GeometryKind { mesh, box, cylinder, sphere };

struct CollisionGeometry {
  std::string name;
  GeometryKind kind = GeometryKind::box;
  RigidPose pose;         // collision frame in the model frame
  std::string mesh_path;  // GeometryKind::mesh: resolved file path
  Eigen::Vector3f mesh_scale = Eigen::Vector3f::Ones();
  Eigen::Vector3f box_size_m = Eigen::Vector3f::Zero();
  float radius_m = 0.0f;       // cylinder, sphere
  float length_m = 0.0f;       // cylinder (along its local z)
  double mu = 1.0, mu2 = 1.0;  // Coulomb friction, ODE's two directions
};

// A body's mass distribution as its file gives it: the centre of mass and the inertia about it
// per kilogram (model frame), so that it scales with any mass the body is given.
struct MassProperties {
  Eigen::Vector3f centre_m = Eigen::Vector3f::Zero();
  Eigen::Matrix3d inertia_per_kg_m2 = Eigen::Matrix3d::Zero();
};

struct GazeboModel {
  std::string name;
  std::string folder;
  bool is_static = false;
  std::optional<double> mass_kg;                           // absent in the stock hammer
  RigidPose inertial_pose;                                 // centre of mass frame
  Eigen::Matrix3d inertia_kgm2 = Eigen::Matrix3d::Zero();  // about the centre of mass
  std::vector<CollisionGeometry> collisions;
};

// A reader given a folder to keep meshes in (`confine_to`, canonical) throws this for a mesh
// named outside it, in the same words whether or not that file exists, and before looking:
// a file that is not the reader's to open is never probed.
struct MeshOutsideFolder : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The first of `candidates` that is a regular file inside `confine_to` (anywhere when it is
// empty), links resolved as far as each path exists; "" when none inside exists. Throws
// MeshOutsideFolder (naming `file` and `name`) when every candidate lies outside.
std::string first_mesh_candidate(const std::vector<std::filesystem::path>& candidates,
                                 const std::filesystem::path& confine_to, const std::string& file,
                                 const std::string& name);

// `path` is a model folder (its model.sdf is read) or an .sdf file. With `confine_to`, every
// mesh must lie inside that folder (MeshOutsideFolder).
GazeboModel read_gazebo_model(const std::string& path,
                              const std::filesystem::path& confine_to = {});

// Changes applied on top of a model, e.g. to make the stock (static, massless) hammer graspable.
struct ModelOverrides {
  std::optional<bool> is_static;
  std::optional<double> mass_kg;   // inertia is rescaled with the mass when it was given
  std::optional<double> friction;  // sets μ and μ2 of every collision
};
// Throws std::invalid_argument on a non-positive or non-finite mass or a negative friction.
void apply_overrides(GazeboModel& model, const ModelOverrides& overrides);

// All collision geometry of the model as one mesh in the model frame (primitives tessellated).
TriangleMesh collision_mesh(const GazeboModel& model);

// An SDF <pose> "x y z roll pitch yaw" (rpy_rotation, core/geometry/rotations.h).
RigidPose parse_sdf_pose(const std::string& text);  // throws std::runtime_error

}  // namespace graspd
