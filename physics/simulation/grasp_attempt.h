// grasp_attempt.h — one simulated grasp (paper Section 6.1): pre-grasp along the surface
// normal, approach, close, lift, reorientation to point upwards, hold (optionally a shake), and
// the recorded outcome.
//
// As in the authors' experiment, an attempt is unfeasible only when the gripper cannot be
// placed: its pre-grasp pose collides with the object or the support, it would start below the
// support, or (optional) the wrist is out of a PR2-like arm's reach. Everything else is
// executed: an approach that meets the object closes where it stopped, and a candidate wider
// than the opening is tried, and fails. Success is judged as the authors' evaluation did: after
// the lift the gripper is carried up to an evaluation pose, turned to point upwards (approach
// axis +Z), and holds; the object must still be at the gripper (within hold_tolerance_m of a
// finger or the palm, fingers not closed past it; pivoting in the grip is allowed, as their
// camera check allowed it) and off the support (success_model hold), or, with the grasp-fix
// model, attached once both fingers pressed from opposite sides (physics_params.h).
//
// Once the grasp fix has welded the object, the rest of the script is decided without stepping
// through it, as nothing in it can change the outcome but where the object ends: it is placed
// where the weld carries it at the evaluation pose, and must be off the support there.
//
// Effector frame (paper Fig. 3): X_eff = −n is the approach axis, the fingers close along
// Y_eff, Z_eff = X_eff × Y_eff. At roll 0, Z_eff is the world up axis projected onto the plane
// ⟂ n (world +X when n is vertical); a roll α turns Y_eff and Z_eff right-handedly about X_eff.
// DCH's effector frame uses the same Z_eff, so band 0 runs along Z_eff and the closing
// direction is the band at 90°.
//
// Units: metres, kilograms, seconds, newtons; angles in degrees where named. Each attempt
// builds a fresh Bullet world (Debian's Bullet is not thread-safe: never share a world), so
// attempts run in parallel on different threads and the same inputs give bit-identical records.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "physics/objects/convex_decomposition.h"
#include "physics/objects/gazebo_model.h"
#include "physics/simulation/physics_params.h"

namespace graspd {

enum class GraspOutcome { success, failed, unfeasible };
enum class GraspReason {
  none,                    // success
  nothing_grasped,         // failed: the fingers closed without holding the object
  slipped_on_lift,         // failed: no longer at the gripper after the lift
  dropped_on_reorient,     // failed: lost on the way to the evaluation pose or in the hold
  dropped_on_shake,        // failed: lost in the optional shake
  pre_grasp_in_collision,  // unfeasible: the gripper's pre-grasp pose overlaps object or support
  approach_from_below,     // unfeasible: the gripper would start under the support surface
  out_of_reach,            // unfeasible: the wrist is out of the arm's reach (reach_check)
  simulation_diverged,     // unfeasible: the object or a finger ended with a non-finite state
};
// The last GraspReason: whoever reads reasons back by name goes through none … this. A new
// reason goes before it, or takes its place here.
constexpr GraspReason kLastGraspReason = GraspReason::simulation_diverged;
// Why the approach ended.
enum class ApproachStop { full_depth, palm_contact, finger_blocked, support_contact };
const char* to_string(GraspOutcome outcome);
const char* to_string(GraspReason reason);
const char* to_string(ApproachStop stop);

// A rigid object ready for simulation: convex pieces in the model frame, mass, friction.
struct SimulatedObject {
  std::string name;
  ConvexDecomposition shape;
  double mass_kg = 0.5;
  double friction = 1.0;
  // The file's centre of mass and inertia (a URDF's); absent: from the pieces, mass spread by
  // their volume.
  std::optional<MassProperties> mass_properties;
};

struct GraspInput {
  std::shared_ptr<const SimulatedObject> object;
  RigidPose object_pose;          // model frame → world, the settled pose
  double support_height_m = 0.0;  // top of the support surface (a large static box)
  Eigen::Vector3f point;          // grasp point on the object's surface, world frame
  Eigen::Vector3f normal;         // outward surface normal there, unit
  double roll_deg = 0.0;
  int grasp_point = 0;            // its index among its pose's grasp points (recorded)
  std::uint32_t cloud_index = 0;  // the sensed cloud point nearest it (recorded)
};

struct GraspRecord {
  std::string object;
  RigidPose object_pose;
  Eigen::Vector3f point, normal;
  double roll_deg = 0.0;
  int grasp_point = 0;
  std::uint32_t cloud_index = 0;
  GraspOutcome outcome = GraspOutcome::failed;
  GraspReason reason = GraspReason::none;
  double grasp_depth_m = 0.0;   // how far past the point the fingertips got
  double object_width_m = 0.0;  // the object's extent across the fingers at the target depth
  ApproachStop approach_stop = ApproachStop::full_depth;
  bool attached = false;  // the grasp-fix model attached the object
  double lifted_m = 0.0;  // how far the object's centre rose by the end of the lift
  PhysicsParams physics;
};

// Throws std::invalid_argument on non-finite inputs, a non-unit normal, a missing object or
// parameters out of range (validate(PhysicsParams)).
GraspRecord run_grasp_attempt(const GraspInput& input, const PhysicsParams& params = {});

// The record of an attempt before it runs: what is tried (object, pose, point, roll, grasp
// point) and under which parameters; the outcome and the measured fields are left at their
// defaults. run_grasp_attempt starts from it; so does rebuilding a data set from stored
// outcomes.
GraspRecord planned_record(const GraspInput& input, const PhysicsParams& params);

// The object dropped onto the support from `pose` and simulated until still (at most
// settle_time_s): the pose grasps start from.
RigidPose settle_object(const SimulatedObject& object, const RigidPose& pose,
                        double support_height_m, const PhysicsParams& params = {});

// Effector axes for a grasp at normal n with roll α (see the header comment): columns X, Y, Z.
Eigen::Matrix3f effector_axes(const Eigen::Vector3f& normal, double roll_deg);

}  // namespace graspd
