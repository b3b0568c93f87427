// stored_object.cpp — building objects from their specification (see stored_object.h).
#include "server/daemon/stored_object.h"

#include <cmath>
#include <set>

#include "core/features/normals.h"
#include "core/io/cloud_io.h"
#include "physics/objects/gazebo_model.h"
#include "physics/objects/mesh_cleaning.h"
#include "physics/objects/object_library.h"
#include "physics/objects/primitives.h"
#include "physics/objects/urdf_model.h"
#include "physics/sweeps/sweep.h"
#include "proto/base64.h"
#include "server/daemon/data_paths.h"
#include "server/daemon/service_error.h"

namespace graspd::server {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

constexpr std::size_t kEnginesPerCloud = 4;
const std::set<std::string> kStockNames = {"drill", "hammer", "can", "table"};

// x,y,z triples from a JSON array or a base64 float32 string (whichever is given).
// With `nan_allowed` (normals), a NaN (only base64 can carry one) marks an unknown value.
Eigen::Matrix3Xf read_triples(const json& spec, const std::string& name, std::size_t max_count,
                              bool nan_allowed = false) {
  std::vector<float> values;
  if (spec.contains(name)) {
    for (const json& v : spec[name]) values.push_back(v.get<float>());
  } else if (spec.contains(name + "_base64")) {
    try {
      values = proto::decode_float32(spec[name + "_base64"].get<std::string>());
    } catch (const std::invalid_argument& e) {
      refuse_params("'" + name + "_base64': " + e.what());
    }
  } else {
    return {};
  }
  if (values.size() % 3 != 0)
    refuse_params("'" + name + "' needs x,y,z triples (length divisible by 3)");
  if (values.size() / 3 > max_count)
    throw ServiceError(Refusal::limit_exceeded,
                       "'" + name + "' has " + std::to_string(values.size() / 3) +
                           " entries; the limit is " + std::to_string(max_count));
  for (const float v : values)
    if (!std::isfinite(v) && !(nan_allowed && std::isnan(v)))
      refuse_params("'" + name + "' contains a non-finite number");
  Eigen::Matrix3Xf out(3, static_cast<Eigen::Index>(values.size() / 3));
  std::copy(values.begin(), values.end(), out.data());
  return out;
}

// The refusal of a model whose meshes (collision and visual) lie outside the data directory:
// the same words whether or not such a file exists (the readers do not look outside it), so it
// tells a client nothing about what lies there.
[[noreturn]] void refuse_outside_mesh(const std::string& source) {
  throw ServiceError(Refusal::path_forbidden,
                     "model '" + source + "' names a mesh outside the data directory",
                     {{"path", source}});
}

// Reads a model folder's or file's own text, with every mesh confined to the data directory,
// before any mesh is opened.
void check_model_paths(const fs::path& path, const ObjectBuildContext& context,
                       const std::string& source) {
  const bool urdf = path.extension() == ".urdf";
  if (!fs::is_directory(path) && path.extension() != ".sdf" && !urdf) return;
  try {
    if (urdf)
      (void)read_urdf(path.string(), context.data_dir);
    else
      (void)read_gazebo_model(path.string(), context.data_dir);
  } catch (const MeshOutsideFolder&) {
    refuse_outside_mesh(source);
  }
}

// The submitted mass and friction override the model's.
void build_mesh_body(StoredObject& object, TriangleMesh mesh, std::optional<double> model_mass,
                     double model_friction, const json& spec, const ObjectBuildContext& context,
                     const std::vector<Eigen::Matrix3Xf>& convex_parts = {},
                     const std::optional<MassProperties>& mass_properties = std::nullopt) {
  const std::optional<double> mass =
      spec.contains("mass_kg") ? std::optional<double>(spec["mass_kg"].get<double>()) : model_mass;
  object.simulated =
      simulated_object(object.name, mesh, mass, spec.value("friction", model_friction),
                       context.cache_dir, convex_parts, mass_properties);
  object.mesh = std::make_shared<const TriangleMesh>(std::move(mesh));
}

void build_model(StoredObject& object, const json& spec, const ObjectBuildContext& context) {
  if (!spec.contains("source"))
    refuse_params("type model needs 'source': a stock name or a data-directory path");
  const std::string source = spec["source"];
  std::string resolved = source;
  if (!kStockNames.count(source)) {
    const fs::path path = confine_to_data_dir(context.data_dir, source);
    check_model_paths(path, context, source);
    resolved = path.string();
  }
  LoadedObject loaded;
  try {
    // Confined again: a link swapped in since the check still cannot take a mesh from outside.
    loaded = load_object(resolved, context.objects_dir,
                         kStockNames.count(source) ? fs::path() : context.data_dir);
  } catch (const MeshOutsideFolder&) {
    refuse_outside_mesh(source);
  } catch (const std::exception& e) {
    refuse_params(std::string("cannot load model '") + source + "': " + e.what());
  }
  if (object.name.empty()) object.name = loaded.name;
  build_mesh_body(object, std::move(loaded.mesh), loaded.model.mass_kg,
                  loaded.model.collisions.empty() ? 1.0 : loaded.model.collisions[0].mu, spec,
                  context, loaded.convex_parts, loaded.mass_properties);
}

void build_inline_mesh(StoredObject& object, const json& spec, const ObjectBuildContext& context) {
  TriangleMesh mesh;
  mesh.vertices = read_triples(spec, "vertices", context.max_points_per_cloud);
  if (mesh.vertices.cols() < 4)
    refuse_params("type mesh needs 'vertices' (or 'vertices_base64'), at least 4");
  if (!spec.contains("triangles")) refuse_params("type mesh needs 'triangles'");
  const json& t = spec["triangles"];
  if (t.size() % 3 != 0) refuse_params("'triangles' needs three indices per triangle");
  mesh.triangles.resize(3, static_cast<Eigen::Index>(t.size() / 3));
  for (std::size_t i = 0; i < t.size(); ++i) {
    const std::int64_t v = t[i].get<std::int64_t>();
    if (v < 0 || v >= mesh.vertices.cols())
      refuse_params("'triangles' element " + std::to_string(i) + " (" + t[i].dump() +
                    ") is not a vertex index");
    mesh.triangles.data()[i] = static_cast<std::uint32_t>(v);
  }
  if (object.name.empty()) object.name = "mesh";
  mesh = clean_mesh(mesh);
  check_graspable_size(mesh, object.name);  // load_object checks models
  build_mesh_body(object, std::move(mesh), {}, 1.0, spec, context);
}

void build_primitive(StoredObject& object, const json& spec, const ObjectBuildContext& context) {
  const std::string shape = spec.value("shape", "");
  TriangleMesh mesh;
  if (shape == "box") {
    if (!spec.contains("size_m")) refuse_params("a box needs 'size_m' [x, y, z]");
    const json& s = spec["size_m"];
    for (const json& v : s)
      if (!(v.get<double>() > 0.0)) refuse_params("'size_m' entries must be positive lengths");
    mesh = box_mesh({s[0].get<float>(), s[1].get<float>(), s[2].get<float>()});
  } else if (shape == "cylinder") {
    if (!spec.contains("radius_m") || !spec.contains("length_m"))
      refuse_params("a cylinder needs 'radius_m' and 'length_m'");
    mesh = cylinder_mesh(spec["radius_m"].get<float>(), spec["length_m"].get<float>());
  } else if (shape == "sphere") {
    if (!spec.contains("radius_m")) refuse_params("a sphere needs 'radius_m'");
    mesh = sphere_mesh(spec["radius_m"].get<float>());
  } else {
    refuse_params("type primitive needs 'shape': box, cylinder or sphere");
  }
  if (object.name.empty()) object.name = shape;
  check_graspable_size(mesh, object.name);
  build_mesh_body(object, std::move(mesh), {}, 1.0, spec, context);
}

void build_cloud(StoredObject& object, const json& spec, const ObjectBuildContext& context) {
  PointCloud cloud;
  if (spec.contains("path")) {
    const fs::path path = confine_to_data_dir(context.data_dir, spec["path"].get<std::string>());
    try {
      cloud = read_point_cloud(path.string(), nullptr, context.max_points_per_cloud);
    } catch (const PointLimitExceeded& e) {
      throw ServiceError(Refusal::limit_exceeded, e.what());
    } catch (const std::exception& e) {
      refuse_params(std::string("cannot read cloud: ") + e.what());
    }
    if (cloud.size() > context.max_points_per_cloud)
      throw ServiceError(Refusal::limit_exceeded, "the cloud has " + std::to_string(cloud.size()) +
                                                      " points; the limit is " +
                                                      std::to_string(context.max_points_per_cloud));
    if (object.name.empty()) object.name = path.stem().string();
  } else {
    cloud.points = read_triples(spec, "points", context.max_points_per_cloud);
    if (cloud.points.cols() == 0)
      refuse_params("type cloud needs 'points', 'points_base64' or 'path'");
    cloud.normals = read_triples(spec, "normals", context.max_points_per_cloud, true);
    if (cloud.normals.cols() != 0 && cloud.normals.cols() != cloud.points.cols())
      refuse_params("'normals' must have one entry per point");
    if (spec.contains("sensor_origin")) {
      const json& o = spec["sensor_origin"];
      cloud.sensor_origin =
          Eigen::Vector3f(o[0].get<float>(), o[1].get<float>(), o[2].get<float>());
    }
    if (object.name.empty()) object.name = "cloud";
  }
  if (cloud.size() < 3) refuse_params("a cloud needs at least 3 points");
  if (const auto first = cloud.has_normals() ? first_invalid_normal(cloud) : std::nullopt)
    refuse_params(invalid_normals_message("the cloud", cloud, *first));
  if (!cloud.has_normals()) {
    NormalParams params;
    params.k_neighbours = spec.value("normal_k", 10);
    estimate_normals(cloud, params, /*threads=*/1);
  }
  object.cloud = std::make_shared<const PointCloud>(std::move(cloud));
}

json bounds_of(const Eigen::Matrix3Xf& points) {
  const Eigen::Vector3f lo = points.rowwise().minCoeff(), hi = points.rowwise().maxCoeff();
  return {{"min", {lo.x(), lo.y(), lo.z()}}, {"max", {hi.x(), hi.y(), hi.z()}}};
}

}  // namespace

json StoredObject::summary() const {
  json out = {{"id", id}, {"name", name}, {"type", type}, {"created_at", created_at}};
  if (mesh) {
    out["vertices"] = mesh->vertex_count();
    out["triangles"] = mesh->triangle_count();
    out["hulls"] = simulated->shape.hulls.size();
    out["mass_kg"] = simulated->mass_kg;
    out["friction"] = simulated->friction;
    out["bounds_m"] = bounds_m;
  }
  if (cloud) {
    out["points"] = cloud->size();
    out["has_normals"] = cloud->has_normals();
    out["bounds_m"] = bounds_m;
  }
  return out;
}

std::shared_ptr<const DchEngine> StoredObject::dch_engine(const DchParams& params,
                                                          const std::string& key) const {
  {
    std::lock_guard lock(engines_mutex_);
    for (auto it = engines_.begin(); it != engines_.end(); ++it)
      if (it->first == key) {
        engines_.splice(engines_.begin(), engines_, it);  // most recently used first
        return engines_.front().second;
      }
  }
  // Built outside the lock: two requests may build the same engine once each, harmlessly.
  auto engine = std::make_shared<const DchEngine>(*cloud, params);
  std::lock_guard lock(engines_mutex_);
  engines_.emplace_front(key, engine);
  if (engines_.size() > kEnginesPerCloud) engines_.pop_back();
  return engine;
}

NeighbourCounts StoredObject::neighbour_counts(float radius_m) const {
  {
    std::lock_guard lock(engines_mutex_);
    if (const auto it = neighbour_counts_.find(radius_m); it != neighbour_counts_.end())
      return it->second;
  }
  const NeighbourCounts counts = count_neighbours(*cloud, radius_m, 2000, /*threads=*/1);
  std::lock_guard lock(engines_mutex_);
  if (neighbour_counts_.size() >= kEnginesPerCloud) neighbour_counts_.clear();  // a few radii
  neighbour_counts_.emplace(radius_m, counts);
  return counts;
}

// Every parameter must belong to the object's type (and shape), and each thing comes from
// exactly one source: `vertices` with `vertices_base64`, or a sphere with `size_m`, would
// leave it to chance which one was meant.
void check_fields(const json& spec) {
  const std::string type = spec.at("type").get<std::string>();
  std::set<std::string> allowed = {"type", "name"};
  auto allow = [&](std::initializer_list<const char*> keys) {
    for (const char* k : keys) allowed.insert(k);
  };
  auto one_of = [&](std::initializer_list<const char*> keys, bool required) {
    std::string given, all;
    int count = 0;
    for (const char* k : keys) {
      all += (all.empty() ? "'" : ", '") + std::string(k) + "'";
      if (spec.contains(k)) {
        ++count;
        given += (given.empty() ? "'" : " and '") + std::string(k) + "'";
      }
    }
    if (count > 1) refuse_params("give only one of " + all + ", not " + given);
    if (required && count == 0) refuse_params("type " + type + " needs one of " + all);
  };
  if (type == "model") {
    allow({"source", "mass_kg", "friction"});
  } else if (type == "mesh") {
    allow({"vertices", "vertices_base64", "triangles", "mass_kg", "friction"});
    one_of({"vertices", "vertices_base64"}, true);
  } else if (type == "primitive") {
    allow({"shape", "mass_kg", "friction"});
    const std::string shape = spec.value("shape", "");
    if (shape == "box") allow({"size_m"});
    if (shape == "cylinder") allow({"radius_m", "length_m"});
    if (shape == "sphere") allow({"radius_m"});
  } else if (type == "cloud") {
    allow({"path", "points", "points_base64", "normals", "normals_base64", "normal_k",
           "sensor_origin"});
    one_of({"path", "points", "points_base64"}, true);
    one_of({"path", "normals", "normals_base64"}, false);
  }
  for (const auto& [key, _] : spec.items())
    if (!allowed.count(key))
      refuse_params(
          "'" + key + "' does not apply to type " + type +
          (type == "primitive" ? " (shape " + spec.value("shape", std::string("?")) + ")" : ""));
}

std::shared_ptr<StoredObject> build_object(const json& spec, const ObjectBuildContext& context) {
  check_fields(spec);
  auto object = std::make_shared<StoredObject>();
  object->type = spec.at("type").get<std::string>();
  object->name = spec.value("name", "");
  object->spec = spec;
  try {
    if (object->type == "model")
      build_model(*object, spec, context);
    else if (object->type == "mesh")
      build_inline_mesh(*object, spec, context);
    else if (object->type == "primitive")
      build_primitive(*object, spec, context);
    else if (object->type == "cloud")
      build_cloud(*object, spec, context);
    else
      refuse_params("unknown object type '" + object->type + "'");
  } catch (const ServiceError&) {
    throw;
  } catch (const std::invalid_argument& e) {
    refuse_params(e.what());
  } catch (const std::runtime_error& e) {
    refuse_params(e.what());
  }
  // Summaries are listed often and objects never change: the bounds are computed once.
  object->bounds_m = bounds_of(object->mesh ? object->mesh->vertices : object->cloud->points);
  return object;
}

}  // namespace graspd::server
