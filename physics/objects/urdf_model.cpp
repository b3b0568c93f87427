// urdf_model.cpp — URDF parsing (tinyxml2) and the convex parts of its collisions.
#include "physics/objects/urdf_model.h"

#include <tinyxml2.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "core/geometry/rotations.h"
#include "physics/objects/mesh_io.h"
#include "physics/objects/obj_parts.h"
#include "physics/objects/primitives.h"

namespace graspd {
namespace {

namespace fs = std::filesystem;
using tinyxml2::XMLElement;

constexpr double kPyBulletFriction = 0.5;  // PyBullet's lateral friction when none is given

[[noreturn]] void fail(const std::string& file, const std::string& what) {
  throw std::runtime_error("URDF '" + file + "': " + what);
}

// `count` numbers from an attribute ("0 0 0.1"); `fallback` when it is absent.
std::vector<double> attribute_numbers(const XMLElement* e, const char* name, std::size_t count,
                                      std::vector<double> fallback, const std::string& file) {
  const char* text = e ? e->Attribute(name) : nullptr;
  if (!text) {
    if (fallback.empty())
      fail(file, std::string("<") + (e ? e->Name() : "?") + "> needs " + name + "=\"…\"");
    return fallback;
  }
  std::istringstream in(text);
  std::vector<double> values;
  for (double v; in >> v;) values.push_back(v);
  if (values.size() != count || !in.eof())
    fail(file, std::string(e->Name()) + " " + name + " needs " + std::to_string(count) +
                   " numbers, got '" + text + "'");
  for (const double v : values)
    if (!std::isfinite(v)) fail(file, std::string(e->Name()) + " " + name + " is not finite");
  return values;
}

RigidPose origin_of(const XMLElement* parent, const std::string& file) {
  const XMLElement* origin = parent->FirstChildElement("origin");
  RigidPose pose;
  if (!origin) return pose;
  const auto xyz = attribute_numbers(origin, "xyz", 3, {0, 0, 0}, file);
  const auto rpy = attribute_numbers(origin, "rpy", 3, {0, 0, 0}, file);
  pose.rotation = rpy_rotation(rpy[0], rpy[1], rpy[2]);
  pose.translation = Eigen::Vector3d(xyz[0], xyz[1], xyz[2]).cast<float>();
  return pose;
}

// A mesh file name as a URDF gives it: relative to the URDF's folder, or "package://NAME/…"
// (NAME/… beside the URDF, or …/ inside it) or "file://…".
// Empty when no candidate exists (a mesh outside `confine` is still refused).
std::string find_filename(const std::string& name, const fs::path& folder, const fs::path& confine,
                          const std::string& file, std::vector<fs::path>& candidates) {
  const std::string package = "package://", scheme_file = "file://";
  if (name.rfind(package, 0) == 0) {
    const std::string rest = name.substr(package.size());
    candidates = {folder.parent_path() / rest, folder / rest};
    if (const auto slash = rest.find('/'); slash != std::string::npos)
      candidates.push_back(folder / rest.substr(slash + 1));
  } else {
    const fs::path plain = name.rfind(scheme_file, 0) == 0 ? name.substr(scheme_file.size()) : name;
    candidates = {plain.is_absolute() ? plain : folder / plain};
  }
  return first_mesh_candidate(candidates, confine, file, name);
}

std::string resolve_filename(const std::string& name, const fs::path& folder,
                             const fs::path& confine, const std::string& file) {
  std::vector<fs::path> candidates;
  const std::string found = find_filename(name, folder, confine, file, candidates);
  if (found.empty())
    fail(file, "mesh '" + name + "' not found (looked for " + candidates.front().string() + ")");
  return found;
}

// A missing mesh is an error, or with `missing` set, a geometry without a mesh path and the
// name it gave in *missing.
CollisionGeometry read_geometry(const XMLElement* holder, const fs::path& folder,
                                const fs::path& confine, const std::string& file,
                                std::string* missing = nullptr) {
  const XMLElement* geometry = holder->FirstChildElement("geometry");
  if (!geometry) fail(file, std::string("<") + holder->Name() + "> has no <geometry>");
  CollisionGeometry g;
  g.pose = origin_of(holder, file);
  if (const XMLElement* mesh = geometry->FirstChildElement("mesh")) {
    g.kind = GeometryKind::mesh;
    if (!mesh->Attribute("filename")) fail(file, "<mesh> needs filename=\"…\"");
    const std::string name = mesh->Attribute("filename");
    std::vector<fs::path> candidates;
    g.mesh_path = missing ? find_filename(name, folder, confine, file, candidates)
                          : resolve_filename(name, folder, confine, file);
    if (g.mesh_path.empty()) *missing = name;
    const auto scale = attribute_numbers(mesh, "scale", 3, {1, 1, 1}, file);
    g.mesh_scale = Eigen::Vector3d(scale[0], scale[1], scale[2]).cast<float>();
  } else if (const XMLElement* box = geometry->FirstChildElement("box")) {
    g.kind = GeometryKind::box;
    const auto size = attribute_numbers(box, "size", 3, {}, file);
    g.box_size_m = Eigen::Vector3d(size[0], size[1], size[2]).cast<float>();
  } else if (const XMLElement* cylinder = geometry->FirstChildElement("cylinder")) {
    g.kind = GeometryKind::cylinder;
    g.radius_m = static_cast<float>(attribute_numbers(cylinder, "radius", 1, {}, file)[0]);
    g.length_m = static_cast<float>(attribute_numbers(cylinder, "length", 1, {}, file)[0]);
  } else if (const XMLElement* sphere = geometry->FirstChildElement("sphere")) {
    g.kind = GeometryKind::sphere;
    g.radius_m = static_cast<float>(attribute_numbers(sphere, "radius", 1, {}, file)[0]);
  } else {
    fail(file, "<geometry> needs a <mesh>, <box>, <cylinder> or <sphere>");
  }
  return g;
}

// The convex parts of one collision, in the model frame.
std::vector<Eigen::Matrix3Xf> parts_of(const CollisionGeometry& g) {
  std::vector<Eigen::Matrix3Xf> local;
  std::string extension =
      g.kind == GeometryKind::mesh ? fs::path(g.mesh_path).extension().string() : "";
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (extension == ".obj") {
    local = read_obj_parts(g.mesh_path, g.mesh_scale);
  } else {
    GazeboModel single;
    single.collisions = {g};
    single.collisions[0].pose = {};
    local.push_back(collision_mesh(single).vertices);
  }
  for (Eigen::Matrix3Xf& part : local)
    part = (g.pose.rotation * part).colwise() + g.pose.translation;
  return local;
}

}  // namespace

std::string urdf_object_name(const fs::path& path) {
  const std::string stem = path.stem().string();
  if (stem != "model") return stem;
  const std::string folder = fs::absolute(path).parent_path().filename().string();
  return folder.empty() ? stem : folder;
}

std::vector<Eigen::Matrix3Xf> urdf_convex_parts(const UrdfObject& urdf) {
  std::vector<Eigen::Matrix3Xf> parts;
  for (const CollisionGeometry& g : urdf.model.collisions)
    for (Eigen::Matrix3Xf& part : parts_of(g)) parts.push_back(std::move(part));
  return parts;
}

UrdfObject read_urdf(const std::string& path, const fs::path& confine_to) {
  const std::string file = path;
  if (!fs::is_regular_file(path)) throw std::runtime_error("URDF '" + file + "': no such file");
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(file.c_str()) != tinyxml2::XML_SUCCESS)
    fail(file, std::string("not valid XML: ") + doc.ErrorStr());
  const XMLElement* robot = doc.FirstChildElement("robot");
  if (!robot) fail(file, "no <robot> element");
  const XMLElement* link = robot->FirstChildElement("link");
  if (!link) fail(file, "the robot has no <link>");
  if (link->NextSiblingElement("link") || robot->FirstChildElement("joint"))
    fail(file, "graspd takes single-body objects: this URDF has more than one link");
  const fs::path folder = fs::path(path).parent_path();
  UrdfObject out;
  GazeboModel& model = out.model;
  model.folder = folder.string();
  model.name = urdf_object_name(path);
  if (const XMLElement* inertial = link->FirstChildElement("inertial")) {
    if (const XMLElement* mass = inertial->FirstChildElement("mass"))
      model.mass_kg = attribute_numbers(mass, "value", 1, {}, file)[0];
    model.inertial_pose = origin_of(inertial, file);
    if (const XMLElement* inertia = inertial->FirstChildElement("inertia")) {
      auto value = [&](const char* name) {
        return attribute_numbers(inertia, name, 1, {0.0}, file)[0];
      };
      auto& I = model.inertia_kgm2;
      I(0, 0) = value("ixx"), I(1, 1) = value("iyy"), I(2, 2) = value("izz");
      I(0, 1) = I(1, 0) = value("ixy");
      I(0, 2) = I(2, 0) = value("ixz");
      I(1, 2) = I(2, 1) = value("iyz");
    }
  }
  // PyBullet treats a mass of 0 as a fixed base; a graspable object needs a positive one.
  if (model.mass_kg && !(*model.mass_kg > 0.0))
    fail(file, "the link's <mass value> must be positive for a graspable object");
  double friction = kPyBulletFriction;
  if (const XMLElement* contact = link->FirstChildElement("contact"))
    if (const XMLElement* lateral = contact->FirstChildElement("lateral_friction")) {
      friction = attribute_numbers(lateral, "value", 1, {}, file)[0];
      if (friction < 0.0) fail(file, "lateral_friction must not be negative");
    }
  for (const XMLElement* c = link->FirstChildElement("collision"); c;
       c = c->NextSiblingElement("collision")) {
    CollisionGeometry g = read_geometry(c, folder, confine_to, file);
    g.name = c->Attribute("name") ? c->Attribute("name") : "collision";
    g.mu = g.mu2 = friction;
    model.collisions.push_back(std::move(g));
  }
  if (model.collisions.empty()) fail(file, "the link has no <collision>");
  if (const XMLElement* visual = link->FirstChildElement("visual")) {
    std::string missing;
    CollisionGeometry g = read_geometry(visual, folder, confine_to, file, &missing);
    if (missing.empty())
      out.visual = std::move(g);
    else
      out.warnings.push_back("'" + file + "': its visual mesh '" + missing +
                             "' is missing; the object is sensed through its collision parts");
  }
  if (model.mass_kg) {
    const Eigen::Matrix3d axes = model.inertial_pose.rotation.cast<double>();
    const Eigen::Matrix3d inertia = axes * model.inertia_kgm2 * axes.transpose();
    if (Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(inertia).eigenvalues().minCoeff() > 0.0)
      out.mass_properties =
          MassProperties{model.inertial_pose.translation, inertia / *model.mass_kg};
  }
  return out;
}

}  // namespace graspd
