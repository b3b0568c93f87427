// object_library.cpp — stock-name lookup, object sets, loading and cleaning, resting poses.
#include "physics/objects/object_library.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>

#include <Eigen/Eigenvalues>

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
// The one .urdf file directly in `folder`, if there is exactly one.
std::optional<fs::path> only_urdf_in(const fs::path& folder) {
  std::optional<fs::path> found;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    if (entry.path().extension() != ".urdf" || !entry.is_regular_file(ec)) continue;
    if (found) return std::nullopt;
    found = entry.path();
  }
  return found;
}

// Why a file's inertia cannot be the body's, if it cannot: no mass within distance r of the
// centre of mass has a principal moment above m·r² (per kg: r²), and PyBullet object sets
// often carry a placeholder (1e-3 kg·m² for a 28 g brick) that would keep the body rocking.
std::optional<std::string> impossible_inertia(const std::optional<MassProperties>& given,
                                              const std::vector<Eigen::Matrix3Xf>& parts) {
  if (!given || parts.empty()) return std::nullopt;
  float reach_m = 0.0f;
  for (const Eigen::Matrix3Xf& part : parts)
    reach_m = std::max(reach_m, (part.colwise() - given->centre_m).colwise().norm().maxCoeff());
  const double largest_per_kg =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(given->inertia_per_kg_m2)
          .eigenvalues()
          .maxCoeff();
  const double bound = static_cast<double>(reach_m) * reach_m;
  if (largest_per_kg <= bound) return std::nullopt;
  std::ostringstream why;
  why << "its inertia (" << largest_per_kg << " m² per kg) is impossible for a body within "
      << reach_m << " m of its centre of mass (at most " << bound << ")";
  return why.str();
}

// Where a name or a path points: a stock name's folder, the path itself, or the path inside
// objects_dir when nothing is there.
fs::path located(const std::string& name_or_path, const std::string& objects_dir) {
  if (const auto it = kStockNames.find(name_or_path); it != kStockNames.end())
    return fs::path(objects_dir) / it->second;
  const fs::path path = name_or_path;
  if (!fs::exists(path) && fs::exists(fs::path(objects_dir) / name_or_path))
    return fs::path(objects_dir) / name_or_path;
  return path;
}

// The file a model folder is read from when it is a PyBullet one (no model.sdf, one URDF);
// otherwise `path` itself.
fs::path model_file(const fs::path& path) {
  if (fs::is_directory(path) && !fs::exists(path / "model.sdf"))
    if (const std::optional<fs::path> urdf = only_urdf_in(path)) return *urdf;
  return path;
}

bool is_model_folder(const fs::path& folder) {
  return fs::exists(folder / "model.sdf") || only_urdf_in(folder).has_value();
}

}  // namespace

std::vector<std::string> expand_object_set(const std::string& name_or_path,
                                           const std::string& objects_dir) {
  if (kStockNames.count(name_or_path)) return {name_or_path};
  const fs::path path = located(name_or_path, objects_dir);
  std::error_code ec;
  if (!fs::is_directory(path, ec) || is_model_folder(path)) return {name_or_path};
  std::vector<std::string> members;
  for (const auto& entry : fs::directory_iterator(path, ec))
    if (entry.is_directory(ec) && is_model_folder(entry.path()))
      members.push_back((fs::path(name_or_path) / entry.path().filename()).string());
  if (members.empty())
    throw std::runtime_error(
        "'" + name_or_path +
        "' is a folder with no model.sdf or .urdf in it or in its sub-folders");
  std::sort(members.begin(), members.end());
  return members;
}

std::string object_name_of(const std::string& name_or_path, const std::string& objects_dir) {
  if (kStockNames.count(name_or_path)) return name_or_path;
  const fs::path path = model_file(located(name_or_path, objects_dir));
  if (path.extension() == ".urdf") return urdf_object_name(path);
  if (fs::is_directory(path) || path.extension() == ".sdf")
    return read_gazebo_model(path.string()).name;
  return path.stem().string();
}

LoadedObject load_object(const std::string& name_or_path, const std::string& objects_dir,
                         const fs::path& confine_to) {
  LoadedObject out;
  fs::path path = located(name_or_path, objects_dir);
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
  path = model_file(path);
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
    out.warnings = std::move(urdf.warnings);
    if (const std::optional<std::string> why =
            impossible_inertia(out.mass_properties, out.convex_parts)) {
      out.warnings.push_back("'" + path.string() + "': " + *why +
                             "; the centre of mass and inertia come from the collision parts");
      out.mass_properties.reset();
    }
    // A camera sees the visual mesh; the simulation uses the convex parts.
    if (urdf.visual) {
      GazeboModel visual;
      visual.collisions.push_back(*urdf.visual);
      out.mesh = clean_mesh(collision_mesh(visual));
    }
  } else {
    CollisionGeometry mesh;
    mesh.name = "mesh";
    mesh.kind = GeometryKind::mesh;
    mesh.mesh_path = path.string();
    out.model.name = out.name = path.stem().string();
    out.model.folder = path.parent_path().string();
    out.model.collisions.push_back(mesh);
  }
  if (out.mesh.vertices.cols() == 0) out.mesh = clean_mesh(collision_mesh(out.model));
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
