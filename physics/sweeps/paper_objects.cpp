// paper_objects.cpp — see paper_objects.h. The numbers are re-entered from the authors' model
// and world files; SOURCES.md cites them.
#include "physics/sweeps/paper_objects.h"

#include <cmath>
#include <stdexcept>

#include "core/geometry/rotations.h"
#include "physics/objects/convex_decomposition.h"
#include "physics/objects/object_library.h"
#include "physics/objects/primitives.h"
#include "physics/sweeps/sweep.h"

namespace graspd {
namespace {

// A cylinder's mesh and its own convex hull (the mesh's vertices).
TriangleMesh cylinder(float radius_m, float length_m, const RigidPose& pose = {}) {
  return transformed(cylinder_mesh(radius_m, length_m, 32), pose.rotation, pose.translation);
}

std::shared_ptr<SimulatedObject> body_of_hulls(const std::string& name,
                                               const std::vector<TriangleMesh>& parts,
                                               double mass_kg) {
  auto body = std::make_shared<SimulatedObject>();
  body->name = name;
  for (const TriangleMesh& part : parts) body->shape.hulls.push_back(part.vertices);
  body->shape.single_hull = parts.size() == 1;
  measure_pieces(body->shape);
  body->mass_kg = mass_kg;
  body->friction = 1.0;  // their SDFs set no <surface>: Gazebo's default μ = 1
  return body;
}

std::vector<NamedPose> can_poses() {
  return {{"upright", 0, 0, 0, true},
          {"lying", M_PI / 2, 0, 0, true},
          {"lying_pitch", 0, M_PI / 2, 0, false}};
}
std::vector<NamedPose> drill_poses() {
  return {{"yaw_0", 0, 0, 0, true},
          {"yaw_-90", 0, 0, -M_PI / 2, true},
          {"yaw_180", 0, 0, M_PI, true},
          {"tilted_2016", -1.288, -0.477, -0.491, false}};
}

}  // namespace

const char* to_string(ObjectSet set) {
  return set == ObjectSet::gazebo ? "gazebo" : "schulz2017";
}

ObjectSet parse_object_set(const std::string& name) {
  if (name == "schulz2017") return ObjectSet::schulz2017;
  if (name == "gazebo") return ObjectSet::gazebo;
  throw std::invalid_argument("object set '" + name + "' is not one of schulz2017, gazebo");
}

bool is_paper_object_name(const std::string& name) {
  return name == "can" || name == "drill" || name == "hammer";
}

std::vector<PaperObject> paper_objects(ObjectSet set, const std::string& objects_dir,
                                       const std::string& cache_dir) {
  std::vector<PaperObject> out;
  const LoadedObject drill = load_object("drill", objects_dir);
  if (set == ObjectSet::schulz2017) {
    // "thin beer": a cylinder r 0.033 m, length 0.23 m, 0.39 kg.
    const TriangleMesh can = cylinder(0.033f, 0.23f);
    out.push_back({"can", body_of_hulls("can", {can}, 0.39), can, can_poses()});
    // The stock drill mesh at 0.5 kg (their model.sdf; the stock one says 1.5 kg).
    out.push_back({"drill", simulated_object("drill", drill.mesh, 0.5, 1.0, cache_dir), drill.mesh,
                   drill_poses()});
    // The hammer: a T of two cylinders, 0.39 kg in all: a shaft r 0.015 m × 0.2 m along z and a
    // head r 0.02 m × 0.1 m turned by roll 1.57 (so it runs along y) centred at z = 0.1.
    RigidPose head_pose;
    head_pose.rotation = rpy_rotation(1.57, 0, 0);
    head_pose.translation = Eigen::Vector3f(0.0f, 0.0f, 0.1f);
    const TriangleMesh shaft = cylinder(0.015f, 0.2f), head = cylinder(0.02f, 0.1f, head_pose);
    out.push_back({"hammer",
                   body_of_hulls("hammer", {shaft, head}, 0.39),
                   concatenated({shaft, head}),
                   {{"upright", 0, 0, 0, true},
                    {"upright_yaw_90", 0, 0, 1.57, false},
                    {"lying", 1.37, 0, 0, true}}});
    return out;
  }
  // Gazebo's stock models with the poses earlier graspd versions used.
  for (const char* name : {"can", "drill", "hammer"}) {
    const LoadedObject loaded =
        std::string(name) == "drill" ? drill : load_object(name, objects_dir);
    const double friction = loaded.model.collisions.empty() ? 1.0 : loaded.model.collisions[0].mu;
    PaperObject object{
        name,
        simulated_object(name, loaded.mesh, loaded.model.mass_kg, friction, cache_dir),
        loaded.mesh,
        {}};
    if (object.name == "can") object.poses = can_poses();
    if (object.name == "drill")
      object.poses = {{"yaw_0", 0, 0, 0, true},
                      {"side", M_PI / 2, 0, 0, true},
                      {"other_side", -M_PI / 2, 0, 0, true}};
    if (object.name == "hammer")
      object.poses = {{"flat", 0, 0, 0, true}, {"flipped", M_PI, 0, 0, true}};
    out.push_back(std::move(object));
  }
  return out;
}

}  // namespace graspd
