// benchmark.cpp — see benchmark.h. Training reuses the experiment's data stage and grid search;
// the test plans one sweep with k-means candidates and executes all of it, then each planner's
// ranking is read against those outcomes.
#include "server/experiment/benchmark.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <stdexcept>

#include "core/learning/grid_search.h"
#include "physics/objects/object_library.h"
#include "server/experiment/attempt_features.h"
#include "server/experiment/experiment_setup.h"
#include "server/experiment/grasp_dataset.h"
#include "server/experiment/grasp_planners.h"

namespace graspd {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// The paper's sweeps of `objects` (angle set 4 only), with the request's seed and physics.
PaperSweep four_roll_sweep(const proto::BenchmarkRequest& request,
                           const std::vector<std::string>& objects, bool scaled,
                           const std::string& objects_dir, const std::string& cache_dir,
                           bool confined, std::vector<std::string>* notes) {
  proto::SweepRequest sweep = proto::benchmark_training_sweep(request);
  sweep.paper_objects = objects;
  sweep.scaled = scaled;
  std::vector<PaperSweep> sweeps =
      paper_sweeps(paper_sweep_options(sweep, objects_dir, cache_dir, confined), notes);
  configure_sweeps(sweeps, sweep);
  sweeps.resize(1);  // "4": the rolls 0, 45, 90, 135
  return std::move(sweeps.front());
}

// One model per row, trained on the executed attempts of the training sweep.
std::map<std::string, SvmModel> train_models(const proto::BenchmarkRequest& request,
                                             const std::vector<AngleSetData>& data,
                                             const std::vector<std::string>& train_objects,
                                             int threads, StopFlag stop) {
  ExperimentOptions options;
  options.train_objects = train_objects;
  options.rows = request.rows;
  options.seed = request.seed;
  options.threads = threads;
  options.search.folds = request.folds;
  const std::optional<SvmGrid> grid = svm_grid_named(request.grid);
  if (!grid) throw std::invalid_argument("'grid' must be \"authors\" or \"extended\"");
  options.search.grid = *grid;
  ExperimentCache cache(threads, stop);
  std::map<std::string, SvmModel> models;
  for (const std::string& row : request.rows) {
    const ValidColumns train =
        experiment_training_set(data, data.front().name, row, options, cache);
    models[row] =
        cache.search(data.front().name, row, train.set, experiment_search_params(options)).model;
  }
  return models;
}

// The model's decision value per candidate; NaN where its features are not finite.
std::vector<double> model_scores(const SvmModel& model, const DescriptorSet& features) {
  std::vector<double> scores(static_cast<std::size_t>(features.values.cols()),
                             std::numeric_limits<double>::quiet_NaN());
  std::vector<Eigen::Index> finite;
  for (Eigen::Index c = 0; c < features.values.cols(); ++c)
    if (features.values.col(c).allFinite()) finite.push_back(c);
  Eigen::MatrixXf kept(features.values.rows(), static_cast<Eigen::Index>(finite.size()));
  for (std::size_t i = 0; i < finite.size(); ++i)
    kept.col(static_cast<Eigen::Index>(i)) = features.values.col(finite[i]);
  if (finite.empty()) return scores;
  const Eigen::VectorXd values = model.decision_values(kept);
  for (std::size_t i = 0; i < finite.size(); ++i)
    scores[static_cast<std::size_t>(finite[i])] = values(static_cast<Eigen::Index>(i));
  return scores;
}

void tally(PlannerResult& planner, const std::string& object, const std::vector<std::size_t>& order,
           const std::vector<bool>& succeeded, int k) {
  const std::size_t picks = std::min(order.size(), static_cast<std::size_t>(k));
  std::vector<std::size_t> chosen(order.begin(), order.begin() + static_cast<long>(picks));
  for (PlannerTally* t : {&planner.by_object[object], &planner.pooled}) {
    ++t->poses;
    if (picks > 0 && succeeded[chosen[0]]) ++t->top_successes;
    // A pose with fewer than k candidates counts its missing picks as failures.
    t->picks += static_cast<std::size_t>(k);
    for (const std::size_t c : chosen) t->pick_successes += succeeded[c];
  }
  planner.picks.push_back(std::move(chosen));
}

PlannerResult& planner_named(std::vector<PlannerResult>& planners, const std::string& name) {
  for (PlannerResult& p : planners)
    if (p.planner == name) return p;
  planners.push_back({name, {}, {}, {}, {}});
  return planners.back();
}

}  // namespace

namespace {

// One fold's result added to the whole: its poses, tallies, times and picks.
void add_fold(BenchmarkResult& whole, BenchmarkResult fold) {
  whole.k = fold.k;
  for (const std::string& name : fold.test_objects) whole.test_objects.push_back(name);
  whole.training_attempts += fold.training_attempts;
  whole.training_executed += fold.training_executed;
  whole.training_s += fold.training_s;
  whole.test_s += fold.test_s;
  for (BenchmarkPose& pose : fold.poses) whole.poses.push_back(std::move(pose));
  for (PlannerResult& part : fold.planners) {
    PlannerResult& into = planner_named(whole.planners, part.planner);
    for (const auto& [object, t] : part.by_object) into.by_object[object] = t;
    into.pooled.poses += part.pooled.poses;
    into.pooled.top_successes += part.pooled.top_successes;
    into.pooled.picks += part.pooled.picks;
    into.pooled.pick_successes += part.pooled.pick_successes;
    into.planning_s.insert(into.planning_s.end(), part.planning_s.begin(), part.planning_s.end());
    for (auto& picks : part.picks) into.picks.push_back(std::move(picks));
  }
}

}  // namespace

BenchmarkResult run_benchmark(const proto::BenchmarkRequest& request,
                              const std::string& objects_dir, const std::string& cache_dir,
                              int threads, std::vector<std::string>* notes, StopFlag stop,
                              bool confined) {
  check_object_choice(request.train, request.test, request.leave_one_out);
  check_feature_rows(request.rows);
  if (!request.leave_one_out.empty()) {
    std::vector<std::string> members;
    for (const std::string& set : request.leave_one_out)
      for (const std::string& member : expand_object_set(set, objects_dir))
        members.push_back(member);
    if (members.size() < 2)
      throw std::invalid_argument("'leave_one_out' needs at least two objects");
    BenchmarkResult whole;
    for (const std::string& held_out : members) {
      throw_if_stopped(stop);
      proto::BenchmarkRequest fold = request;
      fold.leave_one_out.clear();
      fold.test = {held_out};
      for (const std::string& other : members)
        if (other != held_out) fold.train.push_back(other);
      add_fold(whole, run_benchmark(fold, objects_dir, cache_dir, threads, notes, stop, confined));
    }
    whole.train_objects = whole.test_objects;  // each trained on all the others
    return whole;
  }
  const std::vector<std::string> train =
      request.train.empty() ? std::vector<std::string>{"can", "drill"} : request.train;
  const std::vector<std::string> test =
      request.test.empty() ? std::vector<std::string>{"hammer"} : request.test;
  check_unseen(object_names(train, objects_dir, "train"), object_names(test, objects_dir, "test"));
  BenchmarkResult result;
  result.k = request.k;

  const auto training_start = Clock::now();
  std::vector<PaperSweep> training{
      four_roll_sweep(request, train, request.scaled, objects_dir, cache_dir, confined, notes)};
  for (const SweepObject& o : training.front().config.objects)
    result.train_objects.push_back(o.object->name);
  GraspDataCallbacks stoppable;
  stoppable.cancel = stop;
  std::vector<AngleSetData> data;
  try {
    data = collect_grasp_data(training, threads, stoppable);
  } catch (const std::runtime_error&) {
    throw_if_stopped(stop);  // a cancel says Cancelled; anything else is what it was
    throw;
  }
  result.training_attempts = data.front().records.size();
  for (const GraspRecord& r : data.front().records)
    result.training_executed += r.outcome != GraspOutcome::unfeasible;
  const std::map<std::string, SvmModel> models =
      train_models(request, data, result.train_objects, threads, stop);
  result.training_s = seconds_since(training_start);

  const auto test_start = Clock::now();
  PaperSweep candidates =
      four_roll_sweep(request, test, request.scaled, objects_dir, cache_dir, confined, notes);
  SweepConfig& config = candidates.config;
  config.sampler = GraspSampler::kmeans;
  for (SweepObject& o : config.objects) {
    result.test_objects.push_back(o.object->name);
    o.points_per_pose.assign(o.start_orientations.size(), request.candidate_points);
  }
  const SweepPlan plan = plan_sweep(config, threads);
  SweepCallbacks sweep_callbacks;
  sweep_callbacks.cancel = stop;
  const std::vector<std::optional<GraspRecord>> records = run_sweep(plan, threads, sweep_callbacks);
  throw_if_stopped(stop);

  AntipodalParams antipodal;
  antipodal.friction_cone_deg = request.friction_cone_deg;
  antipodal.max_opening_m = plan.physics.max_opening_m;
  antipodal.finger_length_m = plan.physics.finger_length_m;
  antipodal.grasp_depth_m = plan.physics.grasp_depth_m;
  for (std::size_t p = 0, first = 0; p < plan.poses.size(); ++p) {
    throw_if_stopped(stop);
    std::size_t end = first;
    while (end < plan.attempts.size() && plan.attempt_pose[end] == p) ++end;
    const std::vector<GraspInput> inputs(plan.attempts.begin() + static_cast<long>(first),
                                         plan.attempts.begin() + static_cast<long>(end));
    std::vector<bool> succeeded;
    BenchmarkPose pose{plan.poses[p].object, plan.poses[p].pose_name, inputs.size(), 0, 0};
    for (std::size_t i = first; i < end; ++i) {
      succeeded.push_back(records[i]->outcome == GraspOutcome::success);
      pose.candidate_successes += succeeded.back();
      pose.unfeasible += records[i]->outcome == GraspOutcome::unfeasible;
    }
    const PointCloud& cloud = *plan.poses[p].cloud;
    // Ranks with `rank`, tallies its picks and returns the seconds the ranking took.
    auto timed = [&](PlannerResult& planner, auto rank) {
      const auto start = Clock::now();
      const std::vector<std::size_t> order = rank();
      planner.planning_s.push_back(seconds_since(start));
      tally(planner, pose.object, order, succeeded, request.k);
      return planner.planning_s.back();
    };
    timed(planner_named(result.planners, "random"),
          [&] { return random_ranking(inputs.size(), request.seed * 1000003u + p); });
    std::vector<AntipodalScore> filter;
    const double antipodal_s = timed(planner_named(result.planners, "antipodal"), [&] {
      filter = antipodal_scores(cloud, inputs, antipodal);
      std::vector<double> alignment;
      for (const AntipodalScore& s : filter) alignment.push_back(s.alignment);
      return filtered_ranking(filter, alignment);
    });
    std::vector<GraspQuery> queries;
    for (const GraspInput& in : inputs) queries.push_back({in.cloud_index, in.normal, in.roll_deg});
    for (const std::string& row : request.rows) {
      std::vector<double> scores;
      const double model_s = timed(planner_named(result.planners, "model:" + row), [&] {
        scores = model_scores(models.at(row), grasp_features(cloud, queries, row, threads));
        return score_ranking(scores);
      });
      PlannerResult& two_stage = planner_named(result.planners, "antipodal+model:" + row);
      tally(two_stage, pose.object, filtered_ranking(filter, scores), succeeded, request.k);
      two_stage.planning_s.push_back(antipodal_s + model_s);
    }
    std::vector<double> oracle;
    for (const bool s : succeeded) oracle.push_back(s ? 1.0 : 0.0);
    tally(planner_named(result.planners, "best candidate"), pose.object, score_ranking(oracle),
          succeeded, request.k);
    result.poses.push_back(pose);
    first = end;
  }
  result.test_s = seconds_since(test_start);
  return result;
}

namespace {

double fraction(std::size_t part, std::size_t whole) {
  return whole ? static_cast<double>(part) / static_cast<double>(whole) : 0.0;
}

nlohmann::json tally_json(const PlannerTally& t) {
  const auto [top_low, top_high] = wilson_interval(t.top_successes, t.poses);
  const auto [k_low, k_high] = wilson_interval(t.pick_successes, t.picks);
  return {{"poses", t.poses},
          {"top_successes", t.top_successes},
          {"success_at_1", fraction(t.top_successes, t.poses)},
          {"success_at_1_ci", {top_low, top_high}},
          {"picks", t.picks},
          {"pick_successes", t.pick_successes},
          {"success_at_k", fraction(t.pick_successes, t.picks)},
          {"success_at_k_ci", {k_low, k_high}}};
}

// The q-quantile of `values` (nearest rank); 0 for none.
double quantile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(values.size())));
  return values[std::min(values.size() - 1, rank == 0 ? 0 : rank - 1)];
}

}  // namespace

nlohmann::json benchmark_json(const BenchmarkResult& result) {
  nlohmann::json poses = nlohmann::json::array();
  for (const BenchmarkPose& p : result.poses)
    poses.push_back({{"object", p.object},
                     {"pose", p.pose},
                     {"candidates", p.candidates},
                     {"candidate_successes", p.candidate_successes},
                     {"unfeasible", p.unfeasible}});
  nlohmann::json planners = nlohmann::json::object();
  for (const PlannerResult& planner : result.planners) {
    nlohmann::json entry = tally_json(planner.pooled);
    for (const auto& [object, t] : planner.by_object) entry["objects"][object] = tally_json(t);
    if (!planner.planning_s.empty())
      entry["planning_s"] = {{"median", quantile(planner.planning_s, 0.5)},
                             {"p95", quantile(planner.planning_s, 0.95)}};
    entry["picks_per_pose"] = planner.picks;
    planners[planner.planner] = std::move(entry);
  }
  return {{"k", result.k},
          {"train_objects", result.train_objects},
          {"test_objects", result.test_objects},
          {"training_attempts", result.training_attempts},
          {"training_executed", result.training_executed},
          {"poses", poses},
          {"planners", planners}};
}

void print_benchmark(std::ostream& out, const BenchmarkResult& result) {
  std::size_t candidates = 0, successes = 0;
  for (const BenchmarkPose& p : result.poses)
    candidates += p.candidates, successes += p.candidate_successes;
  char line[256];
  std::snprintf(
      line, sizeof line, "%zu test poses, %zu candidates executed, %zu successful (%.0f%%)\n",
      result.poses.size(), candidates, successes, 100.0 * fraction(successes, candidates));
  out << line;
  std::snprintf(line, sizeof line, "%-22s %18s %20s %14s\n", "planner", "success@1",
                ("success@" + std::to_string(result.k)).c_str(), "plan ms p50");
  out << line;
  for (const PlannerResult& p : result.planners) {
    const PlannerTally& t = p.pooled;
    const auto [a_low, a_high] = wilson_interval(t.top_successes, t.poses);
    const auto [k_low, k_high] = wilson_interval(t.pick_successes, t.picks);
    const std::string planning =
        p.planning_s.empty() ? "-"
                             : std::to_string(quantile(p.planning_s, 0.5) * 1000.0).substr(0, 6);
    std::snprintf(line, sizeof line, "%-22s %3zu/%-3zu %.2f-%.2f %4zu/%-4zu %.2f-%.2f %14s\n",
                  p.planner.c_str(), t.top_successes, t.poses, a_low, a_high, t.pick_successes,
                  t.picks, k_low, k_high, planning.c_str());
    out << line;
  }
}

}  // namespace graspd
