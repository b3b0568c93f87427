// experiment_setup.cpp — see experiment_setup.h.
#include "server/experiment/experiment_setup.h"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "physics/objects/object_library.h"

#include "server/experiment/attempt_features.h"
#include "server/experiment/param_json.h"

namespace graspd {

std::optional<SmoothingParams> smoothing_params(const std::optional<proto::SmoothingRequest>& s) {
  if (!s) return std::nullopt;
  return SmoothingParams{static_cast<float>(s->sigma_m), static_cast<float>(s->radius_m)};
}

// The names of the objects a train or test list stands for (object sets expanded).
std::vector<std::string> object_names(const std::vector<std::string>& specs,
                                      const std::string& objects_dir, const char* what) {
  std::vector<std::string> names;
  for (const std::string& set : specs) {
    try {
      for (const std::string& spec : expand_object_set(set, objects_dir))
        names.push_back(object_name_of(spec, objects_dir));
    } catch (const std::exception& e) {
      throw std::invalid_argument(std::string("'") + what + "': " + e.what());
    }
  }
  return names;
}

void check_unseen(const std::vector<std::string>& train_names,
                  const std::vector<std::string>& test_names) {
  for (const std::string& name : test_names)
    if (std::count(train_names.begin(), train_names.end(), name))
      throw std::invalid_argument("'test' names " + name +
                                  ", which 'train' names too: test objects must be unseen");
}

void check_object_names(const std::vector<std::string>& specs) {
  for (const std::string& spec : specs) {
    const std::filesystem::path path(spec);
    const bool climbs = std::any_of(path.begin(), path.end(),
                                    [](const std::filesystem::path& part) { return part == ".."; });
    if (spec.empty() || path.is_absolute() || climbs)
      throw std::invalid_argument("object '" + spec +
                                  "' must be a stock name or a path inside the objects folder");
  }
}

void check_object_choice(const std::vector<std::string>& train,
                         const std::vector<std::string>& test,
                         const std::vector<std::string>& leave_one_out) {
  if (!leave_one_out.empty() && (!train.empty() || !test.empty()))
    throw std::invalid_argument("'leave_one_out' replaces 'train' and 'test'");
  if (train.empty() != test.empty())
    throw std::invalid_argument("'train' and 'test' go together (neither: the paper's objects)");
}

void check_feature_rows(const std::vector<std::string>& rows) {
  for (const std::string& row : rows)
    if (!is_feature_row(row))
      throw std::invalid_argument("'rows': unknown row '" + row +
                                  "', not a feature row (dch, shot, spin, fpfh, shot+roll, "
                                  "spin+roll, fpfh+roll, roll)");
}

ExperimentRun experiment_settings(const proto::ExperimentRequest& request, int threads,
                                  const std::string& objects_dir) {
  ExperimentRun run;
  check_object_choice(request.train, request.test, request.leave_one_out);
  check_feature_rows(request.rows);
  if (!request.leave_one_out.empty()) {
    // Every object is trained on and tested on, in different folds (leave_one_out.h).
    run.options.train_objects = object_names(request.leave_one_out, objects_dir, "leave_one_out");
    run.options.test_objects = run.options.train_objects;
    if (run.options.train_objects.size() < 2)
      throw std::invalid_argument("'leave_one_out' needs at least two objects");
  }
  if (!request.train.empty()) {
    run.options.train_objects = object_names(request.train, objects_dir, "train");
    run.options.test_objects = object_names(request.test, objects_dir, "test");
    check_unseen(run.options.train_objects, run.options.test_objects);
  }
  run.configuration = paper_configuration(request.scaled);
  // Objects of one's choice are no named set (as their sweeps record it): no paper counts
  // beside theirs in the report.
  const bool chosen = !request.train.empty() || !request.leave_one_out.empty();
  run.object_set = chosen ? "custom" : request.object_set;
  (void)parse_object_set(request.object_set);  // throws for an unknown one
  run.seed = request.seed;
  run.noise = request.noise;
  run.smoothing = smoothing_params(request.smoothing);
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
                                      const std::string& objects_dir, const std::string& cache_dir,
                                      bool confined) {
  PaperSweepOptions options;
  options.object_set = parse_object_set(request.object_set);
  options.scaled = request.scaled;
  options.objects_dir = objects_dir;
  options.cache_dir = cache_dir;
  options.objects = request.paper_objects;
  options.resting.max_poses = request.rest_poses;
  options.resting.seed = request.seed;
  if (confined && !options.objects.empty()) {
    check_object_names(options.objects);
    options.confine_to = std::filesystem::canonical(objects_dir);
    // Resolved in the objects folder, never against the server's working directory.
    for (std::string& object : options.objects)
      if (!is_paper_object_name(object)) object = (options.confine_to / object).string();
  }
  return options;
}

std::vector<std::string> physics_override_notes(const nlohmann::json& overrides) {
  if (!overrides.is_object() || overrides.empty()) return {};
  PhysicsParams physics;
  try {
    apply_overrides(physics_fields(), overrides, physics);
  } catch (const std::exception&) {
    return {};
  }
  std::vector<std::string> given;
  for (const auto& item : overrides.items()) given.push_back(item.key());
  return inert_physics_notes(physics, given);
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

PaperSweep four_roll_paper_sweep(const proto::SweepRequest& request, const std::string& objects_dir,
                                 const std::string& cache_dir, bool confined,
                                 std::vector<std::string>* notes) {
  std::vector<PaperSweep> sweeps =
      paper_sweeps(paper_sweep_options(request, objects_dir, cache_dir, confined), notes);
  configure_sweeps(sweeps, request);
  sweeps.resize(1);  // "4": the rolls 0, 45, 90, 135
  return std::move(sweeps.front());
}

}  // namespace graspd
