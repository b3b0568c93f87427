// grasp_attempt.h — one simulated grasp (DESIGN §3.6): pre-grasp along the surface normal,
// approach, close, lift, shake, hold, and the recorded outcome.
//
// The gripper is a free-floating PR2-like parallel jaw: a kinematic palm moved along a scripted
// path, and two dynamic fingers on prismatic joints (Bullet slider constraints, rotation locked)
// closed by force-limited motors. Bullet's author recommends multibody joints for grippers; with
// friction anchors enabled these maximal-coordinate joints already keep the labels stable under
// a halved time step and doubled iterations (bench_grasps), so the simpler model stays until a
// finger model needs more. Effector frame (paper Fig. 3): X_eff = −n is the approach
// axis, the fingers close along Y_eff, Z_eff = X_eff × Y_eff. At roll 0, Z_eff is the world up
// axis projected onto the plane ⟂ n (world +X when n is vertical); a roll α turns Y_eff and
// Z_eff right-handedly about X_eff. DCH's effector frame uses the same Z_eff, so band 0 runs
// along Z_eff and the closing direction is the band at 90°.
//
// Units: metres, kilograms, seconds, newtons; angles in degrees where named. Each attempt
// builds a fresh Bullet world (Debian's Bullet is not thread-safe: never share a world), so
// attempts run in parallel on different threads and the same inputs give bit-identical records.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "objects/convex_decomposition.h"
#include "objects/gazebo_model.h"

namespace graspd {

// Every number that can change a label; recorded with each attempt.
struct PhysicsParams {
  double time_step_s = 1.0 / 240.0;
  // On the paper's data set, 0.4% of labels change when this is doubled and none when the
  // time step is halved (bench_grasps); it is also the cheapest setting that holds there.
  int solver_iterations = 50;
  double gravity_mps2 = 9.81;
  // Gripper (PR2-like). Fingers are boxes: length along the approach, thickness along the
  // closing direction, width along Z_eff.
  double max_opening_m = 0.09;  // inner gap between the fingers when fully open
  double finger_length_m = 0.05;
  double finger_thickness_m = 0.012;
  double finger_width_m = 0.02;
  double finger_mass_kg = 0.05;
  double finger_force_n = 40.0;   // per finger, the motor's force limit
  double finger_speed_mps = 0.1;  // closing speed of each finger
  double finger_friction = 1.0;
  Eigen::Vector3d palm_size_m{0.04, 0.12, 0.04};  // along X_eff, Y_eff, Z_eff
  // Motion script.
  double pre_grasp_clearance_m = 0.03;  // fingertips this far from the point before approach
  double approach_speed_mps = 0.1;
  // The approach ends with the fingertips grasp_depth_m past the point along −n, or earlier
  // where the palm meets the object; ended before min_grasp_depth_m it is "blocked". Deep
  // grasps matter on curved objects: fingertips short of a can's widest chord squeeze it out.
  double grasp_depth_m = 0.045;
  double min_grasp_depth_m = 0.005;
  double support_backoff_m = 0.005;  // retreat after touching the support, before closing
  double close_time_s = 0.6;
  double lift_height_m = 0.1;
  double lift_speed_mps = 0.2;
  double shake_amplitude_deg = 20.0;  // rotation about Z_eff
  double shake_frequency_hz = 2.0;
  double shake_time_s = 1.0;
  double hold_time_s = 0.5;
  double settle_time_s = 1.0;
  double support_friction = 0.6;  // the Gazebo table top's μ
};

enum class GraspOutcome { success, failed, unfeasible };
enum class GraspReason {
  none,                    // success
  nothing_grasped,         // failed: the fingers closed without holding the object
  slipped_on_lift,         // failed
  dropped_on_shake,        // failed
  pre_grasp_in_collision,  // unfeasible
  approach_blocked,        // unfeasible
  approach_from_below,     // unfeasible: the gripper would start under the support surface
  wider_than_opening,      // unfeasible
};
const char* to_string(GraspOutcome outcome);
const char* to_string(GraspReason reason);

// A rigid object ready for simulation: convex pieces in the model frame, mass, friction.
struct SimulatedObject {
  std::string name;
  ConvexDecomposition shape;
  double mass_kg = 0.5;
  double friction = 1.0;
};

struct GraspInput {
  std::shared_ptr<const SimulatedObject> object;
  RigidPose object_pose;          // model frame → world, the settled pose
  double support_height_m = 0.0;  // top of the support surface (a large static box)
  Eigen::Vector3f point;          // grasp point on the object's surface, world frame
  Eigen::Vector3f normal;         // outward surface normal there, unit
  double roll_deg = 0.0;
};

struct GraspRecord {
  std::string object;
  RigidPose object_pose;
  Eigen::Vector3f point, normal;
  double roll_deg = 0.0;
  GraspOutcome outcome = GraspOutcome::failed;
  GraspReason reason = GraspReason::none;
  double grasp_depth_m = 0.0;  // how far past the point the fingertips got
  double lifted_m = 0.0;       // how far the object's centre rose by the end of the lift
  PhysicsParams physics;
};

// Throws std::invalid_argument on non-finite inputs, a non-unit normal, a missing object or
// parameters out of range.
GraspRecord run_grasp_attempt(const GraspInput& input, const PhysicsParams& params = {});

// The object dropped onto the support from `pose` and simulated until still (at most
// settle_time_s): the pose grasps start from.
RigidPose settle_object(const SimulatedObject& object, const RigidPose& pose,
                        double support_height_m, const PhysicsParams& params = {});

// Effector axes for a grasp at normal n with roll α (see the header comment): columns X, Y, Z.
Eigen::Matrix3f effector_axes(const Eigen::Vector3f& normal, double roll_deg);

}  // namespace graspd
