// physics_params.cpp — the parameter table and its accessors.
#include "physics/simulation/physics_params.h"

#include <algorithm>
#include <stdexcept>

namespace graspd {
using P = PhysicsParams;

const char* to_string(SuccessModel model) {
  return model == SuccessModel::grasp_fix ? "grasp_fix" : "hold";
}

SuccessModel parse_success_model(const std::string& name) {
  if (name == "hold") return SuccessModel::hold;
  if (name == "grasp_fix") return SuccessModel::grasp_fix;
  throw std::invalid_argument("success model '" + name + "' is not one of hold, grasp_fix");
}

const std::vector<PhysicsField>& physics_fields() {
  static const std::vector<PhysicsField> fields = {
      field<&P::time_step_s>("time_step_s", "s", 1e-4, 0.02, "Bullet time step"),
      field<&P::solver_iterations>("solver_iterations", "1", 1, 1000, "Bullet solver iterations"),
      field<&P::solver_residual_threshold>(
          "solver_residual_threshold", "N^2 s^2", 0, 1,
          "end a step's solver iterations once they change the impulses by less than this"),
      field<&P::gravity_mps2>("gravity_mps2", "m/s^2", 0, 100, "gravity"),
      field<&P::max_opening_m>("max_opening_m", "m", 0.01, 0.5,
                               "inner gap between the open fingers"),
      field<&P::finger_length_m>("finger_length_m", "m", 0.01, 0.3,
                                 "finger length along the approach"),
      field<&P::finger_thickness_m>("finger_thickness_m", "m", 0.002, 0.05,
                                    "finger thickness along the closing direction"),
      field<&P::finger_width_m>("finger_width_m", "m", 0.005, 0.1, "finger width along Z_eff"),
      field<&P::finger_mass_kg>("finger_mass_kg", "kg", 0.001, 5, "mass of each finger"),
      field<&P::finger_force_n>("finger_force_n", "N", 0.1, 1000, "closing force limit per finger"),
      field<&P::finger_speed_mps>("finger_speed_mps", "m/s", 0.001, 2, "closing speed per finger"),
      field<&P::finger_friction>("finger_friction", "1", 0, 10,
                                 "friction coefficient of the fingers and palm"),
      field<&P::finger_spinning_friction_m>(
          "finger_spinning_friction_m", "m", 0, 0.1,
          "pads' torsional friction: lever arm about the contact normal"),
      field<&P::finger_rolling_friction_m>(
          "finger_rolling_friction_m", "m", 0, 0.1,
          "pads' rolling friction: lever arm about the contact tangents"),
      field<&P::finger_rotation_locked>("finger_rotation_locked", "1", 0, 1,
                                        "the fingers turn only with the palm (no rotation of "
                                        "their own)"),
      field<&P::finger_pad_stiffness_npm>("finger_pad_stiffness_npm", "N/m", 0, 1e8,
                                          "pads' contact stiffness (0: rigid contacts)"),
      field<&P::finger_pad_damping_nspm>("finger_pad_damping_nspm", "N s/m", 0, 1e5,
                                         "pads' contact damping (with a stiffness)"),
      field<&P::palm_depth_m>("palm_depth_m", "m", 0.005, 0.5, "palm size along the approach"),
      field<&P::palm_width_m>("palm_width_m", "m", 0.005, 0.5,
                              "palm size along the closing direction"),
      field<&P::palm_height_m>("palm_height_m", "m", 0.005, 0.5, "palm size along Z_eff"),
      field<&P::pre_grasp_clearance_m>("pre_grasp_clearance_m", "m", 0, 0.3,
                                       "fingertips' distance from the point at pre-grasp"),
      field<&P::approach_speed_mps>("approach_speed_mps", "m/s", 0.001, 2, "approach speed"),
      field<&P::grasp_depth_m>("grasp_depth_m", "m", 0.001, 0.3,
                               "fingertips' target depth past the point"),
      field<&P::finger_blocked_cos>("finger_blocked_cos", "1", 0, 1,
                                    "a fingertip contact this aligned with the approach stops it"),
      field<&P::support_backoff_m>("support_backoff_m", "m", 0, 0.05,
                                   "retreat after touching the support"),
      field<&P::object_backoff_m>("object_backoff_m", "m", 0, 0.05,
                                  "retreat after the object stops the approach"),
      field<&P::skip_free_motion>("skip_free_motion", "1", 0, 1,
                                  "simulate the approach and (object at rest) the close from just "
                                  "before their first contact"),
      field<&P::free_motion_margin_m>("free_motion_margin_m", "m", 0.001, 0.3,
                                      "skip_free_motion: start this far short of the object (at "
                                      "most 2 mm short of the support)"),
      field<&P::stop_settle_s>("stop_settle_s", "s", 0, 1, "wait after the approach stops"),
      field<&P::close_time_s>("close_time_s", "s", 0.05, 5, "time given to the fingers to close"),
      field<&P::min_closed_gap_m>("min_closed_gap_m", "m", 0, 0.05,
                                  "a gap below this after closing holds nothing"),
      field<&P::lift_height_m>("lift_height_m", "m", 0, 1, "lift height"),
      field<&P::lift_speed_mps>("lift_speed_mps", "m/s", 0.01, 2, "lift speed"),
      field<&P::lift_tail_s>("lift_tail_s", "s", 0, 2, "pause at the top of the lift"),
      field<&P::reorient>("reorient", "1", 0, 1,
                          "turn the gripper to point upwards after the lift"),
      field<&P::reorient_speed_dps>("reorient_speed_dps", "deg/s", 1, 720,
                                    "turning speed of the reorientation"),
      field<&P::carry_height_m>(
          "carry_height_m", "m", 0, 2,
          "reorient: the grip ends this high above the support (no lower than after the lift)"),
      field<&P::hold_time_s>("hold_time_s", "s", 0, 10, "hold before the final check"),
      field<&P::hold_tolerance_m>("hold_tolerance_m", "m", 0, 0.02,
                                  "held: the object is at most this far from a finger or the palm"),
      field<&P::shake>("shake", "1", 0, 1, "the stricter check: shake about Z_eff after the hold"),
      field<&P::shake_amplitude_deg>("shake_amplitude_deg", "deg", 0, 90, "shake amplitude"),
      field<&P::shake_frequency_hz>("shake_frequency_hz", "Hz", 0, 20, "shake frequency"),
      field<&P::shake_time_s>("shake_time_s", "s", 0, 10, "shake duration"),
      field<&P::success_model>(
          "success_model", "1", 0, 1,
          "how success is judged: the fingers alone, or attached on opposing contact",
          {"hold", "grasp_fix"}),
      field<&P::grasp_fix_time_s>(
          "grasp_fix_time_s", "s", 0, 2,
          "grasp_fix: opposing contact time before attaching (time without counts back)"),
      field<&P::grasp_fix_min_angle_deg>(
          "grasp_fix_min_angle_deg", "deg", 0, 180,
          "grasp_fix: least angle between the fingers' contact normals"),
      field<&P::settle_time_s>("settle_time_s", "s", 0, 10,
                               "longest settling of the object before grasps"),
      field<&P::settle_speed_mps>("settle_speed_mps", "m/s", 0, 1,
                                  "at rest below this linear speed"),
      field<&P::settle_spin_radps>("settle_spin_radps", "rad/s", 0, 10,
                                   "at rest below this angular speed"),
      field<&P::support_friction>("support_friction", "1", 0, 10,
                                  "friction coefficient of the support"),
      field<&P::reach_check>("reach_check", "1", 0, 1,
                             "unfeasible when the wrist is out of a PR2-like arm's reach"),
      field<&P::reach_m>("reach_m", "m", 0.1, 3, "longest shoulder-to-wrist distance"),
      field<&P::shoulder_x_m>("shoulder_x_m", "m", -3, 3, "shoulder x relative to the object"),
      field<&P::shoulder_y_m>("shoulder_y_m", "m", -3, 3, "shoulder y relative to the object"),
      field<&P::shoulder_height_m>("shoulder_height_m", "m", -3, 3,
                                   "shoulder height above the support's top"),
      field<&P::wrist_offset_m>("wrist_offset_m", "m", 0, 0.5,
                                "from the point between the fingertips to the wrist"),
  };
  return fields;
}

const PhysicsField* find_physics_field(const std::string& name) {
  return find_field(physics_fields(), name);
}

void validate(const PhysicsParams& params) {
  for (const PhysicsField& field : physics_fields()) {
    try {
      check_stated(field, get_value(params, field));
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("physics.") + e.what());
    }
  }
  if (!(params.grasp_depth_m < params.finger_length_m))
    throw std::invalid_argument("physics.grasp_depth_m must be less than finger_length_m");
}

std::vector<std::string> inert_physics_notes(const PhysicsParams& params,
                                             const std::vector<std::string>& given) {
  struct Rule {
    std::vector<std::string> fields;
    bool inert;
    std::string why;
  };
  const bool fix = params.success_model == SuccessModel::grasp_fix;
  const std::vector<Rule> rules = {
      {{"shake_amplitude_deg", "shake_frequency_hz", "shake_time_s"},
       !params.shake,
       "changes no outcome: shake is off (set shake true)"},
      {{"grasp_fix_time_s", "grasp_fix_min_angle_deg"},
       !fix,
       "changes no outcome: success_model is hold, which never fixes a grasp"},
      {{"reorient_speed_dps"}, !params.reorient, "changes no outcome: reorient is off"},
      {{"free_motion_margin_m"},
       !params.skip_free_motion,
       "changes no outcome: skip_free_motion is off (every step is simulated)"},
      {{"reach_m", "shoulder_x_m", "shoulder_y_m", "shoulder_height_m", "wrist_offset_m"},
       !params.reach_check,
       "changes no outcome: reach_check is off"},
      {{"shake"},
       params.shake && fix,
       "tests only the grasps the fingers alone hold: under success_model grasp_fix a grasp "
       "fixed to the palm is never shaken; use "
       "success_model hold for the shake to test every grasp"},
  };
  std::vector<std::string> notes;
  for (const Rule& rule : rules) {
    if (!rule.inert) continue;
    for (const std::string& field : rule.fields)
      if (std::find(given.begin(), given.end(), field) != given.end())
        notes.push_back(field + " " + rule.why);
  }
  return notes;
}

}  // namespace graspd
