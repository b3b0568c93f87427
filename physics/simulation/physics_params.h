// physics_params.h — every number that can change a grasp label, and the one table that
// describes them (name, unit, range, default, meaning).
//
// The table is the single source for everything that names a parameter: the command line's
// flags (`graspd sweep --time-step-s …`), the server's `physics` overrides and their validation,
// the `physics` object of every record and the sweep plan's digest. A field of PhysicsParams
// without a row here is invisible to all of them: add the row with the field.
//
// Units: metres, kilograms, seconds, newtons, degrees where named. Plain data; thread-safe.
#pragma once

#include <string>
#include <vector>

#include "core/common/param_table.h"

namespace graspd {

// How success is judged after the lift (the paper's evaluation, and its grasp-fixing plug-in).
enum class SuccessModel {
  hold,       // the fingers alone must keep the object through lift, reorientation and hold
  grasp_fix,  // once both fingers press from opposite sides for grasp_fix_time_s, the object
              // is attached to the palm (Gazebo's grasp-fix plug-in, which the authors used)
};
const char* to_string(SuccessModel model);

struct PhysicsParams {
  // Bullet.
  double time_step_s = 1.0 / 240.0;
  // 20 with finger_rotation_locked (below): the labels change as little when the iterations
  // are doubled as they did at 50 with free fingers (physics/README.md, "The drill").
  int solver_iterations = 20;
  // The solver ends a step's iterations early once an iteration changes the impulses by less
  // than this (sum of squares, N²s²); 0 always runs solver_iterations. 1e-6 makes attempts
  // about 1.3× faster and changes about as many outcomes as moving the scene by 1 µm does
  // (physics/README.md, Performance); 1e-5 left resting objects jittering.
  double solver_residual_threshold = 1e-6;
  double gravity_mps2 = 9.81;
  // Gripper (PR2-like). Fingers are boxes: length along the approach, thickness along the
  // closing direction, width along Z_eff; the palm is a box behind them.
  double max_opening_m = 0.09;  // inner gap between the fingers when fully open
  double finger_length_m = 0.05;
  double finger_thickness_m = 0.012;
  double finger_width_m = 0.02;
  double finger_mass_kg = 0.2;    // a PR2 finger: its link (0.17 kg) and its tip (0.04 kg)
  double finger_force_n = 40.0;   // per finger, the motor's force limit
  double finger_speed_mps = 0.1;  // closing speed of each finger
  double finger_friction = 1.0;
  // A pad presses on a patch, not a point: it resists the object turning about the contact
  // normal (spinning) and rolling across the pad, up to this lever arm times the normal force
  // (times the object's friction). Without them a point contact lets the object pivot out.
  double finger_spinning_friction_m = 0.01;
  double finger_rolling_friction_m = 0.01;
  // The fingers turn only with the palm: no rotation of their own (zero inverse inertia), each
  // step given the palm's rotation and its angular velocity. The slider's angular rows then
  // drop out of the solve; with them, a finger of 9e-6 kg m² held by the kinematic palm left
  // the solver unconverged (a residual of 1-10 after 50 iterations) in most of a close's
  // steps. With it and 20 solver iterations the drill runs at 300 attempts/s with labels
  // as stable as free fingers at 50 iterations (physics/README.md, "The drill"); false
  // with solver_iterations 50 gives the physics of earlier releases (false with 20 changed
  // 9.9% of the outcomes).
  bool finger_rotation_locked = true;
  // Rubber pads: the fingers' contacts are soft (Bullet's contact stiffness and damping)
  // instead of rigid; 0 keeps them rigid. With Bullet's split-impulse penetration recovery
  // the give is less than the nominal spring's: about 1.7 mm per pad at the 40 N force limit
  // (tests/physics/test_gripper.cpp). Rigid pads let rounding decide more marginal grasps:
  // the labels changed about 1.4 times as often when the time step was halved (README,
  // Performance).
  double finger_pad_stiffness_npm = 1.0e4;
  double finger_pad_damping_nspm = 100.0;
  double palm_depth_m = 0.04;   // along X_eff
  double palm_width_m = 0.12;   // along Y_eff
  double palm_height_m = 0.04;  // along Z_eff
  // Approach.
  double pre_grasp_clearance_m = 0.03;  // fingertips this far from the point before approach
  double approach_speed_mps = 0.1;
  // The approach ends with the fingertips grasp_depth_m past the point along −n, or earlier
  // where the palm meets the object, a fingertip is blocked by it, or the gripper meets the
  // support; the fingers then close where it stopped.
  double grasp_depth_m = 0.045;
  double finger_blocked_cos = 0.7;   // a finger contact whose normal is this close to the
                                     // approach axis (|cos|) blocks the approach
  double support_backoff_m = 0.005;  // retreat after touching the support, before closing
  // Retreat after the object stops the approach (palm contact or a blocked fingertip). The
  // stop is seen a step late, pressed up to a step's travel into the object, a depth that grows
  // with the time step; backed off, the close starts clear of it whatever the step (halving the
  // step changed 6.8% of the paper set's labels without it, 5.4% with it, with rigid pads;
  // bench_grasps).
  double object_backoff_m = 0.002;
  double stop_settle_s = 0.05;  // wait after the approach stops, before closing
  // Skip the free motion: start simulating the approach, and the fingers' close, shortly before
  // the gripper can first touch anything (a sweep of its boxes, grown by free_motion_margin_m
  // toward the object and by at most 2 mm toward the support, finds where) instead of at
  // pre-grasp and fully open. Until then nothing but the gripper moves, at a constant speed, so
  // the skipped steps are put in place at once. The close is skipped only when the object is
  // at rest (below settle_speed_mps and settle_spin_radps) as it starts.
  bool skip_free_motion = true;
  double free_motion_margin_m = 0.008;
  // Close, lift, reorient, hold.
  double close_time_s = 0.6;
  double min_closed_gap_m = 0.002;  // fingers closer than this hold nothing
  double lift_height_m = 0.1;
  double lift_speed_mps = 0.2;
  double lift_tail_s = 0.2;  // held still at the top before the check
  // After the lift the gripper turns to point upwards (approach axis +Z), as the authors'
  // evaluation did, about the point between the fingertips.
  bool reorient = true;
  double reorient_speed_dps = 120.0;
  // While it turns, the gripper carries the point between the fingertips up to this height
  // above the support (the authors' evaluation pose was about 0.33 m above their table), so
  // that an object swinging in the grip hangs free of the table.
  double carry_height_m = 0.3;
  double hold_time_s = 0.5;
  // "Still held": the object is within this distance of a finger or the palm and off the
  // support, and the fingers have not closed past it.
  double hold_tolerance_m = 0.005;
  // The optional stricter check: a shake about Z_eff after the hold.
  bool shake = false;
  double shake_amplitude_deg = 20.0;
  double shake_frequency_hz = 2.0;
  double shake_time_s = 1.0;
  // Success model.
  SuccessModel success_model = SuccessModel::grasp_fix;
  double grasp_fix_time_s = 0.1;           // opposing contact this long attaches the object
                                           // (a leaky count: time out of contact counts back)
  double grasp_fix_min_angle_deg = 120.0;  // angle between the two fingers' contact normals
  // Settling the object before sensing and grasping.
  double settle_time_s = 1.0;
  double settle_speed_mps = 0.005;  // at rest below this linear speed …
  double settle_spin_radps = 0.05;  // … and this angular speed, for 0.1 s
  double support_friction = 0.6;    // the Gazebo table top's μ
  // Optional reachability (off unless asked): a PR2-like arm from a fixed base cannot place the
  // wrist farther than reach_m from its shoulder. The shoulder is given relative to the
  // object's settled position (x, y) and the support's top (height).
  bool reach_check = false;
  double reach_m = 0.82;            // PR2 upper arm + forearm + wrist, with margin
  double shoulder_x_m = -0.75;      // the robot stands on −X, facing the object
  double shoulder_y_m = -0.19;      // the right arm
  double shoulder_height_m = 0.47;  // above the support's top
  double wrist_offset_m = 0.18;     // from the point between the fingertips back to the wrist
};

// The table's rows (core/common/param_table.h): get_value, set_value and params_key apply.
using PhysicsField = ParamField<PhysicsParams>;

const std::vector<PhysicsField>& physics_fields();
const PhysicsField* find_physics_field(const std::string& name);  // nullptr when unknown

// The success model by name ("hold", "grasp_fix"); throws std::invalid_argument otherwise.
SuccessModel parse_success_model(const std::string& name);

// For each name in `given` (parameters a user set) that changes no outcome under `params`, or
// fewer than they may expect, a sentence saying why: shake_* without shake, grasp_fix_* under
// hold, reorient_speed_dps without reorient, free_motion_margin_m without skip_free_motion,
// the reach fields without reach_check, and shake
// under grasp_fix (a grasp fixed to the palm is never shaken, so only the grasps the fingers
// alone hold are). Empty when every given value can matter.
std::vector<std::string> inert_physics_notes(const PhysicsParams& params,
                                             const std::vector<std::string>& given);

// Every field in range, and the relations between them (grasp depth < finger length).
// Throws std::invalid_argument naming the first problem.
void validate(const PhysicsParams& params);

}  // namespace graspd
