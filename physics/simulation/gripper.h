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
#include <span>

#include "physics/simulation/bullet_world.h"
#include "physics/simulation/physics_params.h"

namespace graspd::bullet {

// A body that a free move of the gripper must not come nearer than margin_m to.
struct Clearance {
  const btCollisionObject* body;
  double margin_m;
};

class Gripper {
 public:
  // Builds the palm and the open fingers at `origin` with effector axes `axes` (columns X, Y, Z).
  Gripper(World& world, const PhysicsParams& params, const Eigen::Vector3f& origin,
          const Eigen::Matrix3f& axes);
  Gripper(const Gripper&) = delete;  // the world's step hook holds `this`
  Gripper& operator=(const Gripper&) = delete;

  void move_to(const Eigen::Vector3f& origin, const Eigen::Matrix3f& axes);
  // Puts the open gripper at `origin` at once, as if it had been moving at `velocity_mps`
  // (world frame) with the palm: the fingers open, moving with it. Before the fingers close.
  void place_open(const Eigen::Vector3f& origin, const Eigen::Matrix3f& axes,
                  const Eigen::Vector3f& velocity_mps);
  // The fraction (0…1) of a straight move of the open gripper from `from` to `to` at which one
  // of its boxes, grown by a clearance's margin, first meets that clearance's body; 1 when none
  // does (a sweep test: no step is simulated).
  [[nodiscard]] double first_contact_fraction(const Eigen::Vector3f& from,
                                              const Eigen::Vector3f& to,
                                              const Eigen::Matrix3f& axes,
                                              std::span<const Clearance> clearances) const;
  void close();
  // After close(), before the fingers have moved: how far each finger can travel toward the
  // other before one of them, grown by a clearance's margin, meets its body (at most until the
  // fingers nearly meet); and the move of both fingers by `distance_m` at once, moving at the
  // closing speed.
  [[nodiscard]] double free_closing_m(std::span<const Clearance> clearances) const;
  void advance_closing(double distance_m);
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
  [[nodiscard]] Eigen::Vector3d palm_half_extents() const;
  [[nodiscard]] Eigen::Vector3d finger_half_extents() const;
  [[nodiscard]] btTransform open_finger_pose(int side, const Eigen::Vector3f& origin,
                                             const Eigen::Matrix3f& axes) const;

  // finger_rotation_locked: before a step, each finger takes the palm's rotation and the
  // angular velocity that carries the palm to its next pose (Bullet's own formula for it).
  void turn_fingers_with_palm(double dt);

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
