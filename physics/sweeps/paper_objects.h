// paper_objects.h — the named object sets of the paper's experiment, with their start poses.
//
// `schulz2017` is what the authors' experiment code (rodschulz/pr2_grasping) actually loaded,
// built here from primitives and the stock drill mesh; `gazebo` is Gazebo's stock can, drill and
// hammer models that earlier graspd versions used. data/objects/SOURCES.md records every
// dimension, mass and pose with its reason. Units: metres, kilograms, radians.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "physics/objects/triangle_mesh.h"
#include "physics/simulation/grasp_attempt.h"

namespace graspd {

enum class ObjectSet { schulz2017, gazebo };
const char* to_string(ObjectSet set);
ObjectSet parse_object_set(const std::string& name);  // throws std::invalid_argument

struct NamedPose {
  std::string name;                     // "upright", "lying", "yaw_-90", …
  double roll = 0, pitch = 0, yaw = 0;  // SDF convention (rpy_rotation)
  bool in_paper = true;                 // one of the poses the paper's data set used
};

struct PaperObject {
  std::string name;                             // "can", "drill", "hammer"
  std::shared_ptr<const SimulatedObject> body;  // collision shape, mass, friction
  TriangleMesh mesh;                            // surface for sensing, model frame
  std::vector<NamedPose> poses;                 // every listed pose; in_paper marks the paper's
};

// True for "can", "drill" and "hammer": the names of the paper's objects.
bool is_paper_object_name(const std::string& name);

// The can, the drill and the hammer of `set`, in that order. The drill (both sets) and the
// stock models are loaded from objects_dir and decomposed (cached in cache_dir, "" for none).
std::vector<PaperObject> paper_objects(ObjectSet set, const std::string& objects_dir,
                                       const std::string& cache_dir);

// The support's top in the authors' world (their "low_table": 0.45 m + half of 0.03 m).
inline constexpr double kLowTableTop_m = 0.465;

}  // namespace graspd
