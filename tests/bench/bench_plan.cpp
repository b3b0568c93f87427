// bench_plan.cpp — grasp.plan's work on a full 640×480 frame, side by side: every pixel that saw
// something (the table included) × 4 rolls on one thread, as planning ran before, against the
// object's points only (support plane removed by RANSAC) thinned to one per 1 cm cube, on
// --threads threads. The scene is cloud.capture's: the can standing on the Gazebo table, seen
// from the default camera, normals estimated as the server estimates a cloud's. Prints the
// candidate counts, the median seconds of each and their ratio, and the best picks.
//
//   bench_plan --model REPORT/models/4_dch.model [--repeats N] [--threads T] [--baseline-repeats M]
//
// Not a test: real work, printed figures, no assertions.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "core/features/normals.h"
#include "physics/objects/object_library.h"
#include "physics/sensing/resting_capture.h"
#include "server/experiment/frame_planning.h"

namespace {

using namespace graspd;
using Clock = std::chrono::steady_clock;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

template <class F>
double timed(F run, int repeats) {
  std::vector<double> seconds;
  for (int r = 0; r < repeats; ++r) {
    const auto start = Clock::now();
    run();
    seconds.push_back(std::chrono::duration<double>(Clock::now() - start).count());
  }
  return median(seconds);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("grasp.plan on a full frame: every pixel against the object's thinned points");
  std::string model_file, row = "dch";
  int repeats = 5, baseline_repeats = 1, threads = 2;
  app.add_option("--model", model_file, "a model file the experiment wrote (4_dch.model)")
      ->required();
  app.add_option("--row", row, "the model's feature row");
  app.add_option("--repeats", repeats, "runs of the new path (median)");
  app.add_option("--baseline-repeats", baseline_repeats, "runs of the every-pixel path");
  app.add_option("--threads", threads, "threads of the new path");
  CLI11_PARSE(app, argc, argv);

  std::ifstream in(model_file);
  std::ostringstream text;
  text << in.rdbuf();
  const SvmModel model = parse_svm_model(text.str());
  const std::string objects = GRASPD_DATA_DIR "/objects";
  const LoadedObject can = load_object("can", objects);
  const LoadedObject table = load_object("table", objects);
  DepthCameraParams camera;
  RestingCapture scene = capture_resting_object(can.mesh, &table.mesh, {}, std::nullopt,
                                                std::nullopt, camera, threads);
  estimate_normals(scene.cloud, NormalParams{}, threads);
  const PointCloud& cloud = scene.cloud;
  std::printf("scene: the can on the table, %dx%d, %zu points with a return, %d SVs\n",
              camera.width, camera.height, cloud.size(),
              static_cast<int>(model.support_vectors.cols()));

  FramePlanParams every;
  every.threads = 1;
  every.distinct_m = 0.0f;  // as before: no suppression
  FramePlan all;
  const double all_s =
      timed([&] { all = plan_frame(cloud, {}, model, row, every); }, baseline_repeats);

  FramePlanParams object;
  object.object_only = true;
  object.spacing_m = 0.01f;
  object.threads = threads;
  object.top_k = 5;
  FramePlan on_object;
  const double object_s =
      timed([&] { on_object = plan_frame(cloud, {}, model, row, object); }, repeats);

  std::printf("%-44s %10s %12s\n", "path", "candidates", "median s");
  std::printf("%-44s %10zu %12.3f\n", "every pixel x 4 rolls, 1 thread", all.scores.size(), all_s);
  std::printf("%-44s %10zu %12.3f\n",
              ("object only, 1 cm spacing, " + std::to_string(threads) + " threads").c_str(),
              on_object.scores.size(), object_s);
  std::printf("ratio: %.1fx faster; support plane %s, %zu inliers, %zu points above it\n",
              all_s / object_s, on_object.support->found ? "found" : "NOT found",
              on_object.support->inliers, on_object.support->above.size());
  const std::size_t angles = object.angles_deg.size();
  for (const std::size_t c : on_object.best) {
    const Eigen::Vector3f p = cloud.points.col(on_object.points[c / angles]);
    std::printf("  best: point %u at (%.3f, %.3f, %.3f) roll %.0f score %.3f\n",
                on_object.points[c / angles], p.x(), p.y(), p.z(), object.angles_deg[c % angles],
                *on_object.scores[c]);
  }
  for (std::size_t i = 0; i < std::min<std::size_t>(5, all.best.size()); ++i) {
    const std::size_t c = all.best[i];
    const Eigen::Vector3f p = cloud.points.col(all.points[c / angles]);
    std::printf("  every-pixel best %zu: (%.3f, %.3f, %.3f) roll %.0f\n", i, p.x(), p.y(), p.z(),
                every.angles_deg[c % angles]);
  }
  return 0;
}
