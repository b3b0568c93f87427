// cloud_preparation.cpp — load, smooth and give normals to a cloud for the offline commands.
#include "server/commands/cloud_preparation.h"

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "server/commands/number_validators.h"

namespace graspd::commands {
namespace {
double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}
}  // namespace

void add_cloud_options(CLI::App& app, CloudPreparation& prep) {
  app.add_option("--normals", prep.normals_source,
                 "file: use the normals stored in the cloud unchanged; estimate: PCA normals; "
                 "auto: file when present, else estimate")
      ->check(CLI::IsMember({"auto", "file", "estimate"}));
  app.add_option("--normal-k", prep.normals.k_neighbours, "neighbours for PCA normals")
      ->check(CLI::Range(3, 1000));
  app.add_option("--normal-radius-m,--normal-radius", prep.normals.radius_m,
                 "radius (m) for PCA normals instead of k nearest")
      ->check(positive_number())
      ->default_str("off");
  app.add_option("--normal-orientation", prep.orientation,
                 "auto (toward the sensor when the file has a viewpoint), sensor or outward")
      ->check(CLI::IsMember({"auto", "sensor", "outward"}));
  app.add_option("--smooth-sigma-m,--smooth-sigma", prep.smoothing.sigma_m,
                 "Gaussian smoothing of positions before normals: sigma (m)")
      ->check(positive_number())
      ->each([&prep](const std::string&) { prep.smooth = true; });
  app.add_option("--smooth-radius-m,--smooth-radius", prep.smoothing.radius_m,
                 "smoothing radius (m)")
      ->check(positive_number());
}

PreparedCloud load_cloud(const CloudPreparation& prep) {
  PreparedCloud out;
  const auto start = std::chrono::steady_clock::now();
  out.cloud = read_point_cloud(prep.path, &out.load);
  out.seconds_load = seconds_since(start);
  return out;
}

void complete_normals(const CloudPreparation& prep, PreparedCloud& out) {
  const bool has_file_normals = out.load.file_has_normals;
  if (prep.normals_source == "file") {
    if (!has_file_normals)
      throw std::runtime_error(
          "'" + prep.path + "' has no normal_x/normal_y/normal_z fields; use --normals estimate");
    if (prep.smooth)
      throw std::invalid_argument(
          "--smooth-sigma moves the points, so it needs --normals estimate");
    if (const auto first = first_invalid_normal(out.cloud))
      throw std::runtime_error(invalid_normals_message("'" + prep.path + "'", out.cloud, *first) +
                               "; use --normals estimate");
    return;
  }
  // Stored normals are used as they are, NaN ones included (their descriptors are
  // invalid_normal), unless some are broken or smoothing moves the points.
  if (prep.normals_source == "auto" && has_file_normals && !prep.smooth &&
      out.load.invalid_normals == 0)
    return;

  const auto start = std::chrono::steady_clock::now();
  if (prep.smooth) out.cloud = gaussian_smooth(out.cloud, prep.smoothing, prep.threads);
  NormalParams params = prep.normals;
  params.orientation = prep.orientation == "sensor"    ? NormalOrientation::toward_sensor
                       : prep.orientation == "outward" ? NormalOrientation::outward
                                                       : NormalOrientation::automatic;
  estimate_normals(out.cloud, params, prep.threads, &out.normal_report);
  out.normals_estimated = true;
  out.seconds_normals = seconds_since(start);
}

std::string describe_preparation(const PreparedCloud& prepared) {
  std::ostringstream s;
  s << "cloud: " << prepared.cloud.size() << " points (" << prepared.load.points_in_file
    << " in the file, " << prepared.load.dropped_non_finite << " NaN/Inf dropped), read in "
    << prepared.seconds_load << " s\n";
  if (prepared.normals_estimated && prepared.normal_report.degenerate == 0)
    s << "normals: estimated in " << prepared.seconds_normals << " s\n";
  else if (prepared.normals_estimated)
    s << "normals: estimated in " << prepared.seconds_normals << " s ("
      << prepared.normal_report.degenerate
      << " degenerate neighbourhoods get NaN normals: their descriptors are invalid_normal)\n";
  else if (prepared.load.missing_normals > 0)
    s << "normals: from the file (" << prepared.load.missing_normals
      << " NaN: those points get invalid_normal descriptors and are no neighbours)\n";
  else
    s << "normals: from the file\n";
  return s.str();
}

}  // namespace graspd::commands
