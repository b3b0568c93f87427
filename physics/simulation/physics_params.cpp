// physics_params.cpp — the parameter table and its accessors.
#include "physics/simulation/physics_params.h"

#include <cmath>
#include <stdexcept>

namespace graspd {
namespace {

using P = PhysicsParams;

std::string range_text(const PhysicsField& f) {
  auto text = [](double v) {
    std::string s = std::to_string(v);
    s.erase(s.find_last_not_of('0') + 1);
    if (!s.empty() && s.back() == '.') s.pop_back();
    return s;
  };
  return text(f.min) + "…" + text(f.max);
}

}  // namespace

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
      {"time_step_s", "s", 1e-4, 0.02, "Bullet time step", &P::time_step_s},
      {"solver_iterations", "1", 1, 1000, "Bullet solver iterations", &P::solver_iterations},
      {"gravity_mps2", "m/s^2", 0, 100, "gravity", &P::gravity_mps2},
      {"max_opening_m", "m", 0.01, 0.5, "inner gap between the open fingers", &P::max_opening_m},
      {"finger_length_m", "m", 0.01, 0.3, "finger length along the approach", &P::finger_length_m},
      {"finger_thickness_m", "m", 0.002, 0.05, "finger thickness along the closing direction",
       &P::finger_thickness_m},
      {"finger_width_m", "m", 0.005, 0.1, "finger width along Z_eff", &P::finger_width_m},
      {"finger_mass_kg", "kg", 0.001, 5, "mass of each finger", &P::finger_mass_kg},
      {"finger_force_n", "N", 0.1, 1000, "closing force limit per finger", &P::finger_force_n},
      {"finger_speed_mps", "m/s", 0.001, 2, "closing speed per finger", &P::finger_speed_mps},
      {"finger_friction", "1", 0, 10, "friction coefficient of the fingers and palm",
       &P::finger_friction},
      {"finger_spinning_friction_m", "m", 0, 0.1,
       "pads' torsional friction: lever arm about the contact normal",
       &P::finger_spinning_friction_m},
      {"finger_rolling_friction_m", "m", 0, 0.1,
       "pads' rolling friction: lever arm about the contact tangents",
       &P::finger_rolling_friction_m},
      {"palm_depth_m", "m", 0.005, 0.5, "palm size along the approach", &P::palm_depth_m},
      {"palm_width_m", "m", 0.005, 0.5, "palm size along the closing direction", &P::palm_width_m},
      {"palm_height_m", "m", 0.005, 0.5, "palm size along Z_eff", &P::palm_height_m},
      {"pre_grasp_clearance_m", "m", 0, 0.3, "fingertips' distance from the point at pre-grasp",
       &P::pre_grasp_clearance_m},
      {"approach_speed_mps", "m/s", 0.001, 2, "approach speed", &P::approach_speed_mps},
      {"grasp_depth_m", "m", 0.001, 0.3, "fingertips' target depth past the point",
       &P::grasp_depth_m},
      {"finger_blocked_cos", "1", 0, 1,
       "a fingertip contact this aligned with the approach stops it", &P::finger_blocked_cos},
      {"support_backoff_m", "m", 0, 0.05, "retreat after touching the support",
       &P::support_backoff_m},
      {"stop_settle_s", "s", 0, 1, "wait after the approach stops", &P::stop_settle_s},
      {"close_time_s", "s", 0.05, 5, "time given to the fingers to close", &P::close_time_s},
      {"min_closed_gap_m", "m", 0, 0.05, "a gap below this after closing holds nothing",
       &P::min_closed_gap_m},
      {"lift_height_m", "m", 0, 1, "lift height", &P::lift_height_m},
      {"lift_speed_mps", "m/s", 0.01, 2, "lift speed", &P::lift_speed_mps},
      {"lift_tail_s", "s", 0, 2, "pause at the top of the lift", &P::lift_tail_s},
      {"reorient", "1", 0, 1, "turn the gripper to point upwards after the lift", &P::reorient},
      {"reorient_speed_dps", "deg/s", 1, 720, "turning speed of the reorientation",
       &P::reorient_speed_dps},
      {"carry_height_m", "m", 0, 2,
       "reorient: the grip ends this high above the support (no lower than after the lift)",
       &P::carry_height_m},
      {"hold_time_s", "s", 0, 10, "hold before the final check", &P::hold_time_s},
      {"hold_tolerance_m", "m", 0, 0.02,
       "held: the object is at most this far from a finger or the palm", &P::hold_tolerance_m},
      {"shake", "1", 0, 1, "the stricter check: shake about Z_eff after the hold", &P::shake},
      {"shake_amplitude_deg", "deg", 0, 90, "shake amplitude", &P::shake_amplitude_deg},
      {"shake_frequency_hz", "Hz", 0, 20, "shake frequency", &P::shake_frequency_hz},
      {"shake_time_s", "s", 0, 10, "shake duration", &P::shake_time_s},
      {"success_model", "1", 0, 1, "hold (fingers alone) or grasp_fix (attach on opposing contact)",
       &P::success_model},
      {"grasp_fix_time_s", "s", 0, 2,
       "grasp_fix: opposing contact time before attaching (time without counts back)",
       &P::grasp_fix_time_s},
      {"grasp_fix_min_angle_deg", "deg", 0, 180,
       "grasp_fix: least angle between the fingers' contact normals", &P::grasp_fix_min_angle_deg},
      {"settle_time_s", "s", 0, 10, "longest settling of the object before grasps",
       &P::settle_time_s},
      {"settle_speed_mps", "m/s", 0, 1, "at rest below this linear speed", &P::settle_speed_mps},
      {"settle_spin_radps", "rad/s", 0, 10, "at rest below this angular speed",
       &P::settle_spin_radps},
      {"support_friction", "1", 0, 10, "friction coefficient of the support", &P::support_friction},
      {"reach_check", "1", 0, 1, "unfeasible when the wrist is out of a PR2-like arm's reach",
       &P::reach_check},
      {"reach_m", "m", 0.1, 3, "longest shoulder-to-wrist distance", &P::reach_m},
      {"shoulder_x_m", "m", -3, 3, "shoulder x relative to the object", &P::shoulder_x_m},
      {"shoulder_y_m", "m", -3, 3, "shoulder y relative to the object", &P::shoulder_y_m},
      {"shoulder_height_m", "m", -3, 3, "shoulder height above the support's top",
       &P::shoulder_height_m},
      {"wrist_offset_m", "m", 0, 0.5, "from the point between the fingertips to the wrist",
       &P::wrist_offset_m},
  };
  return fields;
}

const PhysicsField* find_physics_field(const std::string& name) {
  for (const PhysicsField& f : physics_fields())
    if (name == f.name) return &f;
  return nullptr;
}

double get_value(const PhysicsParams& params, const PhysicsField& field) {
  return std::visit(
      [&](auto member) -> double {
        const auto& v = params.*member;
        if constexpr (std::is_same_v<std::decay_t<decltype(v)>, SuccessModel>)
          return static_cast<double>(static_cast<int>(v));
        else
          return static_cast<double>(v);
      },
      field.member);
}

void set_value(PhysicsParams& params, const PhysicsField& field, double value) {
  if (!std::isfinite(value) || value < field.min || value > field.max)
    throw std::invalid_argument(std::string("physics.") + field.name + " must be in " +
                                range_text(field) + " " + field.unit);
  std::visit(
      [&](auto member) {
        auto& v = params.*member;
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, double>) {
          v = value;
        } else {
          if (value != std::floor(value))
            throw std::invalid_argument(std::string("physics.") + field.name +
                                        " must be a whole number");
          if constexpr (std::is_same_v<T, bool>)
            v = value != 0.0;
          else
            v = static_cast<T>(static_cast<int>(value));
        }
      },
      field.member);
}

void validate(const PhysicsParams& params) {
  for (const PhysicsField& field : physics_fields()) {
    const double v = get_value(params, field);
    if (!std::isfinite(v) || v < field.min || v > field.max)
      throw std::invalid_argument(std::string("physics.") + field.name + " = " + std::to_string(v) +
                                  " is outside " + range_text(field));
  }
  if (!(params.grasp_depth_m < params.finger_length_m))
    throw std::invalid_argument("physics.grasp_depth_m must be less than finger_length_m");
}

}  // namespace graspd
