// object_library.cpp — stock-name lookup, loading and cleaning, resting poses.
#include "physics/objects/object_library.h"

#include <filesystem>
#include <map>
#include <stdexcept>

#include "physics/objects/mesh_cleaning.h"
#include "physics/objects/mesh_io.h"
#include "physics/objects/triangle_mesh.h"
#include "physics/objects/urdf_model.h"

namespace graspd {
namespace {
namespace fs = std::filesystem;

constexpr float kMinExtent_m = 0.002f, kMaxExtent_m = 20.0f;

const std::map<std::string, std::string> kStockNames{
    {"drill", "cordless_drill"}, {"hammer", "hammer"}, {"can", "coke_can"}, {"table", "table"}};
}  // namespace

LoadedObject load_object(const std::string& name_or_path, const std::string& objects_dir,
                         const fs::path& confine_to) {
  LoadedObject out;
  fs::path path = name_or_path;
  if (const auto it = kStockNames.find(name_or_path); it != kStockNames.end())
    path = fs::path(objects_dir) / it->second;
  else if (!fs::exists(path) && fs::exists(fs::path(objects_dir) / name_or_path))
    path = fs::path(objects_dir) / name_or_path;
  if (!fs::exists(path)) {
    if (kStockNames.count(name_or_path))
      throw std::runtime_error(
          "stock object '" + name_or_path + "' is not in the objects folder '" + objects_dir +
          "' (no " + path.filename().string() + " there" +
          (fs::is_directory(objects_dir) ? "" : "; the folder does not exist") + ")");
    std::string known;
    for (const auto& [name, folder] : kStockNames) known += (known.empty() ? "" : ", ") + name;
    throw std::runtime_error("unknown object '" + name_or_path +
                             "': not a file or folder, and not one of " + known);
  }
  const std::string ext = path.extension().string();
  if (fs::is_directory(path) || ext == ".sdf") {
    out.model = read_gazebo_model(path.string(), confine_to);
    out.name = out.model.name;
  } else if (ext == ".urdf") {
    UrdfObject urdf = read_urdf(path.string(), confine_to);
    out.convex_parts = urdf_convex_parts(urdf);
    out.model = std::move(urdf.model);
    out.mass_properties = urdf.mass_properties;
    out.name = out.model.name;
  } else {
    CollisionGeometry mesh;
    mesh.name = "mesh";
    mesh.kind = GeometryKind::mesh;
    mesh.mesh_path = path.string();
    out.model.name = out.name = path.stem().string();
    out.model.folder = path.parent_path().string();
    out.model.collisions.push_back(mesh);
  }
  out.mesh = clean_mesh(collision_mesh(out.model));
  check_graspable_size(out.mesh, name_or_path);
  return out;
}

void check_graspable_size(const TriangleMesh& mesh, const std::string& what) {
  // Graspable objects are millimetres to metres across; anything else is a unit mistake.
  const AxisAlignedBox bounds = measure(mesh).bounds;
  const float across = bounds.size().norm();
  if (!(across >= kMinExtent_m && across <= kMaxExtent_m))
    throw std::runtime_error("object '" + what + "' is " + std::to_string(across) +
                             " m across: an absurd scale (check the file's units)");
  if (bounds.size().minCoeff() <= 0.0f)
    throw std::runtime_error("object '" + what + "' is flat: it has no volume");
}

RigidPose resting_pose(const TriangleMesh& mesh, const Eigen::Matrix3f& rotation, float x_m,
                       float y_m, float support_z_m, float clearance_m) {
  const float lowest = (rotation * mesh.vertices).row(2).minCoeff();
  RigidPose pose;
  pose.rotation = rotation;
  pose.translation = Eigen::Vector3f(x_m, y_m, support_z_m + clearance_m - lowest);
  return pose;
}

}  // namespace graspd
