// experiment_setup.cpp — see experiment_setup.h.
#include "server/experiment/experiment_setup.h"

#include <stdexcept>

#include "server/experiment/attempt_features.h"
#include "server/experiment/param_json.h"

namespace graspd {

std::optional<SmoothingParams> smoothing_params(const std::optional<proto::SmoothingRequest>& s) {
  if (!s) return std::nullopt;
  return SmoothingParams{static_cast<float>(s->sigma_m), static_cast<float>(s->radius_m)};
}

ExperimentRun experiment_settings(const proto::ExperimentRequest& request, int threads) {
  ExperimentRun run;
  run.configuration = request.scaled ? "scaled" : "paper";
  run.object_set = request.object_set;
  (void)parse_object_set(request.object_set);  // throws for an unknown one
  run.seed = request.seed;
  run.noise = request.noise;
  run.smoothing = smoothing_params(request.smoothing);
  for (const std::string& row : request.rows)
    if (!is_feature_row(row))
      throw std::invalid_argument("'rows': unknown row '" + row +
                                  "', not a feature row (dch, shot, spin, fpfh, shot+roll, "
                                  "spin+roll, fpfh+roll, roll)");
  run.options.rows = request.rows;
  run.options.seed = request.seed;
  run.options.threads = threads;
  run.options.bootstrap_resamples = request.bootstrap;
  run.options.search.folds = request.folds;
  const std::optional<SvmGrid> grid = svm_grid_named(request.grid);
  if (!grid) throw std::invalid_argument("'grid' must be \"authors\" or \"extended\"");
  run.options.search.grid = *grid;
  return run;
}

PaperSweepOptions paper_sweep_options(const proto::SweepRequest& request,
                                      const std::string& objects_dir,
                                      const std::string& cache_dir) {
  PaperSweepOptions options;
  options.object_set = parse_object_set(request.object_set);
  options.scaled = request.scaled;
  options.objects_dir = objects_dir;
  options.cache_dir = cache_dir;
  return options;
}

void configure_sweeps(std::vector<PaperSweep>& sweeps, const proto::SweepRequest& request) {
  if (!request.physics.is_object())
    throw std::invalid_argument("'physics' must be an object of parameter overrides");
  for (PaperSweep& sweep : sweeps) {
    SweepConfig& config = sweep.config;
    config.seed = request.seed;
    config.camera.noise.enabled = request.noise;
    config.camera.noise.seed = request.seed;
    config.smoothing = smoothing_params(request.smoothing);
    try {
      apply_overrides(physics_fields(), request.physics, config.physics);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("physics.") + e.what());
    }
  }
}

}  // namespace graspd
