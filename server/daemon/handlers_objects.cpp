// handlers_objects.cpp — object.submit / list / get / delete and cloud.capture.
#include <spdlog/spdlog.h>
#include <mutex>

#include "physics/objects/object_library.h"
#include "physics/sensing/resting_capture.h"
#include "proto/base64.h"
#include "server/daemon/dispatcher.h"
#include "server/daemon/stored_object.h"

namespace graspd::server {
namespace {

using nlohmann::json;
using proto::ErrorCode;
using proto::RpcError;

// A finite position from three JSON numbers (doubles too large for float are refused).
Eigen::Vector3f position(const json& params, const char* name) {
  const json& v = params[name];
  const Eigen::Vector3f p(v[0].get<float>(), v[1].get<float>(), v[2].get<float>());
  if (!p.allFinite() || p.norm() > 1e4f)
    throw RpcError(ErrorCode::invalid_params,
                   std::string("'") + name + "' must be a position within 10 km");
  return p;
}

// The Gazebo table, loaded once for every capture.
const TriangleMesh& table_mesh(const std::string& objects_dir) {
  static std::once_flag once;
  static TriangleMesh mesh;
  std::call_once(once, [&] { mesh = load_object("table", objects_dir).mesh; });
  return mesh;
}

json capture(Services& s, const json& params) {
  const auto object = s.objects.get(params["object"]);
  if (!object->is_mesh())
    throw RpcError(ErrorCode::invalid_params,
                   "'" + object->id + "' is a cloud; cloud.capture senses mesh objects");
  const TriangleMesh* table =
      params.value("table", true) ? &table_mesh(s.objects.context().objects_dir) : nullptr;
  std::vector<float> pose(6, 0.0f);
  if (params.contains("pose"))
    for (std::size_t i = 0; i < 6; ++i) {
      pose[i] = params["pose"][i].get<float>();
      if (!std::isfinite(pose[i]) || std::abs(pose[i]) > 1e4f)
        throw RpcError(ErrorCode::invalid_params,
                       "'pose' entries must be finite, within 10 km / 1e4 rad");
    }
  std::optional<Eigen::Vector3f> camera_position, look_at;
  if (params.contains("camera")) camera_position = position(params, "camera");
  if (params.contains("look_at")) look_at = position(params, "look_at");
  DepthCameraParams camera_params;
  camera_params.width = params.value("width", 640);
  camera_params.height = params.value("height", 480);
  camera_params.noise.enabled = params.value("noise", false);
  camera_params.noise.seed = params.value("seed", std::uint64_t{1});
  RestingCapture captured;
  try {
    captured = capture_resting_object(*object->mesh, table,
                                      {pose[0], pose[1], pose[2], pose[3], pose[4], pose[5]},
                                      camera_position, look_at, camera_params, /*threads=*/1,
                                      parse_capture_crop(params.value("crop", "none")));
  } catch (const std::invalid_argument& e) {
    throw RpcError(ErrorCode::invalid_params, e.what());
  }
  const PointCloud& cloud = captured.cloud;
  const CameraPose& camera = captured.camera;
  const RigidPose& placed = captured.object_pose;
  json out = {{"points", cloud.size()},
              {"cropped_points", captured.cropped_points},
              {"sensor_origin", {camera.position.x(), camera.position.y(), camera.position.z()}},
              {"object_pose",
               {{"translation",
                 {placed.translation.x(), placed.translation.y(), placed.translation.z()}}}}};
  const std::span<const float> xyz(cloud.points.data(),
                                   static_cast<std::size_t>(cloud.points.size()));
  const std::string mode = params.value("return_points", "none");
  if (mode == "json") out["points_xyz"] = std::vector<float>(xyz.begin(), xyz.end());
  if (mode == "base64") out["points_base64"] = proto::encode_float32(xyz);
  if (params.value("store", true)) {
    if (cloud.size() < 3)
      throw RpcError(ErrorCode::invalid_params,
                     "the camera sees fewer than 3 points: check camera and look_at");
    json spec = {{"type", "cloud"},
                 {"name", params.value("name", object->name + "-capture")},
                 {"points_base64", proto::encode_float32(xyz)},
                 {"sensor_origin", out["sensor_origin"]}};
    out["object"] = s.objects.submit([&] { return build_object(spec, s.objects.context()); })->id;
  }
  return out;
}

}  // namespace

void add_object_handlers(HandlerTable& table, Services& s) {
  table["object.submit"] = [&s](const json& params, ClientSession&) {
    const auto object = s.objects.submit([&] { return build_object(params, s.objects.context()); });
    s.log->info("object {} ({}, {}) added", object->id, object->type, object->name);
    return object->summary();
  };
  table["object.list"] = [&s](const json&, ClientSession&) {
    json objects = json::array();
    for (const auto& object : s.objects.list()) objects.push_back(object->summary());
    return json{{"objects", objects}};
  };
  table["object.get"] = [&s](const json& params, ClientSession&) {
    return s.objects.get(params["object"])->summary();
  };
  table["object.delete"] = [&s](const json& params, ClientSession&) {
    const std::string id = params["object"];
    s.objects.remove(id, [&](const std::string& object) { return s.jobs.job_using(object); });
    s.log->info("object {} deleted", id);
    return json{{"deleted", id}};
  };
  table["cloud.capture"] = [&s](const json& params, ClientSession&) { return capture(s, params); };
}

}  // namespace graspd::server
