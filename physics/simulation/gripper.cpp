// gripper.cpp — see gripper.h.
#include "physics/simulation/gripper.h"

#include <cmath>

#include "core/geometry/angles.h"

namespace graspd::bullet {

btTransform frame(const Eigen::Matrix3f& axes, const Eigen::Vector3f& origin) {
  RigidPose p;
  p.rotation = axes;
  p.translation = origin;
  return to_bt(p);
}

Gripper::Gripper(World& world, const PhysicsParams& p, const Eigen::Vector3f& origin,
                 const Eigen::Matrix3f& axes)
    : world_(world), params_(p) {
  const Eigen::Vector3d palm_half(p.palm_depth_m / 2, p.palm_width_m / 2, p.palm_height_m / 2);
  palm_ = world.add_box(palm_half, 0.0, p.finger_friction, palm_pose(origin, axes), &palm_state_);
  const double half_gap = p.max_opening_m / 2, t = p.finger_thickness_m;
  for (int side = 0; side < 2; ++side) {
    const float sign = side == 0 ? 1.0f : -1.0f;
    const Eigen::Vector3f centre = origin +
                                   axes.col(0) * static_cast<float>(p.finger_length_m / 2) +
                                   axes.col(1) * sign * static_cast<float>(half_gap + t / 2);
    fingers_[side] = world.add_box({p.finger_length_m / 2, t / 2, p.finger_width_m / 2},
                                   p.finger_mass_kg, p.finger_friction, frame(axes, centre));
    // Bullet applies spinning friction only on contacts that also have rolling friction.
    fingers_[side]->setSpinningFriction(static_cast<btScalar>(p.finger_spinning_friction_m));
    fingers_[side]->setRollingFriction(static_cast<btScalar>(p.finger_rolling_friction_m));
    if (p.finger_pad_stiffness_npm > 0)
      fingers_[side]->setContactStiffnessAndDamping(
          static_cast<btScalar>(p.finger_pad_stiffness_npm),
          static_cast<btScalar>(p.finger_pad_damping_nspm));
    // Slider frames: X along the finger's outward direction (palm-local ±Y).
    const btMatrix3x3 outward = side == 0 ? btMatrix3x3(0, -1, 0, 1, 0, 0, 0, 0, 1)
                                          : btMatrix3x3(0, 1, 0, -1, 0, 0, 0, 0, 1);
    const btTransform in_palm(
        outward,
        btVector3(static_cast<btScalar>(p.palm_depth_m / 2 + p.finger_length_m / 2), 0, 0));
    const btTransform in_finger(outward, btVector3(0, 0, 0));
    btSliderConstraint* slider =
        world.add_constraint<btSliderConstraint>(*palm_, *fingers_[side], in_palm, in_finger, true);
    slider->setLowerLinLimit(static_cast<btScalar>(t / 2));
    slider->setUpperLinLimit(static_cast<btScalar>(half_gap + t / 2));
    slider->setLowerAngLimit(0);
    slider->setUpperAngLimit(0);
    slider->setPoweredLinMotor(true);
    slider->setMaxLinMotorForce(static_cast<btScalar>(p.finger_force_n));
    slider->setTargetLinMotorVelocity(static_cast<btScalar>(p.finger_speed_mps));  // held open
    sliders_[side] = slider;
  }
}

btTransform Gripper::palm_pose(const Eigen::Vector3f& origin, const Eigen::Matrix3f& axes) const {
  return frame(axes, origin - axes.col(0) * static_cast<float>(params_.palm_depth_m / 2));
}

void Gripper::move_to(const Eigen::Vector3f& origin, const Eigen::Matrix3f& axes) {
  palm_state_.pose = palm_pose(origin, axes);
}

void Gripper::close() {
  for (auto* s : sliders_)
    s->setTargetLinMotorVelocity(static_cast<btScalar>(-params_.finger_speed_mps));
}

double Gripper::gap_m() const {
  return sliders_[0]->getLinearPos() + sliders_[1]->getLinearPos() - params_.finger_thickness_m;
}

bool Gripper::touches(const btCollisionObject* body, double tolerance_m) const {
  return world_.touching(palm_, body, tolerance_m) ||
         world_.touching(fingers_[0], body, tolerance_m) ||
         world_.touching(fingers_[1], body, tolerance_m);
}

bool Gripper::pinches(const btCollisionObject* object) const {
  // Contact points come and go by a millimetre between steps while a finger presses on a
  // convex hull (its collision margin): a few millimetres of tolerance keep "held" from
  // flickering.
  constexpr double kTolerance_m = 0.004;
  return world_.touching(fingers_[0], object, kTolerance_m) &&
         world_.touching(fingers_[1], object, kTolerance_m);
}

bool Gripper::pinches_from_opposite_sides(const btCollisionObject* object,
                                          double min_angle_deg) const {
  const Eigen::Vector3f a = world_.contact_normal(fingers_[0], object);
  const Eigen::Vector3f b = world_.contact_normal(fingers_[1], object);
  if (a.isZero() || b.isZero()) return false;
  return static_cast<double>(a.dot(b)) <= std::cos(min_angle_deg * kRadiansPerDegree);
}

bool Gripper::finger_blocked(const btCollisionObject* object, const Eigen::Vector3f& approach,
                             double cos) const {
  for (const btRigidBody* f : fingers_) {
    const Eigen::Vector3f n = world_.contact_normal(f, object);
    if (!n.isZero() && std::abs(static_cast<double>(n.dot(approach))) >= cos) return true;
  }
  return false;
}

void Gripper::attach(btRigidBody* object) {
  if (attached_) return;
  palm_to_object_ = palm_->getWorldTransform().inverse() * object->getWorldTransform();
  world_.add_constraint<btFixedConstraint>(*palm_, *object, palm_to_object_,
                                           btTransform::getIdentity());
  attached_ = true;
}

btTransform Gripper::welded_object_pose(const Eigen::Vector3f& origin,
                                        const Eigen::Matrix3f& axes) const {
  return palm_pose(origin, axes) * palm_to_object_;
}

}  // namespace graspd::bullet
