// benchmark.h — the closed-loop grasp benchmark: what the grasps a planner picks achieve when
// they are executed on objects it never saw.
//
// Training: the paper's protocol on the training objects (their resting poses, or the paper's
// poses for the can, the drill and the hammer), the 4-roll set; per feature row an SVM chosen by
// the experiment's grid search (grasp_experiment.h). Test: every resting pose of every test
// object is sensed from the PR2's head; the candidates are candidate_points grasp points
// (k-means on the object's points: the known table is left out) × the rolls 0, 45, 90 and 135°.
// Every candidate is executed once with the experiment's protocol and success model (that gives
// the upper bound, and since an attempt is deterministic, each pick's outcome is its
// candidate's). Planners (grasp_planners.h), each picking its k best per pose:
//   random                 seeded uniform order;
//   antipodal              the friction-cone test, passing candidates by alignment;
//   model:ROW              the row's SVM decision values;
//   antipodal+model:ROW    the antipodal filter, ranked by the model (GPD's two stages);
//   best candidate         the oracle: successful candidates first (what any ranking could
//                          reach with these candidates).
// Reported per planner, per test object and pooled: success@1 (the top pick of each pose,
// n = poses) and success@k (all k picks, n = poses × k), each with Wilson's 95% interval;
// unfeasible picks count as failures. Planning time per pose (features and scoring; the
// sensing and the candidates are shared) as median and p95.
//
// With leave_one_out, each object of the set is tested on in turn by models trained on all the
// others, and the folds' poses and tallies are pooled. With a given model (a file the
// experiment wrote, or the server's model id) nothing is trained and the model planners are its
// row's; planners that need no model (random, antipodal) need no training either.
//
// Deterministic: the same request and seed give the same picks and counts for any thread count
// (timings aside).
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/common/cancellation.h"
#include "core/geometry/point_cloud.h"
#include "core/learning/svm_classifier.h"
#include "physics/simulation/grasp_attempt.h"
#include "proto/requests.h"

namespace graspd {

struct PlannerTally {
  std::size_t poses = 0, top_successes = 0;
  std::size_t picks = 0, pick_successes = 0;
};

struct PlannerResult {
  std::string planner;
  std::map<std::string, PlannerTally> by_object;
  PlannerTally pooled;
  std::vector<double> planning_s;               // per pose (empty for the upper bound)
  std::vector<std::vector<std::size_t>> picks;  // per pose: candidate indices in its plan
};

// One executed candidate: the sensed point (world frame, metres), its outward normal, the roll.
struct BenchmarkCandidate {
  std::uint32_t cloud_index = 0;  // in its pose's sensed cloud (graspd execute --point)
  Eigen::Vector3f point, normal;
  double roll_deg = 0.0;
  GraspOutcome outcome = GraspOutcome::unfeasible;
};

struct BenchmarkPose {
  std::string object, pose;
  std::shared_ptr<const PointCloud> cloud;  // the sensed object points the planners saw
  std::vector<BenchmarkCandidate> candidates;
  [[nodiscard]] std::size_t successes() const;
  [[nodiscard]] std::size_t unfeasible() const;
};

// A trained model given instead of training: its row, and the objects it was trained on when
// known (then the test objects must be others).
struct GivenModel {
  std::string name;  // as the request named it
  std::string row;
  SvmModel svm;
  std::optional<std::vector<std::string>> train_objects;
  // The success model its training labels were judged by ("grasp_fix", "hold"), when its
  // report says (REPORT/results.json's configuration.physics; grasp_fix, the default, when
  // that names none).
  std::optional<std::string> success_model;
};

struct BenchmarkResult {
  proto::BenchmarkRequest request;
  std::vector<std::string> train_objects, test_objects;
  std::size_t training_attempts = 0, training_executed = 0;
  std::vector<BenchmarkPose> poses;
  std::vector<PlannerResult> planners;
  PlannerResult upper_bound;               // "best candidate": successful candidates first
  std::map<std::string, SvmModel> models;  // per row, trained here (none with leave_one_out)
  double training_s = 0.0, test_s = 0.0;
};

// Where a benchmark runs: the folders, the workers, and what the caller brings.
struct BenchmarkEnvironment {
  std::string objects_dir, cache_dir;
  int threads = 0;
  std::vector<std::string>* notes = nullptr;  // objects' warnings, resting-pose surveys
  StopFlag stop = nullptr;  // throws Cancelled between attempts, trainings and poses once set
  bool confined = false;    // the server: objects inside objects_dir, meshes included
  std::optional<GivenModel> model;  // the request's `model`, read by the caller
  // How far the benchmark has come, 0…1 (training, then the test poses; fold by fold with
  // leave_one_out), called from the thread that runs it.
  std::function<void(double)> progress;
};

// Throws std::invalid_argument naming the parameter for an unknown planner or row, a model
// with training objects or leave_one_out, or leave_one_out with train or test.
void check_benchmark_request(const proto::BenchmarkRequest& request);

// Throws what check_benchmark_request throws, and std::invalid_argument for a test object also
// trained on (by the given model too), a model whose dimension is not its row's, or an object
// that cannot be loaded (naming it); passes on what learning throws (one class only).
// `environment.model` must be given exactly when the request names a model.
BenchmarkResult run_benchmark(const proto::BenchmarkRequest& request,
                              const BenchmarkEnvironment& environment);

// The request's `model` read from a file the experiment wrote (REPORT/models/4_dch.model): the
// row from its name, the training objects from REPORT/results.json when it is there. Throws
// std::invalid_argument naming the file when it cannot be read or its name has no row.
GivenModel model_from_file(const std::string& path);

}  // namespace graspd
