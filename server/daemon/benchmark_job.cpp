// benchmark_job.cpp — see benchmark_job.h.
#include "server/daemon/benchmark_job.h"

#include <filesystem>

#include "proto/requests.h"
#include "server/daemon/report_folders.h"
#include "server/daemon/service_error.h"
#include "server/experiment/benchmark_report.h"
#include "server/experiment/experiment_setup.h"

namespace graspd::server {
namespace {

using nlohmann::json;

class BenchmarkWork : public JobWork {
 public:
  proto::BenchmarkRequest request;
  std::string objects_dir, cache_dir;
  std::filesystem::path data_dir;
  int threads = 0;
  StoredModelLookup stored_model;

  void bind(const std::string& job) override {
    job_ = job;
    report_name_ = job + "-benchmark-seed" + std::to_string(request.seed);
  }
  [[nodiscard]] std::vector<std::string> claims() const override {
    return {"reports/" + report_name_};
  }

  std::size_t plan() override { return 1; }

  json run(std::size_t) override {
    std::vector<std::string> notes;
    BenchmarkEnvironment environment;
    environment.objects_dir = objects_dir;
    environment.cache_dir = cache_dir;
    environment.threads = threads;
    environment.notes = &notes;
    environment.stop = &stop_requested;
    environment.confined = true;
    environment.progress = [this](double f) { task_progress = f; };
    if (!request.model.empty()) environment.model = stored_model(request.model);
    const BenchmarkResult result = run_benchmark(request, environment);
    const std::string folder = publish_report(
        data_dir, job_, report_name_, /*numbered=*/true,
        [&](const ConfinedDir& dir) { write_benchmark_report(result, dir); },
        [&] { throw_if_stopped(&stop_requested); });
    return {
        {"results", benchmark_json(result)}, {"report_dir", "reports/" + folder}, {"notes", notes}};
  }

  [[nodiscard]] std::vector<std::string> objects() const override { return {}; }

 private:
  std::string job_, report_name_;
};

}  // namespace

std::unique_ptr<JobWork> make_benchmark_job(const json& params, const ObjectRegistry& registry,
                                            TaskPool& pool, StoredModelLookup stored_model) {
  auto work = std::make_unique<BenchmarkWork>();
  try {
    work->request = proto::request_from_json(proto::benchmark_request_table(), params);
    for (const auto* list :
         {&work->request.train, &work->request.test, &work->request.leave_one_out})
      check_object_names(*list);
    check_benchmark_request(work->request);
  } catch (const std::invalid_argument& e) {
    refuse_params(e.what());
  } catch (const json::exception& e) {
    refuse_params(std::string("a benchmark parameter has the wrong type: ") + e.what());
  }
  work->objects_dir = registry.context().objects_dir;
  work->cache_dir = registry.context().cache_dir;
  work->data_dir = registry.context().data_dir;
  work->threads = pool.workers();
  work->stored_model = std::move(stored_model);
  return work;
}

}  // namespace graspd::server
