// object_library.h — finding objects by name or path: the stock models shipped in data/objects
// ("drill", "hammer", "can", "table", or their folder names) or any model folder / mesh file.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "physics/objects/gazebo_model.h"
#include "physics/objects/triangle_mesh.h"

namespace graspd {

struct LoadedObject {
  std::string name;
  GazeboModel model;  // for a bare mesh file: one mesh collision, dynamic, no mass given
  TriangleMesh mesh;  // the cleaned collision mesh in the model frame
  // The collision shape's convex pieces when the file supplies them (a URDF: urdf_model.h),
  // model frame; empty when the mesh is to be decomposed.
  std::vector<Eigen::Matrix3Xf> convex_parts;
  std::optional<MassProperties> mass_properties;  // the file's (a URDF's), else from the shape
  std::vector<std::string> warnings;              // what was loaded differently than the file says
};

// `name_or_path`: a stock name (resolved under objects_dir), a model folder (its model.sdf, or
// its one .urdf), an .sdf file, a one-link .urdf file, or a mesh file (.dae, .stl, .obj, .ply).
// A URDF's surface (`mesh`) is its visual mesh, or its collision parts when that is missing
// (with a warning). Throws std::runtime_error with the
// known names when nothing matches, for an absurd scale (under 2 mm or over 20 m across: a unit
// mistake) or a flat object, and the loaders' errors otherwise. With `confine_to`, a model's
// meshes must lie inside that folder (MeshOutsideFolder, gazebo_model.h).
LoadedObject load_object(const std::string& name_or_path, const std::string& objects_dir,
                         const std::filesystem::path& confine_to = {});

// An object set as the objects it holds: a folder of model folders (PyBullet's layout: one
// sub-folder per object, each with its URDF; or Gazebo model folders) gives each sub-folder,
// sorted, as name_or_path/<sub-folder>; anything else (a stock name, a model folder, a file) is
// itself. Throws std::runtime_error for a folder with no model in it.
std::vector<std::string> expand_object_set(const std::string& name_or_path,
                                           const std::string& objects_dir);

// The name an object goes by, without loading its meshes: a stock name itself, a URDF's
// urdf_object_name, a Gazebo model's name, a mesh file's stem. Throws what reading an SDF
// throws.
std::string object_name_of(const std::string& name_or_path, const std::string& objects_dir);

// Throws std::runtime_error when `mesh` (metres) is under 2 mm or over 20 m across, a unit
// mistake, or flat; `what` names the object in the message. load_object applies it.
void check_graspable_size(const TriangleMesh& mesh, const std::string& what);

// The same object resting on a plane at height `support_z_m`: rotated by `rotation`, moved by
// (x, y), lowest point lifted `clearance_m` above the plane.
RigidPose resting_pose(const TriangleMesh& mesh, const Eigen::Matrix3f& rotation, float x_m,
                       float y_m, float support_z_m, float clearance_m = 0.0f);

}  // namespace graspd
