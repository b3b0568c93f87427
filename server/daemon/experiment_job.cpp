// experiment_job.cpp — a sweep job's attempts, then a learning task over their records: the
// four experiments, or with `leave_one_out` every object held out in turn (leave_one_out.h).
#include "server/daemon/experiment_job.h"

#include <filesystem>
#include <mutex>

#include "core/common/cancellation.h"
#include "server/daemon/report_folders.h"
#include "server/daemon/service_error.h"
#include "server/daemon/sweep_job.h"
#include "server/experiment/attempt_features.h"
#include "server/experiment/experiment_report.h"
#include "server/experiment/experiment_setup.h"
#include "server/experiment/grasp_record_json.h"
#include "server/experiment/leave_one_out.h"

namespace graspd::server {
namespace {

using nlohmann::json;

class ExperimentWork : public JobWork {
 public:
  std::unique_ptr<SweepWork> sweep;
  proto::ExperimentRequest request;
  ExperimentRun settings;  // everything but data and results
  std::filesystem::path data_dir;
  std::string report_name;  // "" until bind() gives the default
  bool named_by_client = false;
  int threads = 0;

  void bind(const std::string& job) override {
    job_ = job;
    if (report_name.empty()) report_name = default_report_name(job, request);
  }
  [[nodiscard]] std::vector<std::string> claims() const override {
    if (report_name.empty()) return {};
    return {"reports/" + report_name};
  }
  // A resumed job may find its own folder, published just before a crash: publish_report
  // replaces that one (its job.json names this job). Only a new job is refused a taken name.
  void admit() const override {
    if (named_by_client) check_report_name_free(data_dir, report_name);
  }

  std::size_t plan() override {
    const std::size_t attempts = sweep->plan();
    std::lock_guard lock(mutex_);
    outcomes_.assign(attempts, std::nullopt);
    return attempts + 1;
  }

  json run(std::size_t task) override {
    if (task < sweep->index.size()) return sweep->run(task);
    if (!learned_) learned_ = learn();
    return publish(*learned_);
  }

  [[nodiscard]] std::vector<std::string> objects() const override { return sweep->objects(); }
  [[nodiscard]] bool runs_last(std::size_t task) const override {
    return task == sweep->index.size();
  }
  [[nodiscard]] bool wants_records() const override { return true; }
  void check_stored(std::size_t task, const json& record) const override {
    if (task < sweep->index.size()) return sweep->check_stored(task, record);
    // The learning task's own record (an attempt's there: a plan of another size stored it).
    if (!record.contains("results") || !record.contains("report_dir"))
      throw std::runtime_error("record " + std::to_string(task) +
                               " is an attempt's, where this plan has its learning task");
  }
  void recorded(std::size_t task, const json& record) override {
    std::lock_guard lock(mutex_);
    if (task >= outcomes_.size()) return;  // the learning task's own record
    try {
      outcomes_[task] = outcome_of(record);
    } catch (const std::invalid_argument& e) {  // said by the learning, which then fails
      if (bad_record_.empty()) bad_record_ = "record " + std::to_string(task) + ": " + e.what();
    }
  }

 private:
  // What the learning computed, kept so that a report the disk refused is written again
  // without learning again.
  struct Learned {
    ExperimentRun run;
    std::unique_ptr<ExperimentCache> features;
    std::optional<LeaveOneOutResult> leave_one_out;  // with request.leave_one_out
  };

  Learned learn() {
    Learned out{settings, std::make_unique<ExperimentCache>(threads, &stop_requested), {}};
    ExperimentRun& run = out.run;
    {
      std::lock_guard lock(mutex_);
      if (!bad_record_.empty()) throw std::runtime_error(bad_record_);
      std::size_t task = 0;
      for (std::size_t part = 0; part < sweep->plans.size(); ++part) {
        AngleSetData set{sweep->parts[part].angle_set, sweep->plans[part], {}};
        for (const GraspInput& in : set.plan.attempts) {
          if (!outcomes_.at(task))
            throw std::runtime_error("attempt " + std::to_string(task) + " has no record");
          GraspRecord r = planned_record(in, set.plan.physics);
          std::tie(r.outcome, r.reason) = *outcomes_[task++];
          set.records.push_back(std::move(r));
        }
        run.data.push_back(std::move(set));
      }
    }
    run.physics = run.data.front().plan.physics;
    if (!request.leave_one_out.empty()) {
      out.leave_one_out = run_leave_one_out(run.data, paper_experiments(), run.options,
                                            run.options.train_objects, *out.features);
      run.results = out.leave_one_out->pooled;  // results.json's experiments are the pooled ones
      return out;
    }
    run.results = run_experiments(run.data, paper_experiments(), run.options, *out.features);
    return out;
  }

  json publish(Learned& learned) {
    WrittenReport written;
    const std::string folder = publish_report(
        data_dir, job_, report_name, !named_by_client,
        [&](const ConfinedDir& dir) {
          if (learned.leave_one_out)  // no models: each fold trained its own
            written.notes = write_leave_one_out_report(learned.run, *learned.leave_one_out, dir);
          else
            written = write_experiment_report(learned.run, *learned.features, dir);
        },
        [&] { throw_if_stopped(&stop_requested); });
    json models = json::array(), digests = json::object();
    json results = experiment_results_json(learned.run);
    if (learned.leave_one_out)
      results["leave_one_out"] = leave_one_out_json(*learned.leave_one_out);
    else
      for (const std::string& model : model_names(learned.run)) {
        models.push_back(model);
        digests[model] = written.model_sha256.at(model);
      }
    return {{"results", results},
            {"report_dir", "reports/" + folder},
            {"models", models},
            {"model_sha256", digests},
            {"notes", written.notes}};
  }

  std::string job_;
  std::optional<Learned> learned_;  // only the learning task touches it
  std::mutex mutex_;
  std::vector<std::optional<std::pair<GraspOutcome, GraspReason>>> outcomes_;
  std::string bad_record_;  // the first record whose outcome could not be read
};

}  // namespace

std::string default_report_name(const std::string& job, const proto::ExperimentRequest& request) {
  return job + "-" + to_string(paper_configuration(request.scaled)) +
         (request.leave_one_out.empty() ? "" : "-leave-one-out") + "-seed" +
         std::to_string(request.seed);
}

std::unique_ptr<JobWork> make_experiment_job(const json& params, const ObjectRegistry& registry,
                                             TaskPool& pool, const Limits& limits) {
  auto work = std::make_unique<ExperimentWork>();
  try {
    work->request = proto::request_from_json(proto::experiment_request_table(), params);
    work->threads = pool.workers();
    check_object_names(work->request.train);
    check_object_names(work->request.test);
    check_object_names(work->request.leave_one_out);
    work->settings =
        experiment_settings(work->request, work->threads, registry.context().objects_dir);
  } catch (const std::invalid_argument& e) {
    refuse_params(e.what());
  } catch (const json::exception& e) {
    refuse_params(std::string("an experiment parameter has the wrong type: ") + e.what());
  }
  work->sweep = make_sweep_job(proto::experiment_sweep(work->request), registry, pool, limits);
  work->data_dir = registry.context().data_dir;
  work->report_name = work->request.report;
  work->named_by_client = !work->request.report.empty();
  if (work->named_by_client && !is_report_name(work->report_name))
    refuse_params(
        "'report' must be a directory name of 1…64 letters, digits, '.', '_' or '-' that does "
        "not start with '.'");
  return work;
}

}  // namespace graspd::server
