// grasp_record_json.cpp — see grasp_record_json.h.
#include "common/grasp_record_json.h"

namespace graspd {

nlohmann::json to_json(const GraspRecord& r, int pose_index, const std::string& angle_set_name) {
  auto vec = [](const Eigen::Vector3f& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); };
  nlohmann::json rotation = nlohmann::json::array();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) rotation.push_back(r.object_pose.rotation(i, j));
  const PhysicsParams& p = r.physics;
  return {{"object", r.object},
          {"pose_index", pose_index},
          {"angle_set", angle_set_name},
          {"pose", {{"translation", vec(r.object_pose.translation)}, {"rotation", rotation}}},
          {"point", vec(r.point)},
          {"normal", vec(r.normal)},
          {"roll_deg", r.roll_deg},
          {"outcome", to_string(r.outcome)},
          {"reason", to_string(r.reason)},
          {"grasp_depth_m", r.grasp_depth_m},
          {"lifted_m", r.lifted_m},
          {"physics",
           {{"time_step_s", p.time_step_s},
            {"solver_iterations", p.solver_iterations},
            {"gravity_mps2", p.gravity_mps2},
            {"max_opening_m", p.max_opening_m},
            {"finger_length_m", p.finger_length_m},
            {"finger_thickness_m", p.finger_thickness_m},
            {"finger_width_m", p.finger_width_m},
            {"finger_mass_kg", p.finger_mass_kg},
            {"finger_force_n", p.finger_force_n},
            {"finger_speed_mps", p.finger_speed_mps},
            {"finger_friction", p.finger_friction},
            {"palm_size_m", {p.palm_size_m.x(), p.palm_size_m.y(), p.palm_size_m.z()}},
            {"grasp_depth_m", p.grasp_depth_m},
            {"lift_height_m", p.lift_height_m},
            {"shake_amplitude_deg", p.shake_amplitude_deg},
            {"shake_frequency_hz", p.shake_frequency_hz},
            {"support_friction", p.support_friction}}}};
}

}  // namespace graspd
