// grasp_record_json.cpp — see grasp_record_json.h.
#include "common/grasp_record_json.h"

namespace graspd {

nlohmann::json physics_json(const PhysicsParams& params) {
  nlohmann::json out = nlohmann::json::object();
  for (const PhysicsField& field : physics_fields()) {
    std::visit(
        [&](auto member) {
          const auto& v = params.*member;
          if constexpr (std::is_same_v<std::decay_t<decltype(v)>, SuccessModel>)
            out[field.name] = to_string(v);
          else
            out[field.name] = v;
        },
        field.member);
  }
  return out;
}

nlohmann::json to_json(const GraspRecord& r, const RecordContext& c) {
  auto vec = [](const Eigen::Vector3f& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); };
  nlohmann::json rotation = nlohmann::json::array();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) rotation.push_back(r.object_pose.rotation(i, j));
  return {{"attempt", c.attempt},
          {"object", r.object},
          {"object_set", c.object_set},
          {"pose_index", c.pose_index},
          {"pose_name", c.pose_name},
          {"angle_set", c.angle_set},
          {"pose", {{"translation", vec(r.object_pose.translation)}, {"rotation", rotation}}},
          {"grasp_point", r.grasp_point},
          {"cloud_index", r.cloud_index},
          {"point", vec(r.point)},
          {"normal", vec(r.normal)},
          {"roll_deg", r.roll_deg},
          {"outcome", to_string(r.outcome)},
          {"reason", to_string(r.reason)},
          {"approach_stop", to_string(r.approach_stop)},
          {"grasp_depth_m", r.grasp_depth_m},
          {"object_width_m", r.object_width_m},
          {"attached", r.attached},
          {"lifted_m", r.lifted_m},
          {"seed", c.seed},
          {"noise", c.noise},
          {"sampler", c.sampler},
          {"graspd_version", GRASPD_VERSION},
          {"physics", physics_json(r.physics)}};
}

}  // namespace graspd
