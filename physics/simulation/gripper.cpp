// gripper.cpp — see gripper.h.
#include "physics/simulation/gripper.h"

#include <cmath>

#include "core/geometry/angles.h"

namespace graspd::bullet {

namespace {

// The fraction (0…1) of the straight move of a box from `start` to `end` at which the box,
// grown by each clearance's margin, first meets that clearance's body; 1 when it meets none.
double sweep_fraction(World& world, const Eigen::Vector3d& half_extents_m, const btTransform& start,
                      const btTransform& end, std::span<const Clearance> clearances) {
  struct Only : btCollisionWorld::ClosestConvexResultCallback {
    const btCollisionObject* body;
    explicit Only(const btCollisionObject* b)
        : ClosestConvexResultCallback(btVector3(0, 0, 0), btVector3(0, 0, 0)), body(b) {}
    bool needsCollision(btBroadphaseProxy* proxy) const override {
      return proxy->m_clientObject == body;
    }
  };
  double nearest = 1.0;
  for (const Clearance& c : clearances) {
    Only hit(c.body);
    const btBoxShape box(btVector3(static_cast<btScalar>(half_extents_m.x() + c.margin_m),
                                   static_cast<btScalar>(half_extents_m.y() + c.margin_m),
                                   static_cast<btScalar>(half_extents_m.z() + c.margin_m)));
    world.dynamics().convexSweepTest(&box, start, end, hit, 0);
    if (hit.hasHit()) nearest = std::min(nearest, static_cast<double>(hit.m_closestHitFraction));
  }
  return nearest;
}

// Finger `side`'s closing direction (world frame): toward the other finger.
btVector3 closing_direction(const btRigidBody& palm, int side) {
  const btVector3 y = palm.getWorldTransform().getBasis().getColumn(1);
  return side == 0 ? -y : y;
}

}  // namespace

btTransform frame(const Eigen::Matrix3f& axes, const Eigen::Vector3f& origin) {
  RigidPose p;
  p.rotation = axes;
  p.translation = origin;
  return to_bt(p);
}

Gripper::Gripper(World& world, const PhysicsParams& p, const Eigen::Vector3f& origin,
                 const Eigen::Matrix3f& axes)
    : world_(world), params_(p) {
  palm_ = world.add_box(palm_half_extents(), 0.0, p.finger_friction, palm_pose(origin, axes),
                        &palm_state_);
  const double half_gap = p.max_opening_m / 2, t = p.finger_thickness_m;
  for (int side = 0; side < 2; ++side) {
    fingers_[side] = world.add_box(finger_half_extents(), p.finger_mass_kg, p.finger_friction,
                                   open_finger_pose(side, origin, axes));
    if (p.finger_rotation_locked) world.lock_rotation(*fingers_[side]);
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
  if (p.finger_rotation_locked)
    world.before_each_step([this](double dt) { turn_fingers_with_palm(dt); });
}

void Gripper::turn_fingers_with_palm(double dt) {
  btVector3 linear, angular;
  btTransformUtil::calculateVelocity(palm_->getWorldTransform(), palm_state_.pose,
                                     static_cast<btScalar>(dt), linear, angular);
  for (btRigidBody* finger : fingers_) {
    btTransform pose = finger->getWorldTransform();
    pose.setBasis(palm_->getWorldTransform().getBasis());
    finger->setWorldTransform(pose);
    finger->setAngularVelocity(angular);
  }
}

btTransform Gripper::palm_pose(const Eigen::Vector3f& origin, const Eigen::Matrix3f& axes) const {
  return frame(axes, origin - axes.col(0) * static_cast<float>(params_.palm_depth_m / 2));
}

btTransform Gripper::open_finger_pose(int side, const Eigen::Vector3f& origin,
                                      const Eigen::Matrix3f& axes) const {
  const float sign = side == 0 ? 1.0f : -1.0f;
  const double offset = params_.max_opening_m / 2 + params_.finger_thickness_m / 2;
  const Eigen::Vector3f centre = origin +
                                 axes.col(0) * static_cast<float>(params_.finger_length_m / 2) +
                                 axes.col(1) * sign * static_cast<float>(offset);
  return frame(axes, centre);
}

void Gripper::place_open(const Eigen::Vector3f& origin, const Eigen::Matrix3f& axes,
                         const Eigen::Vector3f& velocity_mps) {
  move_to(origin, axes);
  palm_->setWorldTransform(palm_state_.pose);
  palm_->setInterpolationWorldTransform(palm_state_.pose);
  for (int side = 0; side < 2; ++side) {
    btRigidBody* finger = fingers_[side];
    const btTransform pose = open_finger_pose(side, origin, axes);
    finger->setWorldTransform(pose);
    finger->setInterpolationWorldTransform(pose);
    finger->setLinearVelocity(to_bt(velocity_mps));
    finger->setInterpolationLinearVelocity(to_bt(velocity_mps));
    finger->setAngularVelocity(btVector3(0, 0, 0));
    finger->setInterpolationAngularVelocity(btVector3(0, 0, 0));
  }
}

double Gripper::free_closing_m(std::span<const Clearance> clearances) const {
  // From the fingers' poses: the sliders' positions are only updated by a step.
  const btVector3 across =
      fingers_[0]->getWorldTransform().getOrigin() - fingers_[1]->getWorldTransform().getOrigin();
  const double half_gap =
      (static_cast<double>(across.dot(closing_direction(*palm_, 1))) - params_.finger_thickness_m) /
      2;
  double free = std::max(0.0, half_gap - params_.min_closed_gap_m / 4);
  for (int side = 0; side < 2; ++side) {
    const btTransform start = fingers_[side]->getWorldTransform();
    btTransform end = start;
    end.setOrigin(start.getOrigin() +
                  closing_direction(*palm_, side) * static_cast<btScalar>(half_gap));
    free = std::min(
        free, half_gap * sweep_fraction(world_, finger_half_extents(), start, end, clearances));
  }
  return free;
}

void Gripper::advance_closing(double distance_m) {
  for (int side = 0; side < 2; ++side) {
    btRigidBody* finger = fingers_[side];
    const btVector3 direction = closing_direction(*palm_, side);
    btTransform pose = finger->getWorldTransform();
    pose.setOrigin(pose.getOrigin() + direction * static_cast<btScalar>(distance_m));
    finger->setWorldTransform(pose);
    finger->setInterpolationWorldTransform(pose);
    const btVector3 velocity = direction * static_cast<btScalar>(params_.finger_speed_mps);
    finger->setLinearVelocity(velocity);
    finger->setInterpolationLinearVelocity(velocity);
  }
}

double Gripper::first_contact_fraction(const Eigen::Vector3f& from, const Eigen::Vector3f& to,
                                       const Eigen::Matrix3f& axes,
                                       std::span<const Clearance> clearances) const {
  double nearest = sweep_fraction(world_, palm_half_extents(), palm_pose(from, axes),
                                  palm_pose(to, axes), clearances);
  for (int side = 0; side < 2; ++side)
    nearest = std::min(
        nearest, sweep_fraction(world_, finger_half_extents(), open_finger_pose(side, from, axes),
                                open_finger_pose(side, to, axes), clearances));
  return nearest;
}

Eigen::Vector3d Gripper::palm_half_extents() const {
  return {params_.palm_depth_m / 2, params_.palm_width_m / 2, params_.palm_height_m / 2};
}

Eigen::Vector3d Gripper::finger_half_extents() const {
  return {params_.finger_length_m / 2, params_.finger_thickness_m / 2, params_.finger_width_m / 2};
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
