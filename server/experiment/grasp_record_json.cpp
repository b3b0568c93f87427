// grasp_record_json.cpp — see grasp_record_json.h.
#include "server/experiment/grasp_record_json.h"

#include <stdexcept>

#include "server/experiment/param_json.h"

namespace graspd {

nlohmann::json physics_json(const PhysicsParams& params) {
  return fields_json(physics_fields(), params);
}

namespace {

// The enumerator whose to_string is `name`, among first … last.
template <class E>
E enum_named(const std::string& name, E first, E last, const char* what) {
  for (auto v = static_cast<int>(first); v <= static_cast<int>(last); ++v)
    if (name == to_string(static_cast<E>(v))) return static_cast<E>(v);
  throw std::invalid_argument(std::string("unknown ") + what + " '" + name + "'");
}

Eigen::Vector3f vector3(const nlohmann::json& j) {
  return {j.at(0).get<float>(), j.at(1).get<float>(), j.at(2).get<float>()};
}

}  // namespace

RecordContext sweep_record_context(const SweepConfig& config, AngleSet angle_set,
                                   const PlannedPose& pose, std::size_t attempt) {
  return {attempt,           pose.pose_index,
          pose.pose_name,    angle_set,
          config.seed,       config.camera.noise.enabled,
          config.object_set, to_string(config.sampler)};
}

std::pair<GraspOutcome, GraspReason> outcome_of(const nlohmann::json& j) {
  if (!j.contains("outcome") || !j["outcome"].is_string() || !j.contains("reason") ||
      !j["reason"].is_string())
    throw std::invalid_argument("a grasp record needs the strings 'outcome' and 'reason'");
  return {
      enum_named(j["outcome"].get<std::string>(), GraspOutcome::success, GraspOutcome::unfeasible,
                 "outcome"),
      enum_named(j["reason"].get<std::string>(), GraspReason::none, kLastGraspReason, "reason")};
}

GraspRecord record_from_json(const nlohmann::json& j) {
  GraspRecord r;
  r.object = j.at("object").get<std::string>();
  r.object_pose.translation = vector3(j.at("pose").at("translation"));
  const nlohmann::json& rotation = j.at("pose").at("rotation");
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) r.object_pose.rotation(i, k) = rotation.at(3 * i + k).get<float>();
  r.grasp_point = j.at("grasp_point").get<int>();
  r.cloud_index = j.at("cloud_index").get<std::uint32_t>();
  r.point = vector3(j.at("point"));
  r.normal = vector3(j.at("normal"));
  r.roll_deg = j.at("roll_deg").get<double>();
  std::tie(r.outcome, r.reason) = outcome_of(j);
  r.approach_stop = enum_named(j.at("approach_stop").get<std::string>(), ApproachStop::full_depth,
                               ApproachStop::support_contact, "approach stop");
  r.grasp_depth_m = j.at("grasp_depth_m").get<double>();
  r.object_width_m = j.at("object_width_m").get<double>();
  r.attached = j.at("attached").get<bool>();
  r.lifted_m = j.at("lifted_m").get<double>();
  return r;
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
          {"angle_set", to_string(c.angle_set)},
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
