// experiment_setup.h — an experiment request (proto/requests.h) as the run it describes: the
// one place the experiment is put together, for `graspd experiment` and the server's
// experiment job alike.
//
// experiment_settings gives the run before its data (configuration, objects, seed, noise,
// smoothing, and the learning options: rows, folds, grid, bootstrap, seed, threads);
// paper_sweep_options and configure_sweeps give its grasp sweeps (the paper's configuration,
// with the request's seed, noise, smoothing and physics overrides). The data stage runs those
// sweeps (grasp_dataset.h, or the server's tasks), then run_experiments learns
// (grasp_experiment.h). Pure apart from what they are given; thread-safe.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "physics/sweeps/paper_sweeps.h"
#include "proto/requests.h"
#include "server/experiment/experiment_json.h"

namespace graspd {

// Throws std::invalid_argument naming the parameter for a row, grid or object set that is not
// one, for train without test (or the reverse), and for a test object also trained on. Object
// sets are expanded in objects_dir to name the objects.
ExperimentRun experiment_settings(const proto::ExperimentRequest& request, int threads,
                                  const std::string& objects_dir);

// The names of the objects a train or test list stands for (object sets expanded in
// objects_dir). Throws std::invalid_argument naming `what` ("train") for one that is not there.
std::vector<std::string> object_names(const std::vector<std::string>& specs,
                                      const std::string& objects_dir, const char* what);

// Throws std::invalid_argument naming the first test object that is also trained on.
void check_unseen(const std::vector<std::string>& train_names,
                  const std::vector<std::string>& test_names);

// The object choice of an experiment or benchmark request: leave_one_out without train and
// test, train together with test. Throws std::invalid_argument naming the parameter.
void check_object_choice(const std::vector<std::string>& train,
                         const std::vector<std::string>& test,
                         const std::vector<std::string>& leave_one_out);

// Throws std::invalid_argument ("'rows': unknown row …") for a name that is not a feature row.
void check_feature_rows(const std::vector<std::string>& rows);

// Throws std::invalid_argument unless every entry is a stock name or a relative path that does
// not climb out of the objects folder (what a server's client may name).
void check_object_names(const std::vector<std::string>& specs);

// The request's smoothing as the sensor pipeline's; nullopt when it has none.
std::optional<SmoothingParams> smoothing_params(const std::optional<proto::SmoothingRequest>& s);

// The paper's sweeps a paper request names (its object set, scaled or not, or its own
// objects), to be planned by paper_sweeps. `confined` (the server): the objects must lie in
// objects_dir (check_object_names), meshes included. Throws std::invalid_argument for an
// unknown object set or an object name a server refuses.
PaperSweepOptions paper_sweep_options(const proto::SweepRequest& request,
                                      const std::string& objects_dir, const std::string& cache_dir,
                                      bool confined = false);

// The request's paper sweep with the rolls 0, 45, 90 and 135° only (paper_sweep_options and
// configure_sweeps applied): what the benchmark trains on and senses its test poses with.
PaperSweep four_roll_paper_sweep(const proto::SweepRequest& request, const std::string& objects_dir,
                                 const std::string& cache_dir, bool confined,
                                 std::vector<std::string>* notes);

// Applies the request's seed (sampling and noise), noise, smoothing and physics overrides to
// every sweep. Throws std::invalid_argument ("physics.NAME …") for an override that is not a
// parameter or out of its range.
void configure_sweeps(std::vector<PaperSweep>& sweeps, const proto::SweepRequest& request);

// inert_physics_notes (physics_params.h) for a request's `physics` overrides, by the physics
// table's names, on the defaults every sweep, experiment and benchmark starts from. None for
// overrides that do not apply (the run itself refuses those, with the reason).
std::vector<std::string> physics_override_notes(const nlohmann::json& overrides);

}  // namespace graspd
