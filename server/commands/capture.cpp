// capture.cpp — `graspd capture`: sense an object (on the Gazebo table by default) with the
// synthetic depth camera and write the partial cloud as PCD, ready for `graspd describe`.
#include <CLI/CLI.hpp>
#include <chrono>
#include <iostream>
#include <memory>
#include <optional>

#include "core/io/cloud_io.h"
#include "physics/objects/object_library.h"
#include "physics/sensing/resting_capture.h"
#include "server/commands/commands.h"
#include "server/commands/number_validators.h"
#include "server/commands/stock_objects.h"

namespace graspd::commands {
namespace {

struct CaptureOptions {
  std::string object;
  std::string objects_dir = stock_objects_dir();
  bool no_table = false;
  std::vector<float> pose;  // x, y, clearance, roll, pitch, yaw
  std::vector<float> camera, look_at;
  std::string crop = "none";
  DepthCameraParams params;
  int threads = 0;
  std::string out;
};

Eigen::Vector3f vec(const std::vector<float>& v) {
  return {v[0], v[1], v[2]};
}

int run_capture(const CaptureOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  const LoadedObject object = load_object(o.object, o.objects_dir);
  std::optional<LoadedObject> table;
  if (!o.no_table) table = load_object("table", o.objects_dir);
  const std::vector<float> p = o.pose.empty() ? std::vector<float>(6, 0.0f) : o.pose;
  const RestingCapture captured = capture_resting_object(
      object.mesh, table ? &table->mesh : nullptr, {p[0], p[1], p[2], p[3], p[4], p[5]},
      o.camera.empty() ? std::nullopt : std::optional(vec(o.camera)),
      o.look_at.empty() ? std::nullopt : std::optional(vec(o.look_at)), o.params, o.threads,
      parse_capture_crop(o.crop));
  const PointCloud& cloud = captured.cloud;
  const RigidPose& placed = captured.object_pose;
  const CameraPose& camera = captured.camera;
  if (cloud.empty())
    throw std::runtime_error("the camera sees nothing: check --camera and --look-at");
  write_point_cloud_pcd(o.out, cloud,  // organised like the camera's image, NaN = no return
                        CloudFileLayout::image(static_cast<std::size_t>(o.params.width),
                                               static_cast<std::size_t>(o.params.height)));
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cerr << "object: " << object.name << " (" << object.mesh.triangle_count()
            << " triangles) at (" << placed.translation.transpose() << ")"
            << (o.no_table ? "" : " on the table") << "\ncamera: at ("
            << camera.position.transpose() << ") looking at (" << camera.look_at.transpose()
            << "), " << o.params.width << "×" << o.params.height
            << (o.params.noise.enabled ? ", noise on" : ", no noise");
  if (o.crop != "none")
    std::cerr << "\ncrop " << o.crop << ": " << captured.cropped_points << " points removed";
  std::cerr << "\nwrote " << o.out << ": " << cloud.size() << " points in " << seconds << " s\n";
  return 0;
}

}  // namespace

void add_capture_command(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<CaptureOptions>();
  CaptureOptions& o = *options;
  CLI::App* cmd = app.add_subcommand(
      "capture", "sense an object with the synthetic depth camera and write the cloud as PCD");
  cmd->add_option("--object", o.object, "drill, hammer, can, table, a model folder or a mesh file")
      ->required();
  cmd->add_option("--objects-dir", o.objects_dir, "where the stock models live");
  cmd->add_flag("--no-table", o.no_table, "the object alone, resting on z = 0");
  cmd->add_option("--pose", o.pose,
                  "X,Y,CLEARANCE,ROLL,PITCH,YAW: position on the support (m), the lowest point's "
                  "height above it (m), orientation (rad, SDF convention)")
      ->expected(6)
      ->delimiter(',')
      ->default_str("0,0,0,0,0,0");
  cmd->add_option("--camera", o.camera, "camera position X,Y,Z")
      ->expected(3)
      ->delimiter(',')
      ->default_str("0.8 m behind, 0.5 m above");
  cmd->add_option("--look-at", o.look_at, "point the camera aims at")
      ->expected(3)
      ->delimiter(',')
      ->default_str("the object's centre");
  cmd->add_option("--crop", o.crop,
                  "what of the view to keep: none (all of it), object (the points on the "
                  "object) or drop_plane (all but the support's plane, found by RANSAC)")
      ->check(CLI::IsMember(capture_crop_names()))
      ->capture_default_str();
  cmd->add_option("--width", o.params.width, "image width (pixels)");
  cmd->add_option("--height", o.params.height, "image height (pixels)");
  cmd->add_flag("--noise", o.params.noise.enabled,
                "Kinect-like axial noise, quantisation and grazing dropouts");
  cmd->add_option("--seed", o.params.noise.seed, "noise seed");
  cmd->add_option("--threads", o.threads, "worker threads (0 = all cores)")->check(thread_count());
  cmd->add_option("--out", o.out, "output .pcd")->required();
  cmd->callback([options, &exit_code] {
    run_guarded("capture", exit_code, [&] { return run_capture(*options); });
  });
}

}  // namespace graspd::commands
