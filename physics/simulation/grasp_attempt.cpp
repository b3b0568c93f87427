// grasp_attempt.cpp — the scripted grasp: placement checks, then the approach / close / lift /
// reorient / hold (/ shake) phases with their outcome (their names: grasp_outcome_names.cpp).
#include "physics/simulation/grasp_attempt.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "core/geometry/angles.h"
#include "physics/simulation/bullet_world.h"
#include "physics/simulation/gripper.h"
#include "physics/simulation/object_on_support.h"

namespace graspd {
namespace {

using bullet::from_bt;
using bullet::Gripper;
using bullet::to_bt;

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
  try {
    validate(p);
  } catch (const std::invalid_argument& e) {
    fail(e.what());
  }
}

int steps_for(double seconds, double dt) {
  return static_cast<int>(std::ceil(seconds / dt));
}

// The object's extent along Y_eff within the finger slab at the final pose: the span between
// the outermost surface points that rays along ±Y_eff meet on either side. The two extremes may
// lie on different rays (a cylinder seen by tilted pads is wider than any one chord), so this is
// what two parallel pads would have to straddle.
double width_between_fingers(const btRigidBody& object, const Eigen::Vector3f& origin,
                             const Eigen::Matrix3f& axes, const PhysicsParams& p) {
  const float reach = 0.5f;
  double highest = -reach;  // along +Y_eff, the object's far side as the +Y finger sees it
  double lowest = reach;
  for (int i = 1; i <= 4; ++i)
    for (int j = -2; j <= 2; ++j) {
      const Eigen::Vector3f centre = origin +
                                     axes.col(0) * static_cast<float>(p.finger_length_m * i / 4) +
                                     axes.col(2) * static_cast<float>(j * p.finger_width_m / 4);
      for (int side = 0; side < 2; ++side) {
        const float sign = side == 0 ? 1.0f : -1.0f;
        const btVector3 from = to_bt(Eigen::Vector3f(centre + axes.col(1) * (sign * reach)));
        const btVector3 to = to_bt(Eigen::Vector3f(centre - axes.col(1) * (sign * reach)));
        btCollisionWorld::ClosestRayResultCallback cb(from, to);
        btCollisionWorld::rayTestSingle(btTransform(btQuaternion::getIdentity(), from),
                                        btTransform(btQuaternion::getIdentity(), to),
                                        const_cast<btRigidBody*>(&object),
                                        object.getCollisionShape(), object.getWorldTransform(), cb);
        if (!cb.hasHit()) continue;
        const double at = double(reach) * (1.0 - 2.0 * cb.m_closestHitFraction) * sign;
        if (side == 0)
          highest = std::max(highest, at);
        else
          lowest = std::min(lowest, at);
      }
    }
  return highest > lowest ? highest - lowest : 0.0;
}

// The rotation that turns the approach axis to world +Z: about approach × Z, or, for a
// gripper pointing straight down, about world Y (toward the robot, which stands on −X).
Eigen::AngleAxisf upward_turn(const Eigen::Vector3f& approach) {
  const Eigen::Vector3f up = Eigen::Vector3f::UnitZ();
  const float angle = std::acos(std::clamp(approach.dot(up), -1.0f, 1.0f));
  Eigen::Vector3f axis = approach.cross(up);
  if (axis.norm() < 1e-4f) axis = Eigen::Vector3f::UnitY();
  return {angle, axis.normalized()};
}

// The way from the lifted grip to the evaluation pose: the point between the fingertips
// (`pivot`) is carried up to the carry height (at the lift speed) while the gripper turns to
// point upwards about it (when `reorient`), in `steps` time steps.
struct CarryMotion {
  Eigen::Vector3f start_origin, pivot;
  Eigen::AngleAxisf turn;
  float rise = 0.0f;
  int steps = 0;
  // The gripper's origin and axes a fraction `done` (0…1) of the way.
  void at(float done, const Eigen::Matrix3f& axes, Eigen::Vector3f& origin,
          Eigen::Matrix3f& current) const {
    const Eigen::Matrix3f partial =
        Eigen::AngleAxisf(turn.angle() * done, turn.axis()).toRotationMatrix();
    current = partial * axes;
    origin = pivot + Eigen::Vector3f::UnitZ() * (rise * done) + partial * (start_origin - pivot);
  }
};

CarryMotion carry_motion(const Eigen::Vector3f& lifted_origin, const Eigen::Matrix3f& axes,
                         double grasp_depth_m, const GraspInput& in, const PhysicsParams& p) {
  CarryMotion m;
  m.start_origin = lifted_origin;
  m.pivot = lifted_origin + axes.col(0) * static_cast<float>(p.finger_length_m - grasp_depth_m);
  m.turn =
      p.reorient ? upward_turn(axes.col(0)) : Eigen::AngleAxisf(0.0f, Eigen::Vector3f::UnitZ());
  m.rise = std::max(0.0f, static_cast<float>(in.support_height_m + p.carry_height_m) - m.pivot.z());
  m.steps = std::max(
      steps_for(m.turn.angle() / (p.reorient_speed_dps * kRadiansPerDegree), p.time_step_s),
      steps_for(m.rise / p.lift_speed_mps, p.time_step_s));
  return m;
}

}  // namespace

Eigen::Matrix3f effector_axes(const Eigen::Vector3f& normal, double roll_deg) {
  const Eigen::Vector3f x = -normal.normalized();
  Eigen::Vector3f up = Eigen::Vector3f::UnitZ() - x.dot(Eigen::Vector3f::UnitZ()) * x;
  if (up.norm() < 1e-3f) up = Eigen::Vector3f::UnitX() - x.dot(Eigen::Vector3f::UnitX()) * x;
  const Eigen::Vector3f z0 = up.normalized();
  const Eigen::Vector3f y0 = z0.cross(x);  // right-handed: X × Y = Z
  const Eigen::AngleAxisf roll(static_cast<float>(roll_deg * kRadiansPerDegree), x);
  Eigen::Matrix3f axes;
  axes.col(0) = x;
  axes.col(1) = roll * y0;
  axes.col(2) = roll * z0;
  return axes;
}

RigidPose settle_object(const SimulatedObject& object, const RigidPose& pose,
                        double support_height_m, const PhysicsParams& params) {
  bullet::ObjectOnSupport scene(object, pose, support_height_m, params);
  const btRigidBody* body = scene.body;
  const int steps = steps_for(params.settle_time_s, params.time_step_s);
  const int still_steps = std::max(1, steps_for(0.1, params.time_step_s));
  int still = 0;
  for (int s = 0; s < steps && still < still_steps; ++s) {
    scene.world.step(params.time_step_s);
    const bool at_rest = body->getLinearVelocity().length() < params.settle_speed_mps &&
                         body->getAngularVelocity().length() < params.settle_spin_radps;
    still = at_rest ? still + 1 : 0;
  }
  return scene.pose();
}

namespace {

// One attempt's script, phase by phase. Each phase either hands on to the next or ends the
// attempt with its record (std::optional holds it). The world is built only once the gripper
// can be placed, so an unfeasible attempt costs no Bullet world.
class GraspTrial {
 public:
  GraspTrial(const GraspInput& in, const PhysicsParams& p)
      : in_(in),
        p_(p),
        dt_(p.time_step_s),
        axes_(effector_axes(in.normal, in.roll_deg)),
        approach_(axes_.col(0)),
        finger_(static_cast<float>(p.finger_length_m)),
        // Gripper origin (palm front face) at the end of the approach and before it.
        grasp_origin_(in.point +
                      approach_ * static_cast<float>(p.grasp_depth_m - p.finger_length_m)),
        travel_(static_cast<float>(p.pre_grasp_clearance_m + p.grasp_depth_m)),
        pre_origin_(grasp_origin_ - approach_ * travel_),
        origin_(grasp_origin_),
        grasp_fix_(p.success_model == SuccessModel::grasp_fix),
        lift_rise_(Eigen::Vector3f::UnitZ() * static_cast<float>(p.lift_height_m)),
        record_(planned_record(in, p)) {}

  GraspRecord run() {
    if (const auto refused = placement_refusal()) return finish(GraspOutcome::unfeasible, *refused);
    build_scene();
    world_->dynamics().performDiscreteCollisionDetection();
    if (gripper_->touches(object_, 0.0) || gripper_->touches(support_, 0.0))
      return finish(GraspOutcome::unfeasible, GraspReason::pre_grasp_in_collision);
    approach();
    if (auto ended = close()) return *ended;
    if (auto ended = lift()) return *ended;
    if (auto ended = carry_and_hold()) return *ended;
    if (p_.shake)
      if (auto ended = shake()) return *ended;
    return finish(GraspOutcome::success, GraspReason::none);
  }

 private:
  GraspRecord finish(GraspOutcome outcome, GraspReason reason) {
    // Bullet says nothing when its solve goes non-finite (a row divided by zero: the locked
    // fingers' rolling friction on the table did, before World::lock_rotation dropped it).
    // What such an attempt did is no label, so it is kept out of the executed ones.
    // (gripper_ is built after object_: with it, both are there.)
    if (gripper_ && !simulation_finite()) {
      outcome = GraspOutcome::unfeasible;
      reason = GraspReason::simulation_diverged;
      // What was measured from the bodies, NaN included, would not survive a record's JSON.
      for (double* measured : {&record_.grasp_depth_m, &record_.object_width_m, &record_.lifted_m})
        if (!std::isfinite(*measured)) *measured = 0.0;
    }
    record_.outcome = outcome;
    record_.reason = reason;
    return record_;
  }

  bool simulation_finite() const {
    const auto finite = [](const btRigidBody* body) {
      const btTransform& pose = body->getWorldTransform();
      // A NaN or an infinity in any term leaves the sum non-finite.
      btScalar sum = 0;
      for (const btVector3& v :
           {pose.getOrigin(), pose.getBasis()[0], pose.getBasis()[1], pose.getBasis()[2],
            body->getLinearVelocity(), body->getAngularVelocity()})
        sum += v.x() + v.y() + v.z();
      return std::isfinite(sum);
    };
    return finite(object_) && finite(gripper_->finger(0)) && finite(gripper_->finger(1));
  }

  // Placement: below the support, out of reach.
  std::optional<GraspReason> placement_refusal() const {
    const Eigen::Vector3f pre_palm =
        pre_origin_ - approach_ * static_cast<float>(p_.palm_depth_m / 2);
    if (pre_palm.z() < in_.support_height_m ||
        (pre_origin_ + approach_ * finger_).z() < in_.support_height_m)
      return GraspReason::approach_from_below;
    if (p_.reach_check) {
      const Eigen::Vector3f shoulder =
          in_.object_pose.translation + Eigen::Vector3f(static_cast<float>(p_.shoulder_x_m),
                                                        static_cast<float>(p_.shoulder_y_m), 0.0f);
      const Eigen::Vector3f shoulder_at(
          shoulder.x(), shoulder.y(),
          static_cast<float>(in_.support_height_m + p_.shoulder_height_m));
      const Eigen::Vector3f wrist =
          pre_origin_ + approach_ * (finger_ - static_cast<float>(p_.wrist_offset_m));
      if ((wrist - shoulder_at).norm() > p_.reach_m) return GraspReason::out_of_reach;
    }
    return std::nullopt;
  }

  void build_scene() {
    world_.emplace(p_.gravity_mps2, p_.solver_iterations, p_.solver_residual_threshold);
    support_ = world_->add_support(in_.support_height_m, p_.support_friction);
    btTransform principal;
    object_ = world_->add_object(
        in_.object->shape, in_.object->mass_kg, in_.object->friction, in_.object_pose, principal,
        in_.object->mass_properties ? &*in_.object->mass_properties : nullptr);
    record_.object_width_m = width_between_fingers(*object_, grasp_origin_, axes_, p_);
    gripper_.emplace(*world_, p_, pre_origin_, axes_);
  }

  // What the skipped free motion must stay clear of: the object by free_motion_margin_m, so
  // that it has some steps to settle in this new world before the gripper reaches it; the
  // support, static and flat, by a little (a contact acts only within about a step's travel).
  std::array<bullet::Clearance, 2> free_clearances() const {
    constexpr double kSupportMargin_m = 0.002;
    return {{{object_, p_.free_motion_margin_m},
             {support_, std::min(kSupportMargin_m, p_.free_motion_margin_m)}}};
  }

  // Along X_eff at constant speed until the fingertips are grasp_depth_m past the point, or
  // contact stops it: the palm meeting the object, a fingertip meeting it head-on, or anything
  // meeting the support. The fingers close wherever it stopped.
  void approach() {
    const int approach_steps = std::max(1, steps_for(travel_ / p_.approach_speed_mps, dt_));
    int first = 1;
    if (p_.skip_free_motion) {
      const double free =
          gripper_->first_contact_fraction(pre_origin_, grasp_origin_, axes_, free_clearances());
      first = std::max(1, static_cast<int>(std::floor(free * approach_steps)));
      if (first > 1) {
        const float done =
            travel_ * static_cast<float>(first - 1) / static_cast<float>(approach_steps);
        gripper_->place_open(pre_origin_ + approach_ * done, axes_,
                             approach_ * static_cast<float>(travel_ / (approach_steps * dt_)));
      }
    }
    for (int s = first; s <= approach_steps; ++s) {
      const float done = travel_ * static_cast<float>(s) / static_cast<float>(approach_steps);
      gripper_->move_to(pre_origin_ + approach_ * done, axes_);
      world_->step(dt_);
      const bool on_support = gripper_->touches(support_);
      ApproachStop stop = ApproachStop::full_depth;
      if (on_support)
        stop = ApproachStop::support_contact;
      else if (world_->touching(gripper_->palm(), object_))
        stop = ApproachStop::palm_contact;
      else if (gripper_->finger_blocked(object_, approach_, p_.finger_blocked_cos))
        stop = ApproachStop::finger_blocked;
      if (stop == ApproachStop::full_depth) continue;
      record_.approach_stop = stop;
      // Back off: from the table so the fingers do not drag on it while closing, from the
      // object so the close does not start pressed into it by a step's travel.
      const double backoff_m = on_support ? p_.support_backoff_m : p_.object_backoff_m;
      const float at = std::max(0.0f, done - static_cast<float>(backoff_m));
      origin_ = pre_origin_ + approach_ * at;
      gripper_->move_to(origin_, axes_);
      for (int b = 0; b < steps_for(p_.stop_settle_s, dt_); ++b) world_->step(dt_);
      break;
    }
    record_.grasp_depth_m = (origin_ - in_.point).dot(approach_) + finger_;
  }

  // The grasp-fix model attaches the object once both fingers have pressed on it from opposite
  // sides for grasp_fix_time_s; it keeps watching through the lift. Like the Gazebo plug-in's
  // grip count, the time is a leaky count: a step in opposing contact adds dt, a step without
  // takes dt away. A contact point that drops out for one step (they come and go as a finger
  // slides over a hull's edges) then delays the fix instead of restarting it, so whether it
  // happens depends less on how many steps the close takes (halving the time step flipped 6.3%
  // of the scaled set's labels with a count that restarted, 4.9% with this one).
  void step_and_watch() {
    world_->step(dt_);
    if (!grasp_fix_) return;  // (after attaching, the script ends: finish_welded)
    const bool opposing =
        gripper_->pinches_from_opposite_sides(object_, p_.grasp_fix_min_angle_deg);
    opposing_s_ = opposing ? opposing_s_ + dt_ : std::max(0.0, opposing_s_ - dt_);
    if (opposing && opposing_s_ >= p_.grasp_fix_time_s - 1e-9) gripper_->attach(object_);
  }

  // Once attached, the object moves rigidly with the palm, and its being held is certain: the
  // only thing the rest of the script can still decide is whether the object, carried where
  // the weld takes it, is off the support at the evaluation pose (held()). That is decided
  // here at once, without simulating the remaining steps (most of a successful attempt's).
  GraspRecord finish_welded(const Eigen::Vector3f& lifted_origin, double lifted_m) {
    record_.attached = true;
    record_.lifted_m = lifted_m;
    Eigen::Vector3f at;
    Eigen::Matrix3f axes_at;
    carry_motion(lifted_origin, axes_, record_.grasp_depth_m, in_, p_).at(1.0f, axes_, at, axes_at);
    object_->setWorldTransform(gripper_->welded_object_pose(at, axes_at));
    if (world_->within(object_, support_, 0.001))
      return finish(GraspOutcome::failed, GraspReason::dropped_on_reorient);
    return finish(GraspOutcome::success, GraspReason::none);
  }

  // Fingers that have closed past the object hold nothing, and they stay closed (their motor
  // drives them shut), so the final check is already decided: from the close on, simulating
  // stops there. The label is the same as after the full script; lifted_m is then measured at
  // that moment.
  bool fingers_shut() { return gripper_->gap_m() < p_.min_closed_gap_m; }

  // "Still held", as the authors' camera check judged it: the object is still at the gripper
  // (within hold_tolerance_m of a finger or the palm) and the fingers have not closed past it.
  // An object that pivots in the grip is still held. After the lift a part may still rest on
  // the table (the carry lifts it clear); from the evaluation pose on, it must not. (A welded
  // object never gets here: finish_welded decides it.)
  bool at_gripper() {
    return !fingers_shut() && (world_->within(gripper_->finger(0), object_, p_.hold_tolerance_m) ||
                               world_->within(gripper_->finger(1), object_, p_.hold_tolerance_m) ||
                               world_->within(gripper_->palm(), object_, p_.hold_tolerance_m));
  }
  bool held() { return at_gripper() && !world_->within(object_, support_, 0.001); }

  std::optional<GraspRecord> close() {
    gripper_->close();
    int first = 0;  // the close's first simulated step
    // Only an object at rest stays where it is while the fingers travel: one the approach has
    // pushed (a palm contact, a finger brushing it) is simulated through the whole close.
    const bool object_at_rest = object_->getLinearVelocity().length() < p_.settle_speed_mps &&
                                object_->getAngularVelocity().length() < p_.settle_spin_radps;
    if (p_.skip_free_motion && object_at_rest) {
      const double step_m = p_.finger_speed_mps * dt_;
      first = std::min(
          steps_for(p_.close_time_s, dt_),
          static_cast<int>(std::floor(gripper_->free_closing_m(free_clearances()) / step_m)));
      if (first > 0) gripper_->advance_closing(first * step_m);
    }
    for (int s = first; s < steps_for(p_.close_time_s, dt_) && !gripper_->attached(); ++s) {
      step_and_watch();
      if (fingers_shut()) break;
    }
    if (gripper_->attached()) return finish_welded(origin_ + lift_rise_, p_.lift_height_m);
    if (fingers_shut() || !gripper_->pinches(object_))
      return finish(GraspOutcome::failed, GraspReason::nothing_grasped);
    return std::nullopt;
  }

  std::optional<GraspRecord> lift() {
    const float start_z = object_->getCenterOfMassPosition().z();
    const int lift_steps = std::max(1, steps_for(p_.lift_height_m / p_.lift_speed_mps, dt_));
    const Eigen::Vector3f closed_origin = origin_;
    for (int s = 1; s <= lift_steps + steps_for(p_.lift_tail_s, dt_); ++s) {
      const float rise = static_cast<float>(p_.lift_height_m) *
                         std::min(1.0f, static_cast<float>(s) / static_cast<float>(lift_steps));
      origin_ = closed_origin + Eigen::Vector3f::UnitZ() * rise;
      gripper_->move_to(origin_, axes_);
      step_and_watch();
      if (gripper_->attached())
        return finish_welded(closed_origin + lift_rise_, object_->getCenterOfMassPosition().z() -
                                                             start_z + p_.lift_height_m - rise);
      if (fingers_shut()) break;
    }
    record_.lifted_m = object_->getCenterOfMassPosition().z() - start_z;
    if (!at_gripper()) return finish(GraspOutcome::failed, GraspReason::slipped_on_lift);
    return std::nullopt;
  }

  // Move to the evaluation pose (CarryMotion), then hold.
  std::optional<GraspRecord> carry_and_hold() {
    const CarryMotion carry = carry_motion(origin_, axes_, record_.grasp_depth_m, in_, p_);
    current_ = axes_;
    for (int s = 1; s <= carry.steps; ++s) {
      carry.at(static_cast<float>(s) / static_cast<float>(carry.steps), axes_, origin_, current_);
      gripper_->move_to(origin_, current_);
      world_->step(dt_);
      if (fingers_shut()) return finish(GraspOutcome::failed, GraspReason::dropped_on_reorient);
    }
    for (int s = 0; s < steps_for(p_.hold_time_s, dt_); ++s) {
      world_->step(dt_);
      if (fingers_shut()) return finish(GraspOutcome::failed, GraspReason::dropped_on_reorient);
    }
    if (!held()) return finish(GraspOutcome::failed, GraspReason::dropped_on_reorient);
    return std::nullopt;
  }

  // Rotate about Z_eff through the point between the fingertips, then hold again.
  std::optional<GraspRecord> shake() {
    const Eigen::Vector3f centre =
        origin_ + current_.col(0) * static_cast<float>(p_.finger_length_m - record_.grasp_depth_m);
    for (int s = 1; s <= steps_for(p_.shake_time_s, dt_); ++s) {
      const double angle = p_.shake_amplitude_deg * kRadiansPerDegree *
                           std::sin(2.0 * M_PI * p_.shake_frequency_hz * s * dt_);
      const Eigen::Matrix3f swing =
          Eigen::AngleAxisf(static_cast<float>(angle), current_.col(2)).toRotationMatrix();
      gripper_->move_to(centre + swing * (origin_ - centre), swing * current_);
      world_->step(dt_);
      if (fingers_shut()) return finish(GraspOutcome::failed, GraspReason::dropped_on_shake);
    }
    gripper_->move_to(origin_, current_);
    for (int s = 0; s < steps_for(p_.hold_time_s, dt_); ++s) {
      world_->step(dt_);
      if (fingers_shut()) return finish(GraspOutcome::failed, GraspReason::dropped_on_shake);
    }
    if (!held()) return finish(GraspOutcome::failed, GraspReason::dropped_on_shake);
    return std::nullopt;
  }

  const GraspInput& in_;
  const PhysicsParams& p_;
  const double dt_;
  const Eigen::Matrix3f axes_;  // the effector frame at the grasp: approach, closing, Z_eff
  const Eigen::Vector3f approach_;
  const float finger_;
  const Eigen::Vector3f grasp_origin_;
  const float travel_;
  const Eigen::Vector3f pre_origin_;
  Eigen::Vector3f origin_;   // the gripper's origin now
  Eigen::Matrix3f current_;  // its axes from the carry on
  const bool grasp_fix_;
  const Eigen::Vector3f lift_rise_;
  double opposing_s_ = 0.0;  // the grasp-fix model's leaky count of opposing contact
  GraspRecord record_;
  std::optional<bullet::World> world_;
  btRigidBody* support_ = nullptr;
  btRigidBody* object_ = nullptr;
  std::optional<Gripper> gripper_;
};

}  // namespace

GraspRecord planned_record(const GraspInput& in, const PhysicsParams& p) {
  GraspRecord record;
  record.object = in.object->name;
  record.object_pose = in.object_pose;
  record.point = in.point;
  record.normal = in.normal;
  record.roll_deg = in.roll_deg;
  record.grasp_point = in.grasp_point;
  record.cloud_index = in.cloud_index;
  record.physics = p;
  return record;
}

GraspRecord run_grasp_attempt(const GraspInput& in, const PhysicsParams& p) {
  validate_input(in, p);
  return GraspTrial(in, p).run();
}

}  // namespace graspd
