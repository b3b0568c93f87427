// grasp_attempt.cpp — the scripted grasp: gripper construction, the feasibility checks, and the
// approach / close / lift / shake / hold phases with their outcome.
#include "simulation/grasp_attempt.h"

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>

#include "simulation/bullet_world.h"

namespace graspd {
namespace {

using bullet::from_bt;
using bullet::to_bt;

constexpr double kDeg = M_PI / 180.0;

btTransform frame(const Eigen::Matrix3f& axes, const Eigen::Vector3f& origin) {
  RigidPose p;
  p.rotation = axes;
  p.translation = origin;
  return to_bt(p);
}

// The palm (kinematic) and two fingers (dynamic, on motorised sliders along ±Y_eff).
struct Gripper {
  const PhysicsParams& params;
  bullet::ScriptedMotionState palm_state;
  btRigidBody* palm = nullptr;
  btRigidBody* fingers[2] = {nullptr, nullptr};
  btSliderConstraint* sliders[2] = {nullptr, nullptr};

  explicit Gripper(const PhysicsParams& p) : params(p) {}

  // Palm pose for the gripper origin G (palm front face centre) and effector axes E.
  btTransform palm_pose(const Eigen::Vector3f& origin, const Eigen::Matrix3f& axes) const {
    return frame(axes, origin - axes.col(0) * static_cast<float>(params.palm_size_m.x() / 2));
  }

  void build(bullet::World& world, const Eigen::Vector3f& origin, const Eigen::Matrix3f& axes) {
    const PhysicsParams& p = params;
    palm = world.add_box(p.palm_size_m / 2, 0.0, p.finger_friction, palm_pose(origin, axes),
                         &palm_state);
    const double half_gap = p.max_opening_m / 2, t = p.finger_thickness_m;
    for (int side = 0; side < 2; ++side) {
      const float sign = side == 0 ? 1.0f : -1.0f;
      const Eigen::Vector3f centre = origin +
                                     axes.col(0) * static_cast<float>(p.finger_length_m / 2) +
                                     axes.col(1) * sign * static_cast<float>(half_gap + t / 2);
      fingers[side] = world.add_box({p.finger_length_m / 2, t / 2, p.finger_width_m / 2},
                                    p.finger_mass_kg, p.finger_friction, frame(axes, centre));
      // Slider frames: X along the finger's outward direction (palm-local ±Y).
      const btMatrix3x3 outward = side == 0 ? btMatrix3x3(0, -1, 0, 1, 0, 0, 0, 0, 1)
                                            : btMatrix3x3(0, 1, 0, -1, 0, 0, 0, 0, 1);
      const btTransform in_palm(
          outward,
          btVector3(static_cast<btScalar>(p.palm_size_m.x() / 2 + p.finger_length_m / 2), 0, 0));
      const btTransform in_finger(outward, btVector3(0, 0, 0));
      btSliderConstraint* slider =
          world.add_constraint<btSliderConstraint>(*palm, *fingers[side], in_palm, in_finger, true);
      slider->setLowerLinLimit(static_cast<btScalar>(t / 2));
      slider->setUpperLinLimit(static_cast<btScalar>(half_gap + t / 2));
      slider->setLowerAngLimit(0);
      slider->setUpperAngLimit(0);
      slider->setPoweredLinMotor(true);
      slider->setMaxLinMotorForce(static_cast<btScalar>(p.finger_force_n));
      slider->setTargetLinMotorVelocity(static_cast<btScalar>(p.finger_speed_mps));  // held open
      sliders[side] = slider;
    }
  }

  void move_to(const Eigen::Vector3f& origin, const Eigen::Matrix3f& axes) {
    palm_state.pose = palm_pose(origin, axes);
  }
  void close() {
    for (auto* s : sliders)
      s->setTargetLinMotorVelocity(static_cast<btScalar>(-params.finger_speed_mps));
  }
  [[nodiscard]] double gap_m() const {
    return sliders[0]->getLinearPos() + sliders[1]->getLinearPos() - params.finger_thickness_m;
  }
};

void validate_input(const GraspInput& in, const PhysicsParams& p) {
  auto fail = [](const std::string& what) {
    throw std::invalid_argument("grasp attempt: " + what);
  };
  if (!in.object || in.object->shape.hulls.empty()) fail("no object (or an object without shape)");
  if (!(in.object->mass_kg > 0.0)) fail("the object needs a positive mass");
  if (!in.point.allFinite() || !in.normal.allFinite() || !std::isfinite(in.roll_deg) ||
      !std::isfinite(in.support_height_m))
    fail("non-finite grasp point, normal, roll or support height");
  if (std::fabs(in.normal.norm() - 1.0f) > 1e-3f) fail("the normal must be a unit vector");
  if (!(p.time_step_s > 0.0 && p.time_step_s <= 0.05) || p.solver_iterations < 1 ||
      p.solver_iterations > 1000)
    fail("time step must be in (0, 0.05] s and solver iterations in 1…1000");
  if (!(p.max_opening_m > 0.0) || !(p.finger_force_n > 0.0) || !(p.finger_mass_kg > 0.0) ||
      !(p.finger_length_m > p.grasp_depth_m) || !(p.grasp_depth_m >= p.min_grasp_depth_m) ||
      !(p.min_grasp_depth_m >= 0.0))
    fail(
        "gripper dimensions, mass and force must be positive, with 0 <= minimum grasp depth "
        "<= grasp depth < finger length");
}

// The object's extent along Y_eff within the finger slab at the final pose, by ray casts.
double width_between_fingers(const btRigidBody& object, const Eigen::Vector3f& origin,
                             const Eigen::Matrix3f& axes, const PhysicsParams& p) {
  double widest = 0.0;
  const float reach = 0.5f;
  for (int i = 1; i <= 4; ++i)
    for (int j = -1; j <= 1; ++j) {
      const Eigen::Vector3f centre = origin +
                                     axes.col(0) * static_cast<float>(p.finger_length_m * i / 4) +
                                     axes.col(2) * static_cast<float>(j * p.finger_width_m / 2);
      double ends[2];
      bool hit = true;
      for (int side = 0; side < 2; ++side) {
        const float sign = side == 0 ? 1.0f : -1.0f;
        const btVector3 from = to_bt(Eigen::Vector3f(centre + axes.col(1) * (sign * reach)));
        const btVector3 to = to_bt(Eigen::Vector3f(centre - axes.col(1) * (sign * reach)));
        btCollisionWorld::ClosestRayResultCallback cb(from, to);
        btCollisionWorld::rayTestSingle(btTransform(btQuaternion::getIdentity(), from),
                                        btTransform(btQuaternion::getIdentity(), to),
                                        const_cast<btRigidBody*>(&object),
                                        object.getCollisionShape(), object.getWorldTransform(), cb);
        if (!cb.hasHit()) {
          hit = false;
          break;
        }
        ends[side] = double(reach) * (1.0 - 2.0 * cb.m_closestHitFraction) * sign;
      }
      if (hit) widest = std::max(widest, ends[0] - ends[1]);
    }
  return widest;
}

}  // namespace

const char* to_string(GraspOutcome outcome) {
  switch (outcome) {
    case GraspOutcome::success:
      return "success";
    case GraspOutcome::failed:
      return "failed";
    case GraspOutcome::unfeasible:
      return "unfeasible";
  }
  return "unknown";
}

const char* to_string(GraspReason reason) {
  switch (reason) {
    case GraspReason::none:
      return "none";
    case GraspReason::nothing_grasped:
      return "nothing_grasped";
    case GraspReason::slipped_on_lift:
      return "slipped_on_lift";
    case GraspReason::dropped_on_shake:
      return "dropped_on_shake";
    case GraspReason::pre_grasp_in_collision:
      return "pre_grasp_in_collision";
    case GraspReason::approach_blocked:
      return "approach_blocked";
    case GraspReason::approach_from_below:
      return "approach_from_below";
    case GraspReason::wider_than_opening:
      return "wider_than_opening";
  }
  return "unknown";
}

Eigen::Matrix3f effector_axes(const Eigen::Vector3f& normal, double roll_deg) {
  const Eigen::Vector3f x = -normal.normalized();
  Eigen::Vector3f up = Eigen::Vector3f::UnitZ() - x.dot(Eigen::Vector3f::UnitZ()) * x;
  if (up.norm() < 1e-3f) up = Eigen::Vector3f::UnitX() - x.dot(Eigen::Vector3f::UnitX()) * x;
  const Eigen::Vector3f z0 = up.normalized();
  const Eigen::Vector3f y0 = z0.cross(x);  // right-handed: X × Y = Z
  const Eigen::AngleAxisf roll(static_cast<float>(roll_deg * kDeg), x);
  Eigen::Matrix3f axes;
  axes.col(0) = x;
  axes.col(1) = roll * y0;
  axes.col(2) = roll * z0;
  return axes;
}

RigidPose settle_object(const SimulatedObject& object, const RigidPose& pose,
                        double support_height_m, const PhysicsParams& params) {
  bullet::World world(params.gravity_mps2, params.solver_iterations);
  world.add_support(support_height_m, params.support_friction);
  btTransform principal;
  btRigidBody* body =
      world.add_object(object.shape, object.mass_kg, object.friction, pose, principal);
  const int steps = static_cast<int>(std::ceil(params.settle_time_s / params.time_step_s));
  int still = 0;
  for (int s = 0; s < steps && still < 24; ++s) {
    world.step(params.time_step_s);
    const bool at_rest =
        body->getLinearVelocity().length() < 0.005 && body->getAngularVelocity().length() < 0.05;
    still = at_rest ? still + 1 : 0;
  }
  return bullet::from_bt(body->getWorldTransform() * principal.inverse());
}

GraspRecord run_grasp_attempt(const GraspInput& in, const PhysicsParams& p) {
  validate_input(in, p);
  GraspRecord record;
  record.object = in.object->name;
  record.object_pose = in.object_pose;
  record.point = in.point;
  record.normal = in.normal;
  record.roll_deg = in.roll_deg;
  record.physics = p;
  auto finish = [&](GraspOutcome outcome, GraspReason reason) {
    record.outcome = outcome;
    record.reason = reason;
    return record;
  };

  const Eigen::Matrix3f axes = effector_axes(in.normal, in.roll_deg);
  const Eigen::Vector3f approach = axes.col(0);
  const auto finger = static_cast<float>(p.finger_length_m);
  // Gripper origin (palm front face) at the end of the approach and before it.
  const Eigen::Vector3f grasp_origin =
      in.point + approach * static_cast<float>(p.grasp_depth_m - p.finger_length_m);
  const float travel = static_cast<float>(p.pre_grasp_clearance_m + p.grasp_depth_m);
  const Eigen::Vector3f pre_origin = grasp_origin - approach * travel;

  // Below the support: the palm would start under the table top.
  const Eigen::Vector3f pre_palm =
      pre_origin - approach * static_cast<float>(p.palm_size_m.x() / 2);
  if (pre_palm.z() < in.support_height_m ||
      (pre_origin + approach * finger).z() < in.support_height_m)
    return finish(GraspOutcome::unfeasible, GraspReason::approach_from_below);

  bullet::World world(p.gravity_mps2, p.solver_iterations);
  btRigidBody* support = world.add_support(in.support_height_m, p.support_friction);
  btTransform principal;
  btRigidBody* object = world.add_object(in.object->shape, in.object->mass_kg, in.object->friction,
                                         in.object_pose, principal);
  if (width_between_fingers(*object, grasp_origin, axes, p) > p.max_opening_m)
    return finish(GraspOutcome::unfeasible, GraspReason::wider_than_opening);

  Gripper gripper(p);
  gripper.build(world, pre_origin, axes);
  world.dynamics().performDiscreteCollisionDetection();
  const btRigidBody* parts[3] = {gripper.palm, gripper.fingers[0], gripper.fingers[1]};
  for (const btRigidBody* part : parts)
    if (world.touching(part, object, 0.0) || world.touching(part, support, 0.0))
      return finish(GraspOutcome::unfeasible, GraspReason::pre_grasp_in_collision);

  const double dt = p.time_step_s;
  // Approach along X_eff at constant speed until the fingertips are grasp_depth_m past the
  // point or contact stops it: the palm meeting the object or anything meeting the support.
  // Stopped before the fingertips are min_grasp_depth_m past the point, the grasp cannot be
  // executed (fingers brushing the object on the way are allowed).
  const int approach_steps =
      std::max(1, static_cast<int>(std::ceil(travel / p.approach_speed_mps / dt)));
  Eigen::Vector3f origin = grasp_origin;
  for (int s = 1; s <= approach_steps; ++s) {
    const float done = travel * static_cast<float>(s) / static_cast<float>(approach_steps);
    gripper.move_to(pre_origin + approach * done, axes);
    world.step(dt);
    const bool on_support = world.touching(gripper.palm, support) ||
                            world.touching(gripper.fingers[0], support) ||
                            world.touching(gripper.fingers[1], support);
    if (on_support || world.touching(gripper.palm, object)) {
      // Back off from the table so the fingers do not drag on it while closing.
      const float stop = done - (on_support ? static_cast<float>(p.support_backoff_m) : 0.0f);
      if (stop - static_cast<float>(p.pre_grasp_clearance_m) <
          static_cast<float>(p.min_grasp_depth_m))
        return finish(GraspOutcome::unfeasible, GraspReason::approach_blocked);
      origin = pre_origin + approach * stop;
      gripper.move_to(origin, axes);
      for (int b = 0; b < 12; ++b) world.step(dt);
      break;
    }
  }
  record.grasp_depth_m = (origin - in.point).dot(approach) + static_cast<float>(p.finger_length_m);

  gripper.close();
  for (int s = 0; s < static_cast<int>(std::ceil(p.close_time_s / dt)); ++s) world.step(dt);
  auto held = [&] {
    return world.touching(gripper.fingers[0], object) && world.touching(gripper.fingers[1], object);
  };
  if (gripper.gap_m() < 0.002 || !held())
    return finish(GraspOutcome::failed, GraspReason::nothing_grasped);

  const float start_z = object->getCenterOfMassPosition().z();
  const int lift_steps =
      std::max(1, static_cast<int>(std::ceil(p.lift_height_m / p.lift_speed_mps / dt)));
  const Eigen::Vector3f closed_origin = origin;
  for (int s = 1; s <= lift_steps + static_cast<int>(0.2 / dt); ++s) {
    const float rise = static_cast<float>(p.lift_height_m) *
                       std::min(1.0f, static_cast<float>(s) / static_cast<float>(lift_steps));
    origin = closed_origin + Eigen::Vector3f::UnitZ() * rise;
    gripper.move_to(origin, axes);
    world.step(dt);
  }
  record.lifted_m = object->getCenterOfMassPosition().z() - start_z;
  auto lifted = [&] {
    return object->getCenterOfMassPosition().z() - start_z > 0.5 * p.lift_height_m && held();
  };
  if (!lifted()) return finish(GraspOutcome::failed, GraspReason::slipped_on_lift);

  // Shake: rotate the gripper about Z_eff through the point between the fingertips.
  const Eigen::Vector3f pivot =
      origin + approach * static_cast<float>(p.finger_length_m - record.grasp_depth_m);
  const int shake_steps = static_cast<int>(std::ceil(p.shake_time_s / dt));
  for (int s = 1; s <= shake_steps; ++s) {
    const double angle =
        p.shake_amplitude_deg * kDeg * std::sin(2.0 * M_PI * p.shake_frequency_hz * s * dt);
    const Eigen::Matrix3f turn =
        Eigen::AngleAxisf(static_cast<float>(angle), axes.col(2)).toRotationMatrix();
    gripper.move_to(pivot + turn * (origin - pivot), turn * axes);
    world.step(dt);
  }
  if (!lifted()) return finish(GraspOutcome::failed, GraspReason::dropped_on_shake);
  gripper.move_to(origin, axes);
  for (int s = 0; s < static_cast<int>(std::ceil(p.hold_time_s / dt)); ++s) world.step(dt);
  if (!lifted()) return finish(GraspOutcome::failed, GraspReason::dropped_on_shake);
  return finish(GraspOutcome::success, GraspReason::none);
}

}  // namespace graspd
