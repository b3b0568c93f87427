// gripper.h — the simulated PR2-like parallel jaw (private to physics/simulation): a kinematic
// palm moved along a scripted path and two dynamic fingers on motorised prismatic joints.
//
// Bullet's author recommends multibody joints for grippers; with friction anchors these
// maximal-coordinate sliders already keep the labels stable under a halved time step and
// doubled iterations (bench_grasps), so the simpler model stays until a finger model needs
// more. The gripper origin is the centre of the palm's front face; fingers extend from it
// along X_eff and close along ±Y_eff. Not thread-safe: it lives in one World.
#pragma once

#include <Eigen/Core>

#include "physics/simulation/bullet_world.h"
#include "physics/simulation/physics_params.h"

namespace graspd::bullet {

class Gripper {
 public:
  // Builds the palm and the open fingers at `origin` with effector axes `axes` (columns X, Y, Z).
  Gripper(World& world, const PhysicsParams& params, const Eigen::Vector3f& origin,
          const Eigen::Matrix3f& axes);

  void move_to(const Eigen::Vector3f& origin, const Eigen::Matrix3f& axes);
  void close();
  [[nodiscard]] double gap_m() const;  // inner gap between the fingers

  [[nodiscard]] btRigidBody* palm() const { return palm_; }
  [[nodiscard]] btRigidBody* finger(int side) const { return fingers_[side]; }
  [[nodiscard]] bool touches(const btCollisionObject* body, double tolerance_m = 0.001) const;
  // Both fingers touch the object.
  [[nodiscard]] bool pinches(const btCollisionObject* object) const;
  // Both fingers touch the object and their contact normals are at least min_angle_deg apart.
  [[nodiscard]] bool pinches_from_opposite_sides(const btCollisionObject* object,
                                                 double min_angle_deg) const;
  // A fingertip meets the object head-on: a finger contact whose normal has |cos| ≥ `cos`
  // with the approach axis.
  [[nodiscard]] bool finger_blocked(const btCollisionObject* object,
                                    const Eigen::Vector3f& approach, double cos) const;
  // Welds `object` to the palm where it is now (the grasp-fix model).
  void attach(btRigidBody* object);
  [[nodiscard]] bool attached() const { return attached_; }
  // Where the welded object is when the gripper is at `origin` with `axes` (after attach()).
  [[nodiscard]] btTransform welded_object_pose(const Eigen::Vector3f& origin,
                                               const Eigen::Matrix3f& axes) const;

 private:
  [[nodiscard]] btTransform palm_pose(const Eigen::Vector3f& origin,
                                      const Eigen::Matrix3f& axes) const;

  World& world_;
  const PhysicsParams& params_;
  ScriptedMotionState palm_state_;
  btRigidBody* palm_ = nullptr;
  btRigidBody* fingers_[2] = {nullptr, nullptr};
  btSliderConstraint* sliders_[2] = {nullptr, nullptr};
  bool attached_ = false;
  btTransform palm_to_object_ = btTransform::getIdentity();
};

// A rigid frame from effector axes (columns) and an origin.
btTransform frame(const Eigen::Matrix3f& axes, const Eigen::Vector3f& origin);

}  // namespace graspd::bullet
