// benchmark_job.cpp — see benchmark_job.h.
#include "server/daemon/benchmark_job.h"

#include "proto/requests.h"
#include "server/daemon/service_error.h"
#include "server/experiment/benchmark.h"
#include "server/experiment/experiment_setup.h"

namespace graspd::server {
namespace {

using nlohmann::json;

class BenchmarkWork : public JobWork {
 public:
  proto::BenchmarkRequest request;
  std::string objects_dir, cache_dir;
  int threads = 0;

  std::size_t plan() override { return 1; }

  json run(std::size_t) override {
    std::vector<std::string> notes;
    const BenchmarkResult result = run_benchmark(request, objects_dir, cache_dir, threads, &notes,
                                                 &stop_requested, /*confined=*/true);
    return {{"results", benchmark_json(result)}, {"notes", notes}};
  }

  [[nodiscard]] std::vector<std::string> objects() const override { return {}; }
};

}  // namespace

std::unique_ptr<JobWork> make_benchmark_job(const json& params, const ObjectRegistry& registry,
                                            TaskPool& pool) {
  auto work = std::make_unique<BenchmarkWork>();
  try {
    work->request = proto::request_from_json(proto::benchmark_request_table(), params);
    for (const auto* list :
         {&work->request.train, &work->request.test, &work->request.leave_one_out})
      check_object_names(*list);
    check_object_choice(work->request.train, work->request.test, work->request.leave_one_out);
    check_feature_rows(work->request.rows);
  } catch (const std::invalid_argument& e) {
    refuse_params(e.what());
  } catch (const json::exception& e) {
    refuse_params(std::string("a benchmark parameter has the wrong type: ") + e.what());
  }
  work->objects_dir = registry.context().objects_dir;
  work->cache_dir = registry.context().cache_dir;
  work->threads = pool.workers();
  return work;
}

}  // namespace graspd::server
