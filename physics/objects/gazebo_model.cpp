// gazebo_model.cpp — model.sdf parsing (tinyxml2), overrides, and the merged collision mesh.
#include "physics/objects/gazebo_model.h"

#include <tinyxml2.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "core/geometry/rotations.h"
#include "physics/objects/mesh_io.h"
#include "physics/objects/primitives.h"

namespace graspd {
namespace {

namespace fs = std::filesystem;
using tinyxml2::XMLElement;

[[noreturn]] void fail(const std::string& file, const std::string& what) {
  throw std::runtime_error("Gazebo model '" + file + "': " + what);
}

std::vector<double> numbers(const char* text, std::size_t expected, const std::string& file,
                            const std::string& what) {
  std::istringstream in(text ? text : "");
  std::vector<double> values;
  for (double v; in >> v;) values.push_back(v);
  if (values.size() != expected || !in.eof())
    fail(file, what + " needs " + std::to_string(expected) + " numbers, got '" +
                   (text ? text : "") + "'");
  for (const double v : values)
    if (!std::isfinite(v)) fail(file, what + " has a non-finite number");
  return values;
}

double child_number(const XMLElement* parent, const char* name, double fallback,
                    const std::string& file) {
  const XMLElement* e = parent ? parent->FirstChildElement(name) : nullptr;
  if (!e) return fallback;
  return numbers(e->GetText(), 1, file, std::string("<") + name + ">")[0];
}

RigidPose pose_of(const XMLElement* parent, const std::string& file) {
  const XMLElement* e = parent->FirstChildElement("pose");
  if (!e) return {};
  try {
    return parse_sdf_pose(e->GetText() ? e->GetText() : "");
  } catch (const std::runtime_error& error) {
    fail(file, error.what());
  }
}

std::string resolve_uri(const std::string& uri, const fs::path& folder, const fs::path& confine,
                        const std::string& file) {
  const std::string model_prefix = "model://", file_prefix = "file://";
  fs::path path;
  if (uri.rfind(model_prefix, 0) == 0)
    path = folder.parent_path() / uri.substr(model_prefix.size());
  else if (uri.rfind(file_prefix, 0) == 0)
    path = uri.substr(file_prefix.size());
  else if (fs::path(uri).is_absolute())
    path = uri;
  else
    path = folder / uri;
  const std::string found = first_mesh_candidate({path}, confine, file, uri);
  if (found.empty()) fail(file, "mesh '" + uri + "' not found at " + path.string());
  return found;
}

CollisionGeometry read_collision(const XMLElement* collision, const fs::path& folder,
                                 const fs::path& confine, const std::string& file) {
  CollisionGeometry g;
  g.name = collision->Attribute("name") ? collision->Attribute("name") : "";
  g.pose = pose_of(collision, file);
  const XMLElement* geometry = collision->FirstChildElement("geometry");
  if (!geometry) fail(file, "collision '" + g.name + "' has no <geometry>");
  if (const XMLElement* mesh = geometry->FirstChildElement("mesh")) {
    g.kind = GeometryKind::mesh;
    const XMLElement* uri = mesh->FirstChildElement("uri");
    if (!uri || !uri->GetText()) fail(file, "collision '" + g.name + "' mesh has no <uri>");
    g.mesh_path = resolve_uri(uri->GetText(), folder, confine, file);
    if (const XMLElement* scale = mesh->FirstChildElement("scale")) {
      const auto s = numbers(scale->GetText(), 3, file, "<scale>");
      g.mesh_scale = Eigen::Vector3d(s[0], s[1], s[2]).cast<float>();
    }
  } else if (const XMLElement* box = geometry->FirstChildElement("box")) {
    g.kind = GeometryKind::box;
    const XMLElement* size = box->FirstChildElement("size");
    if (!size) fail(file, "box '" + g.name + "' has no <size>");
    const auto s = numbers(size->GetText(), 3, file, "<size>");
    g.box_size_m = Eigen::Vector3d(s[0], s[1], s[2]).cast<float>();
  } else if (const XMLElement* cylinder = geometry->FirstChildElement("cylinder")) {
    g.kind = GeometryKind::cylinder;
    g.radius_m = static_cast<float>(child_number(cylinder, "radius", 0.0, file));
    g.length_m = static_cast<float>(child_number(cylinder, "length", 0.0, file));
  } else if (const XMLElement* sphere = geometry->FirstChildElement("sphere")) {
    g.kind = GeometryKind::sphere;
    g.radius_m = static_cast<float>(child_number(sphere, "radius", 0.0, file));
  } else {
    fail(file, "collision '" + g.name + "' has an unsupported geometry");
  }
  const XMLElement* surface = collision->FirstChildElement("surface");
  const XMLElement* friction = surface ? surface->FirstChildElement("friction") : nullptr;
  const XMLElement* ode = friction ? friction->FirstChildElement("ode") : nullptr;
  g.mu = child_number(ode, "mu", 1.0, file);
  g.mu2 = child_number(ode, "mu2", g.mu, file);
  return g;
}

}  // namespace

RigidPose parse_sdf_pose(const std::string& text) {
  std::istringstream in(text);
  double v[6];
  for (double& x : v)
    if (!(in >> x) || !std::isfinite(x))
      throw std::runtime_error("<pose> needs 6 finite numbers, got '" + text + "'");
  RigidPose pose;
  pose.translation = Eigen::Vector3d(v[0], v[1], v[2]).cast<float>();
  pose.rotation = rpy_rotation(v[3], v[4], v[5]);
  return pose;
}

std::string first_mesh_candidate(const std::vector<fs::path>& candidates,
                                 const fs::path& confine_to, const std::string& file,
                                 const std::string& name) {
  bool outside = false;
  for (const fs::path& candidate : candidates) {
    if (!confine_to.empty()) {
      std::error_code ec;
      const fs::path resolved = fs::weakly_canonical(fs::absolute(candidate), ec);
      const auto [end, _] =
          std::mismatch(confine_to.begin(), confine_to.end(), resolved.begin(), resolved.end());
      if (ec || end != confine_to.end()) {
        outside = true;
        continue;
      }
    }
    std::error_code ec;
    if (fs::is_regular_file(candidate, ec)) return candidate.string();
  }
  if (outside)
    throw MeshOutsideFolder("'" + file + "' names a mesh outside the folder it may use: '" + name +
                            "'");
  return "";
}

GazeboModel read_gazebo_model(const std::string& path, const fs::path& confine_to) {
  fs::path sdf = path;
  if (fs::is_directory(sdf)) sdf /= "model.sdf";
  const std::string file = sdf.string();
  if (!fs::is_regular_file(sdf))
    throw std::runtime_error("Gazebo model '" + file + "': no such file");
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(file.c_str()) != tinyxml2::XML_SUCCESS)
    fail(file, std::string("not valid XML: ") + doc.ErrorStr());
  const XMLElement* root = doc.FirstChildElement("sdf");
  const XMLElement* model = root ? root->FirstChildElement("model") : nullptr;
  if (!model) fail(file, "no <sdf><model> element");
  GazeboModel out;
  out.folder = sdf.parent_path().string();
  out.name =
      model->Attribute("name") ? model->Attribute("name") : sdf.parent_path().filename().string();
  if (const XMLElement* s = model->FirstChildElement("static"))
    out.is_static =
        s->GetText() && (std::string(s->GetText()) == "true" || std::string(s->GetText()) == "1");
  const XMLElement* link = model->FirstChildElement("link");
  if (!link) fail(file, "the model has no <link>");
  const RigidPose link_pose = pose_of(link, file);
  if (const XMLElement* inertial = link->FirstChildElement("inertial")) {
    if (inertial->FirstChildElement("mass"))
      out.mass_kg = child_number(inertial, "mass", 0.0, file);
    const RigidPose p = pose_of(inertial, file);
    out.inertial_pose = {link_pose.rotation * p.rotation,
                         link_pose.rotation * p.translation + link_pose.translation};
    if (const XMLElement* inertia = inertial->FirstChildElement("inertia")) {
      auto& I = out.inertia_kgm2;
      I(0, 0) = child_number(inertia, "ixx", 0.0, file);
      I(1, 1) = child_number(inertia, "iyy", 0.0, file);
      I(2, 2) = child_number(inertia, "izz", 0.0, file);
      I(0, 1) = I(1, 0) = child_number(inertia, "ixy", 0.0, file);
      I(0, 2) = I(2, 0) = child_number(inertia, "ixz", 0.0, file);
      I(1, 2) = I(2, 1) = child_number(inertia, "iyz", 0.0, file);
    }
  }
  for (const XMLElement* c = link->FirstChildElement("collision"); c;
       c = c->NextSiblingElement("collision")) {
    CollisionGeometry g = read_collision(c, sdf.parent_path(), confine_to, file);
    g.pose = {link_pose.rotation * g.pose.rotation,
              link_pose.rotation * g.pose.translation + link_pose.translation};
    out.collisions.push_back(std::move(g));
  }
  if (out.collisions.empty()) fail(file, "the link has no <collision>");
  if (out.mass_kg && !(*out.mass_kg > 0.0) && !out.is_static)
    fail(file, "a dynamic model needs a positive <mass>");
  return out;
}

void apply_overrides(GazeboModel& model, const ModelOverrides& overrides) {
  if (overrides.mass_kg && (!(*overrides.mass_kg > 0.0) || !std::isfinite(*overrides.mass_kg)))
    throw std::invalid_argument("model override: the mass must be a positive number of kg");
  if (overrides.friction && (!(*overrides.friction >= 0.0) || !std::isfinite(*overrides.friction)))
    throw std::invalid_argument("model override: friction must be a non-negative number");
  if (overrides.is_static) model.is_static = *overrides.is_static;
  if (overrides.mass_kg) {
    if (model.mass_kg && *model.mass_kg > 0.0)
      model.inertia_kgm2 *= *overrides.mass_kg / *model.mass_kg;
    model.mass_kg = overrides.mass_kg;
  }
  if (overrides.friction)
    for (auto& c : model.collisions) c.mu = c.mu2 = *overrides.friction;
}

TriangleMesh collision_mesh(const GazeboModel& model) {
  std::vector<TriangleMesh> parts;
  for (const CollisionGeometry& g : model.collisions) {
    TriangleMesh local;
    switch (g.kind) {
      case GeometryKind::mesh:
        local = load_mesh(g.mesh_path);
        local.vertices = g.mesh_scale.asDiagonal() * local.vertices;
        break;
      case GeometryKind::box:
        local = box_mesh(g.box_size_m);
        break;
      case GeometryKind::cylinder:
        local = cylinder_mesh(g.radius_m, g.length_m);
        break;
      case GeometryKind::sphere:
        local = sphere_mesh(g.radius_m);
        break;
    }
    parts.push_back(transformed(local, g.pose.rotation, g.pose.translation));
  }
  return concatenated(parts);
}

}  // namespace graspd
