// object_on_support.h — (private to physics/simulation) a Bullet world holding the support and
// one object: the scene a settle (grasp_attempt.h) and a drop (resting_poses.h) simulate.
// Units: metres, kilograms, seconds. Not thread-safe: one per thread, as every World.
#pragma once

#include "physics/simulation/bullet_world.h"
#include "physics/simulation/grasp_attempt.h"

namespace graspd::bullet {

struct ObjectOnSupport {
  // `pose`: model frame → world; the support's top at support_height_m.
  ObjectOnSupport(const SimulatedObject& object, const RigidPose& pose, double support_height_m,
                  const PhysicsParams& params)
      : world(params.gravity_mps2, params.solver_iterations, params.solver_residual_threshold) {
    world.add_support(support_height_m, params.support_friction);
    body = world.add_object(object.shape, object.mass_kg, object.friction, pose, principal,
                            object.mass_properties ? &*object.mass_properties : nullptr);
  }

  // The object's pose now, model frame → world.
  [[nodiscard]] RigidPose pose() const {
    return from_bt(body->getWorldTransform() * principal.inverse());
  }

  World world;
  btTransform principal;
  btRigidBody* body = nullptr;
};

}  // namespace graspd::bullet
