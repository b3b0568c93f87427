// requests.h — the job requests, one struct each, described once by their tables
// (request_table.h): what sweep.start and experiment.start take, with every default stated as
// a member initialiser below and every range in requests.cpp's table. The server reads them
// with request_from_json, graspd and graspctl make their flags from the same tables
// (request_flags.h), and the method table publishes them (methods.cpp).
//
// The structs hold wire values (names, lists, JSON overrides); the layers below turn them into
// their own types (physics parameters by the physics table, feature rows, grids). Plain data.
#pragma once

#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "proto/request_table.h"

namespace graspd::proto {

// Gaussian smoothing of sensed clouds before their normals: sigma and the neighbourhood radius.
struct SmoothingRequest {
  double sigma_m = 0.0;
  double radius_m = 0.0;  // on the wire, 2 sigma when left out
};

// One object of a sweep: a mesh object the server holds, its start orientations and how many
// grasp points to sample on each.
struct SweepObjectRequest {
  std::string object;
  std::vector<std::array<double, 3>> poses_rpy;  // [roll, pitch, yaw] radians; empty: upright
  int points_per_pose = 5;
};

struct SweepRequest {
  std::vector<SweepObjectRequest> objects;  // or `paper`
  bool paper = false;                       // the paper's data set (its 4- and 5-angle sweeps)
  std::string object_set = "schulz2017";    // paper: whose objects
  bool scaled = false;                      // paper: every pose, finer sampling (>= 10x)
  // paper: these objects (stock names, model folders, URDFs, object sets) instead of the set's
  // can, drill and hammer; others than those three are swept in up to rest_poses resting poses.
  std::vector<std::string> paper_objects;
  int rest_poses = 3;
  std::vector<double> angles_deg;  // empty: 0, 45, 90, 135
  std::uint64_t seed = 1;
  bool noise = false;
  nlohmann::json physics = nlohmann::json::object();  // overrides, by the physics table's names
  std::string name;
  // Not a sweep.start parameter: set by an experiment, whose sensed clouds it smooths.
  std::optional<SmoothingRequest> smoothing;
};

struct ExperimentRequest {
  bool scaled = false;
  std::string object_set = "schulz2017";
  // The objects trained on and tested on (empty: the paper's can and drill → hammer); each a
  // stock name, a model folder, a URDF or an object set. The test objects must be unseen.
  std::vector<std::string> train, test;
  // Instead of train and test: each of these objects held out in turn (`graspd experiment`).
  std::vector<std::string> leave_one_out;
  int rest_poses = 3;  // resting poses swept per object other than the paper's three
  std::uint64_t seed = 1;
  bool noise = false;
  std::optional<SmoothingRequest> smoothing;
  nlohmann::json physics = nlohmann::json::object();
  std::vector<std::string> rows;  // feature rows; empty: every one
  int folds = 10;
  std::string grid = "authors";
  int bootstrap = 2000;
  std::string report;  // its report folder's name; empty: the job's own default
  std::string name;
};

// The closed-loop benchmark: models trained on `train` (or the one `model` names), then on every
// resting pose of every `test` object, each planner picks its top_k best candidates
// (candidate_points grasp points × the 4 rolls) and every pick is executed
// (server/experiment/benchmark.h).
struct BenchmarkRequest {
  std::vector<std::string> train, test;  // empty: the paper's can and drill → hammer
  // Instead of train and test: each of these objects tested on in turn, trained on the others.
  std::vector<std::string> leave_one_out;
  // Instead of training: a model the experiment trained. For `graspd benchmark` its file
  // (REPORT/models/4_dch.model: the row is the name's part after '_'), for the server a model
  // id as model.list gives it (job-3/4_dch).
  std::string model;
  std::string object_set = "schulz2017";
  bool scaled = false;  // the training data's configuration
  int poses = 3;        // resting poses per object other than the paper's three
  // Planner kinds: "model" and "antipodal+model" give one planner per row. The best-candidate
  // upper bound is always reported.
  std::vector<std::string> planners{"random", "antipodal", "model", "antipodal+model"};
  std::vector<std::string> rows{"dch"};
  int top_k = 3;
  int candidate_points = 32;
  double friction_cone_deg = 20.0;
  std::uint64_t seed = 1;
  int folds = 10;
  std::string grid = "authors";
  nlohmann::json physics = nlohmann::json::object();
};

// Grasps a user chose, executed as the benchmark executes its candidates: the object in one
// of its resting poses (the paper's poses for the can, the drill and the hammer), sensed from
// the PR2's head exactly as the benchmark's test poses are (the same request fields give the
// same cloud), each point × each roll attempted once with the experiment's protocol.
struct ExecuteRequest {
  std::string object;  // a stock name, a model folder, a URDF (in the objects folder)
  std::string pose;    // a resting pose's name (rest1, …; upright, …); empty: the first
  std::vector<std::int64_t> points;  // indices into the sensed cloud (candidates.csv's)
  std::vector<double> coordinates;   // or x,y,z per grasp: the nearest sensed point, metres
  std::vector<double> angles_deg{0.0};
  std::string object_set = "schulz2017";
  bool scaled = false;
  int poses = 3;  // resting poses found (the names the benchmark gives them)
  std::uint64_t seed = 1;
  nlohmann::json physics = nlohmann::json::object();
  bool with_cloud = false;  // the server: the sensed cloud in the answer (base64 float32)
};

// The planner kinds a benchmark knows, in report order.
const std::vector<std::string>& benchmark_planner_kinds();

const RequestTable<SweepRequest>& sweep_request_table();
const RequestTable<BenchmarkRequest>& benchmark_request_table();
const RequestTable<ExperimentRequest>& experiment_request_table();
const RequestTable<ExecuteRequest>& execute_request_table();

// The grasp sweep an experiment runs: the paper's configuration under its settings.
SweepRequest experiment_sweep(const ExperimentRequest& request);

// The grasp sweep a benchmark trains on: the paper's protocol on its training objects.
SweepRequest benchmark_training_sweep(const BenchmarkRequest& request);

// The sweep whose poses an execute request senses: the benchmark's test sweep of its object.
SweepRequest execute_sweep(const ExecuteRequest& request);

// The smoothing member as its parameter reads it ({sigma_m, radius_m}, radius default 2 sigma):
// throws std::invalid_argument naming the member when it is not an object of those two in
// range (sigma in (0, 0.1], radius in (0, 0.2] metres).
SmoothingRequest smoothing_from_json(const nlohmann::json& value);

}  // namespace graspd::proto
