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
// others, and the folds' poses and tallies are pooled.
//
// Deterministic: the same request and seed give the same picks and counts for any thread count
// (timings aside).
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "core/common/cancellation.h"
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
  std::vector<double> planning_s;               // per pose (empty for the oracle)
  std::vector<std::vector<std::size_t>> picks;  // per pose: candidate indices in its plan
};

struct BenchmarkPose {
  std::string object, pose;
  std::size_t candidates = 0, candidate_successes = 0, unfeasible = 0;
};

struct BenchmarkResult {
  int k = 3;
  std::vector<std::string> train_objects, test_objects;
  std::size_t training_attempts = 0, training_executed = 0;
  std::vector<BenchmarkPose> poses;
  std::vector<PlannerResult> planners;
  double training_s = 0.0, test_s = 0.0;
};

// Throws std::invalid_argument for an unknown row, a test object also trained on, or an
// object that cannot be loaded (naming it); passes on what learning throws (one class only).
// `notes` (optional) receives the objects' warnings and resting-pose surveys.
// `confined` (the server): objects must lie in objects_dir, meshes included
// (paper_sweep_options). With `stop`, throws Cancelled (core/common/cancellation.h) between
// attempts, trainings and poses once it is set.
BenchmarkResult run_benchmark(const proto::BenchmarkRequest& request,
                              const std::string& objects_dir, const std::string& cache_dir,
                              int threads, std::vector<std::string>* notes = nullptr,
                              StopFlag stop = nullptr, bool confined = false);

// The result as JSON: settings, poses, and per planner the tallies with their intervals and
// the planning times.
nlohmann::json benchmark_json(const BenchmarkResult& result);

// The pooled table, one planner a line.
void print_benchmark(std::ostream& out, const BenchmarkResult& result);

}  // namespace graspd
