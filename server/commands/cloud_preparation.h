// cloud_preparation.h — the shared front half of the offline commands: read a cloud, optionally
// smooth it, and make sure it has normals (stored or estimated), reporting what was done.
#pragma once

#include <string>

#include "core/features/normals.h"
#include "core/filters/gaussian_smoothing.h"
#include "core/geometry/point_cloud.h"
#include "core/io/cloud_io.h"

namespace CLI {
class App;
}

namespace graspd::commands {

struct CloudPreparation {
  std::string path;
  std::string normals_source = "auto";  // auto | file | estimate
  std::string orientation = "auto";     // auto | sensor | outward
  NormalParams normals;
  SmoothingParams smoothing;
  bool smooth = false;  // set when --smooth-sigma is given
  int threads = 0;
};

// Registers --normals, --normal-k, --normal-radius, --normal-orientation, --smooth-sigma,
// --smooth-radius on `app`, bound to `prep`.
void add_cloud_options(CLI::App& app, CloudPreparation& prep);

struct PreparedCloud {
  PointCloud cloud;
  CloudLoadReport load;
  bool normals_estimated = false;
  NormalReport normal_report;
  double seconds_load = 0.0;
  double seconds_normals = 0.0;
};

// Reads the cloud (step 1) and gives it normals (step 2: stored, or smoothed and estimated).
// Split so that callers can check their point indices before the expensive step. Both throw
// std::runtime_error / std::invalid_argument with a user-facing message.
PreparedCloud load_cloud(const CloudPreparation& prep);
void complete_normals(const CloudPreparation& prep, PreparedCloud& prepared);

// A one-paragraph human report of the load/normal steps (for stderr).
std::string describe_preparation(const PreparedCloud& prepared);

}  // namespace graspd::commands
