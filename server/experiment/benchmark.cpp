// benchmark.cpp — see benchmark.h. Training reuses the experiment's data stage and grid search;
// the test plans one sweep with k-means candidates and executes all of it, then each planner's
// ranking is read against those outcomes.
#include "server/experiment/benchmark.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <stdexcept>

#include "core/common/fnv1a.h"
#include "core/learning/grid_search.h"
#include "physics/objects/object_library.h"
#include "server/experiment/attempt_features.h"
#include "server/experiment/experiment_setup.h"
#include "server/experiment/frame_planning.h"
#include "server/experiment/grasp_dataset.h"
#include "server/experiment/grasp_planners.h"
#include "server/experiment/shard_files.h"

namespace graspd {
namespace {

// The largest model file read (an SVM of every training attempt is a few megabytes).
constexpr std::size_t kMaxModelFileBytes = std::size_t{256} << 20;

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// The paper's four-roll sweep of `objects` with the request's seed, poses and physics.
PaperSweep four_roll_sweep(const proto::BenchmarkRequest& request,
                           const std::vector<std::string>& objects,
                           const BenchmarkEnvironment& env) {
  proto::SweepRequest sweep = proto::benchmark_training_sweep(request);
  sweep.paper_objects = objects;
  return four_roll_paper_sweep(sweep, env.objects_dir, env.cache_dir, env.confined, env.notes);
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
        experiment_training_set(data, data.front().angles, row, options, cache);
    models[row] =
        cache.search(data.front().angles, row, train.set, experiment_search_params(options)).model;
  }
  return models;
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

void add_tally(PlannerTally& into, const PlannerTally& part) {
  into.poses += part.poses;
  into.top_successes += part.top_successes;
  into.picks += part.picks;
  into.pick_successes += part.pick_successes;
}

void add_planner(PlannerResult& into, PlannerResult part) {
  for (const auto& [object, t] : part.by_object) add_tally(into.by_object[object], t);
  add_tally(into.pooled, part.pooled);
  into.planning_s.insert(into.planning_s.end(), part.planning_s.begin(), part.planning_s.end());
  for (auto& picks : part.picks) into.picks.push_back(std::move(picks));
}

// One fold's result added to the whole: its poses, tallies, times and picks.
void add_fold(BenchmarkResult& whole, BenchmarkResult fold) {
  for (const std::string& name : fold.test_objects) whole.test_objects.push_back(name);
  whole.training_attempts += fold.training_attempts;
  whole.training_executed += fold.training_executed;
  whole.training_s += fold.training_s;
  whole.test_s += fold.test_s;
  for (BenchmarkPose& pose : fold.poses) whole.poses.push_back(std::move(pose));
  for (PlannerResult& part : fold.planners) {
    // Found before `part` is moved from: the argument's order of evaluation is unspecified.
    PlannerResult& into = planner_named(whole.planners, part.planner);
    add_planner(into, std::move(part));
  }
  add_planner(whole.upper_bound, std::move(fold.upper_bound));
}

bool wants(const proto::BenchmarkRequest& request, const std::string& kind) {
  return std::find(request.planners.begin(), request.planners.end(), kind) !=
         request.planners.end();
}

// The training stage: the four-roll sweep of the training objects, one model per row.
void train_stage(const proto::BenchmarkRequest& request, const std::vector<std::string>& objects,
                 const BenchmarkEnvironment& env, BenchmarkResult& result) {
  const auto training_start = Clock::now();
  std::vector<PaperSweep> training{four_roll_sweep(request, objects, env)};
  for (const SweepObject& o : training.front().config.objects)
    result.train_objects.push_back(o.object->name);
  GraspDataCallbacks stoppable;
  stoppable.cancel = env.stop;
  if (env.progress)  // the training data: the first half of a fold
    stoppable.progress = [&](const std::string&, std::size_t done, std::size_t total) {
      env.progress(total ? 0.5 * static_cast<double>(done) / static_cast<double>(total) : 0.0);
    };
  std::vector<AngleSetData> data;
  try {
    data = collect_grasp_data(training, env.threads, stoppable);
  } catch (const std::runtime_error&) {
    throw_if_stopped(env.stop);  // a cancel says Cancelled; anything else is what it was
    throw;
  }
  result.training_attempts = data.front().records.size();
  for (const GraspRecord& r : data.front().records)
    result.training_executed += r.outcome != GraspOutcome::unfeasible;
  result.models = train_models(request, data, result.train_objects, env.threads, env.stop);
  result.training_s = seconds_since(training_start);
}

// The benchmark with leave_one_out: one fold per member of the set, pooled.
BenchmarkResult leave_one_out(const proto::BenchmarkRequest& request,
                              const BenchmarkEnvironment& env) {
  std::vector<std::string> members;
  for (const std::string& set : request.leave_one_out)
    for (const std::string& member : expand_object_set(set, env.objects_dir))
      members.push_back(member);
  if (members.size() < 2) throw std::invalid_argument("'leave_one_out' needs at least two objects");
  BenchmarkResult whole;
  whole.request = request;
  for (std::size_t f = 0; f < members.size(); ++f) {
    const std::string& held_out = members[f];
    throw_if_stopped(env.stop);
    BenchmarkEnvironment fold_env = env;
    if (env.progress)
      fold_env.progress = [&env, f, n = members.size()](double within) {
        env.progress((static_cast<double>(f) + within) / static_cast<double>(n));
      };
    proto::BenchmarkRequest fold = request;
    fold.leave_one_out.clear();
    fold.test = {held_out};
    for (const std::string& other : members)
      if (other != held_out) fold.train.push_back(other);
    add_fold(whole, run_benchmark(fold, fold_env));
  }
  whole.train_objects = whole.test_objects;  // each trained on all the others
  return whole;
}

// The models the planners use: the given one, or those trained here (none when no planner
// needs one). Fills the result's training fields and its rows.
std::map<std::string, SvmModel> planner_models(const proto::BenchmarkRequest& request,
                                               const std::vector<std::string>& test,
                                               const BenchmarkEnvironment& env,
                                               BenchmarkResult& result) {
  if (env.model) {
    result.request.rows = {env.model->row};
    if (env.model->train_objects) {
      check_unseen(*env.model->train_objects, object_names(test, env.objects_dir, "test"));
      result.train_objects = *env.model->train_objects;
    } else if (env.notes) {
      env.notes->push_back("the model " + env.model->name +
                           " does not say what it was trained on: the test objects are taken "
                           "as unseen");
    }
    const std::string judged_by = request.physics.is_object()
                                      ? request.physics.value("success_model", "grasp_fix")
                                      : std::string("grasp_fix");
    if (env.model->success_model && *env.model->success_model != judged_by && env.notes)
      env.notes->push_back("the model " + env.model->name + " learned labels judged by " +
                           *env.model->success_model + ", and this benchmark judges its picks by " +
                           judged_by + ": it ranks grasps for another success model");
    return {{env.model->row, env.model->svm}};
  }
  if (!wants(request, "model") && !wants(request, "antipodal+model")) {
    result.request.rows.clear();
    return {};
  }
  const std::vector<std::string> train =
      request.train.empty() ? std::vector<std::string>{"can", "drill"} : request.train;
  check_unseen(object_names(train, env.objects_dir, "train"),
               object_names(test, env.objects_dir, "test"));
  train_stage(request, train, env, result);
  return result.models;
}

// The test poses and their candidates: each object planned as a sweep of its own, so that an
// object's candidates (their k-means seeds follow the pose's slot in its sweep) do not depend on
// which other objects are tested beside it.
SweepPlan candidate_plan(const proto::BenchmarkRequest& request,
                         const std::vector<std::string>& test, const BenchmarkEnvironment& env,
                         std::vector<std::string>& test_names) {
  const PaperSweep sweep = four_roll_sweep(request, test, env);
  SweepPlan plan;
  plan.physics = sweep.config.physics;
  for (const SweepObject& object : sweep.config.objects) {
    test_names.push_back(object.object->name);
    SweepConfig alone = sweep.config;
    alone.sampler = GraspSampler::kmeans;
    alone.objects = {object};
    alone.objects.front().points_per_pose.assign(object.start_orientations.size(),
                                                 request.candidate_points);
    SweepPlan part = plan_sweep(alone, env.threads);
    const std::size_t first_pose = plan.poses.size();
    for (PlannedPose& pose : part.poses) plan.poses.push_back(std::move(pose));
    for (std::size_t a = 0; a < part.attempts.size(); ++a) {
      plan.attempts.push_back(std::move(part.attempts[a]));
      plan.attempt_pose.push_back(first_pose + part.attempt_pose[a]);
    }
  }
  return plan;
}

}  // namespace

void check_benchmark_request(const proto::BenchmarkRequest& request) {
  // Either may be left out: training defaults to the can and the drill, testing to the hammer.
  if (!request.leave_one_out.empty() && (!request.train.empty() || !request.test.empty()))
    throw std::invalid_argument("'leave_one_out' replaces 'train' and 'test'");
  check_feature_rows(request.rows);
  const std::vector<std::string>& kinds = proto::benchmark_planner_kinds();
  for (const std::string& kind : request.planners)
    if (std::find(kinds.begin(), kinds.end(), kind) == kinds.end())
      throw std::invalid_argument("'planners': unknown planner '" + kind +
                                  "' (random, antipodal, model, antipodal+model)");
  if (!request.model.empty() && !request.train.empty())
    throw std::invalid_argument("'model' and 'train' exclude each other: the model is trained");
  if (!request.model.empty() && !request.leave_one_out.empty())
    throw std::invalid_argument(
        "'model' and 'leave_one_out' exclude each other: leave one out trains a model per fold");
}

std::size_t BenchmarkPose::successes() const {
  return static_cast<std::size_t>(std::count_if(
      candidates.begin(), candidates.end(),
      [](const BenchmarkCandidate& c) { return c.outcome == GraspOutcome::success; }));
}

std::size_t BenchmarkPose::unfeasible() const {
  return static_cast<std::size_t>(std::count_if(
      candidates.begin(), candidates.end(),
      [](const BenchmarkCandidate& c) { return c.outcome == GraspOutcome::unfeasible; }));
}

BenchmarkResult run_benchmark(const proto::BenchmarkRequest& request,
                              const BenchmarkEnvironment& env) {
  check_benchmark_request(request);
  if (request.model.empty() != !env.model)
    throw std::invalid_argument("'model' names a model the caller has not read (or none)");
  if (!request.leave_one_out.empty()) return leave_one_out(request, env);
  const std::vector<std::string> test =
      request.test.empty() ? std::vector<std::string>{"hammer"} : request.test;
  BenchmarkResult result;
  result.request = request;
  const std::map<std::string, SvmModel> models = planner_models(request, test, env, result);

  const auto test_start = Clock::now();
  const SweepPlan plan = candidate_plan(request, test, env, result.test_objects);
  SweepCallbacks sweep_callbacks;
  sweep_callbacks.cancel = env.stop;
  const double test_from = models.empty() || env.model ? 0.0 : 0.5;  // after training, if any
  if (env.progress)
    sweep_callbacks.progress = [&](std::size_t done, std::size_t total) {
      env.progress(test_from +
                   (1.0 - test_from) *
                       (total ? static_cast<double>(done) / static_cast<double>(total) : 0.0));
    };
  const std::vector<std::optional<GraspRecord>> records =
      run_sweep(plan, env.threads, sweep_callbacks);
  throw_if_stopped(env.stop);

  AntipodalParams antipodal;
  antipodal.friction_cone_deg = request.friction_cone_deg;
  antipodal.max_opening_m = plan.physics.max_opening_m;
  antipodal.finger_length_m = plan.physics.finger_length_m;
  antipodal.grasp_depth_m = plan.physics.grasp_depth_m;
  const bool filtering = wants(request, "antipodal") || wants(request, "antipodal+model");
  for (std::size_t p = 0, first = 0; p < plan.poses.size(); ++p) {
    throw_if_stopped(env.stop);
    std::size_t end = first;
    while (end < plan.attempts.size() && plan.attempt_pose[end] == p) ++end;
    const std::vector<GraspInput> inputs(plan.attempts.begin() + static_cast<long>(first),
                                         plan.attempts.begin() + static_cast<long>(end));
    BenchmarkPose pose{plan.poses[p].object, plan.poses[p].pose_name, plan.poses[p].cloud, {}};
    std::vector<bool> succeeded;
    for (std::size_t i = first; i < end; ++i) {
      const GraspInput& in = plan.attempts[i];
      pose.candidates.push_back(
          {in.cloud_index, in.point, in.normal, in.roll_deg, records[i]->outcome});
      succeeded.push_back(records[i]->outcome == GraspOutcome::success);
    }
    const PointCloud& cloud = *plan.poses[p].cloud;
    // Each planner's time is its ranking's: the sensing and the candidates are shared.
    auto plan_with = [&](const std::string& name, double seconds,
                         const std::vector<std::size_t>& order) {
      PlannerResult& planner = planner_named(result.planners, name);
      tally(planner, pose.object, order, succeeded, request.top_k);
      planner.planning_s.push_back(seconds);
    };
    if (wants(request, "random")) {
      const auto start = Clock::now();
      const auto order = random_ranking(
          inputs.size(), request.seed * 1000003u + fnv1a(pose.object + "/" + pose.pose));
      plan_with("random", seconds_since(start), order);
    }
    std::vector<AntipodalScore> filter;
    double antipodal_s = 0.0;
    if (filtering) {
      const auto start = Clock::now();
      filter = antipodal_scores(cloud, inputs, antipodal);
      std::vector<double> alignment;
      for (const AntipodalScore& s : filter) alignment.push_back(s.alignment);
      const auto order = filtered_ranking(filter, alignment);
      antipodal_s = seconds_since(start);
      if (wants(request, "antipodal")) plan_with("antipodal", antipodal_s, order);
    }
    std::vector<GraspQuery> queries;
    for (const GraspInput& in : inputs) queries.push_back({in.cloud_index, in.normal, in.roll_deg});
    for (const auto& [row, model] : models) {
      const auto start = Clock::now();
      const std::vector<double> scores =
          model_scores(model, grasp_features(cloud, queries, row, env.threads), row);
      const double model_s = seconds_since(start);
      if (wants(request, "model")) plan_with("model:" + row, model_s, score_ranking(scores));
      if (wants(request, "antipodal+model"))
        plan_with("antipodal+model:" + row, antipodal_s + model_s,
                  filtered_ranking(filter, scores));
    }
    std::vector<double> oracle;
    for (const bool s : succeeded) oracle.push_back(s ? 1.0 : 0.0);
    tally(result.upper_bound, pose.object, score_ranking(oracle), succeeded, request.top_k);
    result.poses.push_back(std::move(pose));
    first = end;
  }
  result.test_s = seconds_since(test_start);
  return result;
}

GivenModel model_from_file(const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path file(path);
  GivenModel model;
  model.name = path;
  const std::string stem = file.stem().string();
  const std::size_t cut = stem.find('_');
  model.row = cut == std::string::npos ? "" : stem.substr(cut + 1);
  if (!is_feature_row(model.row))
    throw std::invalid_argument("'model': " + path +
                                " is not named as the experiment names its models "
                                "(<train angles>_<row>.model, such as 4_dch.model)");
  std::string text;
  try {
    text = read_file_bytes(file, kMaxModelFileBytes);
  } catch (const std::runtime_error& e) {
    throw std::invalid_argument("'model': cannot read the model file '" + path + "': " + e.what());
  }
  try {
    model.svm = parse_svm_model(text);
  } catch (const std::exception& e) {
    throw std::invalid_argument("'model': " + path + " is not a model file: " + e.what());
  }
  // REPORT/models/4_dch.model: REPORT/results.json says what it was trained on.
  const fs::path results = file.parent_path().parent_path() / "results.json";
  if (file.parent_path().filename() == "models" && fs::is_regular_file(results)) {
    const nlohmann::json json = nlohmann::json::parse(read_file_bytes(results), nullptr,
                                                      /*allow_exceptions=*/false);
    // An experiment's report says it in its configuration, a benchmark's at the top.
    if (json.is_object() && json.contains("configuration") &&
        json["configuration"].contains("train_objects"))
      model.train_objects = json["configuration"]["train_objects"].get<std::vector<std::string>>();
    else if (json.is_object() && json.contains("train_objects"))
      model.train_objects = json["train_objects"].get<std::vector<std::string>>();
    if (json.is_object() && json.contains("configuration") && json["configuration"].is_object()) {
      const nlohmann::json physics = json["configuration"].value("physics", nlohmann::json{});
      model.success_model = physics.is_object() ? physics.value("success_model", "grasp_fix")
                                                : std::string("grasp_fix");
    }
  }
  return model;
}

}  // namespace graspd
