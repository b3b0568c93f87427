// experiment_job.cpp — a sweep job's attempts, then a learning task over their records.
#include "server/daemon/experiment_job.h"

#include <filesystem>
#include <mutex>
#include <regex>

#include "physics/experiments/attempt_features.h"
#include "server/common/experiment_report.h"
#include "server/daemon/service_error.h"
#include "server/daemon/sweep_job.h"

namespace graspd::server {
namespace {

using nlohmann::json;

GraspOutcome parse_outcome(const std::string& text) {
  for (const GraspOutcome o :
       {GraspOutcome::success, GraspOutcome::failed, GraspOutcome::unfeasible})
    if (text == to_string(o)) return o;
  throw std::runtime_error("a stored record has the unknown outcome '" + text + "'");
}

GraspReason parse_reason(const std::string& text) {
  for (int r = 0; r <= static_cast<int>(GraspReason::out_of_reach); ++r)
    if (text == to_string(static_cast<GraspReason>(r))) return static_cast<GraspReason>(r);
  return GraspReason::none;
}

class ExperimentWork : public JobWork {
 public:
  std::unique_ptr<SweepWork> sweep;
  ExperimentRun settings;  // everything but data and results
  std::filesystem::path report_dir;
  std::string report_name;
  int threads = 0;

  std::size_t plan() override {
    const std::size_t attempts = sweep->plan();
    std::lock_guard lock(mutex_);
    outcomes_.assign(attempts, std::nullopt);
    return attempts + 1;
  }

  json run(std::size_t task) override {
    if (task < sweep->index.size()) return sweep->run(task);
    return learn();
  }

  [[nodiscard]] std::vector<std::string> objects() const override { return sweep->objects(); }
  [[nodiscard]] bool runs_last(std::size_t task) const override {
    return task == sweep->index.size();
  }
  [[nodiscard]] bool wants_records() const override { return true; }
  void recorded(std::size_t task, const json& record) override {
    std::lock_guard lock(mutex_);
    if (task >= outcomes_.size()) return;  // the learning task's own record
    outcomes_[task] = {parse_outcome(record.value("outcome", "")),
                       parse_reason(record.value("reason", "none"))};
  }

 private:
  json learn() {
    ExperimentRun run = settings;
    {
      std::lock_guard lock(mutex_);
      std::size_t task = 0;
      for (std::size_t part = 0; part < sweep->plans.size(); ++part) {
        AngleSetData set{sweep->parts[part].angle_set_name, sweep->plans[part], {}};
        for (const GraspInput& in : set.plan.attempts) {
          if (!outcomes_.at(task))
            throw std::runtime_error("attempt " + std::to_string(task) + " has no record");
          GraspRecord r;
          r.object = in.object->name;
          r.object_pose = in.object_pose;
          r.point = in.point;
          r.normal = in.normal;
          r.roll_deg = in.roll_deg;
          r.grasp_point = in.grasp_point;
          r.cloud_index = in.cloud_index;
          std::tie(r.outcome, r.reason) = *outcomes_[task++];
          r.physics = set.plan.physics;
          set.records.push_back(std::move(r));
        }
        run.data.push_back(std::move(set));
      }
    }
    run.physics = run.data.front().plan.physics;
    ExperimentCache features(threads);
    run.results = run_experiments(run.data, paper_experiments(), run.options, features);
    const std::vector<std::string> notes = write_experiment_report(run, features, report_dir);
    json models = json::array();
    for (const std::string& model : model_names(run)) models.push_back(model);
    return {{"results", experiment_results_json(run)},
            {"report_dir", "reports/" + report_name},
            {"models", models},
            {"notes", notes}};
  }

  std::mutex mutex_;
  std::vector<std::optional<std::pair<GraspOutcome, GraspReason>>> outcomes_;
};

template <typename T>
T value_of(const json& params, const char* key, T fallback) {
  try {
    return params.value(key, fallback);
  } catch (const json::exception&) {
    refuse_params(std::string("'") + key + "' has the wrong type");
  }
}

}  // namespace

std::string default_report_name(const json& params) {
  return std::string("experiment-") + (value_of(params, "scaled", false) ? "scaled" : "paper") +
         "-seed" + std::to_string(value_of(params, "seed", std::uint64_t{1}));
}

std::unique_ptr<JobWork> make_experiment_job(const json& params, const ObjectRegistry& registry,
                                             TaskPool& pool, const Limits& limits) {
  static const std::set<std::string> known{"scaled",    "object_set", "seed",  "noise",
                                           "physics",   "rows",       "folds", "grid",
                                           "bootstrap", "report",     "name",  "smoothing"};
  for (const auto& [key, _] : params.items())
    if (!known.count(key)) refuse_params("'" + key + "' is not an experiment.start parameter");
  json sweep_params{{"paper", true}};
  for (const char* key : {"scaled", "object_set", "seed", "noise", "physics", "smoothing"})
    if (params.contains(key)) sweep_params[key] = params[key];
  auto work = std::make_unique<ExperimentWork>();
  work->sweep = make_sweep_job(sweep_params, registry, pool, limits);
  work->threads = pool.workers();

  ExperimentRun& s = work->settings;
  s.configuration = value_of(params, "scaled", false) ? "scaled" : "paper";
  s.object_set = value_of(params, "object_set", std::string("schulz2017"));
  s.seed = value_of(params, "seed", std::uint64_t{1});
  s.noise = value_of(params, "noise", false);
  s.smoothing = smoothing_of(params);
  if (params.contains("rows")) {
    if (!params["rows"].is_array() || params["rows"].empty())
      refuse_params("'rows' must be a list of feature rows");
    for (const json& row : params["rows"]) {
      if (!row.is_string() || !is_feature_row(row.get<std::string>()))
        refuse_params("'rows': " + row.dump() +
                      " is not a feature row (dch, shot, spin, fpfh, shot+roll, "
                      "spin+roll, fpfh+roll, roll)");
      s.options.rows.push_back(row.get<std::string>());
    }
  }
  s.options.seed = s.seed;
  s.options.threads = work->threads;
  s.options.search.folds = value_of(params, "folds", 10);
  s.options.bootstrap_resamples = value_of(params, "bootstrap", 2000);
  const std::string grid = value_of(params, "grid", std::string("authors"));
  if (grid != "authors" && grid != "extended")
    refuse_params("'grid' must be \"authors\" or \"extended\"");
  s.options.search.grid = grid == "extended" ? SvmGrid::extended() : SvmGrid::authors();
  if (s.options.search.folds < 2 || s.options.search.folds > 100)
    refuse_params("'folds' must be 2…100");
  if (s.options.bootstrap_resamples < 1 || s.options.bootstrap_resamples > 100000)
    refuse_params("'bootstrap' must be 1…100000");

  work->report_name = value_of(params, "report", default_report_name(params));
  if (!std::regex_match(work->report_name, std::regex("[A-Za-z0-9_-][A-Za-z0-9_.-]{0,63}")))
    refuse_params("'report' must be a directory name of 1…64 letters, digits, '.', '_' or '-'");
  work->report_dir = registry.context().data_dir / "reports" / work->report_name;
  return work;
}

}  // namespace graspd::server
