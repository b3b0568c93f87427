// box_on_floor.h — test helper: a box-shaped simulated object settled on a floor at z = 0, as
// the input of a grasp attempt (the grasp point and normal are left to the test).
#pragma once

#include <memory>

#include "physics/objects/primitives.h"
#include "physics/simulation/grasp_attempt.h"

namespace graspd::testing {

inline std::shared_ptr<const SimulatedObject> box_object(const Eigen::Vector3f& size_m,
                                                         double mass_kg) {
  auto object = std::make_shared<SimulatedObject>();
  object->name = "box";
  object->shape = decompose(box_mesh(size_m));
  object->mass_kg = mass_kg;
  return object;
}

inline GraspInput on_floor(std::shared_ptr<const SimulatedObject> object,
                           const Eigen::Vector3f& size_m) {
  GraspInput in;
  in.object = std::move(object);
  in.object_pose.translation = Eigen::Vector3f(0, 0, size_m.z() / 2 + 0.0005f);
  in.object_pose = settle_object(*in.object, in.object_pose, 0.0);
  return in;
}

}  // namespace graspd::testing
