// urdf_model.h — reading a one-link URDF object, as PyBullet's object sets (YCB, for example)
// ship them: a visual mesh, a collision mesh already split into convex parts (V-HACD output,
// one OBJ with several objects), mass, inertia and friction.
//
// The link's collisions become the model's collision geometry (model frame = the link frame,
// z up). Like PyBullet, each collision is convex: an OBJ mesh gives one convex part per object
// or group in the file (obj_parts.h), any other mesh one part of all its vertices, a box,
// cylinder or sphere itself; so the object needs no convex decomposition. Friction is the
// link's <contact><lateral_friction value="…"/>, PyBullet's default 0.5 when absent. Mesh file
// names are relative to the URDF's folder; "package://NAME/…" and "file://…" are resolved
// against that folder (then its parent). Poses are URDF <origin xyz rpy>, with
// R = Rz(yaw)·Ry(pitch)·Rx(roll). Throws std::runtime_error naming the file and element on
// malformed or unsupported input (more than one link: graspd's objects are single bodies).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "physics/objects/gazebo_model.h"

namespace graspd {

struct UrdfObject {
  GazeboModel model;  // collisions (mesh paths resolved), mass, inertia, friction
  // The link's visual geometry (what a camera sees), path resolved; absent when the link has
  // none or its mesh file is missing (then `warnings` says so, as PyBullet still loads it).
  std::optional<CollisionGeometry> visual;
  std::vector<std::string> warnings;
  // The file's centre of mass and inertia, as PyBullet applies them; absent when the link
  // gives no mass or an inertia that is not positive definite (then, as for every other
  // object, they come from the convex parts with the mass spread by volume).
  std::optional<MassProperties> mass_properties;
};

// The object's name: the file's stem, or for PyBullet's `<Name>/model.urdf` layout the folder's
// name (YcbBanana), so that records name the object and not the file. (The robot's name
// attribute is often the file name, "model.urdf".)
std::string urdf_object_name(const std::filesystem::path& path);

// Reads the URDF file alone: no mesh is opened, so a caller can check the mesh paths first.
// With `confine_to` (canonical), every mesh must lie inside it (MeshOutsideFolder,
// gazebo_model.h), and none outside is even looked for.
UrdfObject read_urdf(const std::string& path, const std::filesystem::path& confine_to = {});

// The collision shape's convex parts (model frame, metres), read from the collisions' meshes.
std::vector<Eigen::Matrix3Xf> urdf_convex_parts(const UrdfObject& urdf);

}  // namespace graspd
