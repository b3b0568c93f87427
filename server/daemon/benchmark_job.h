// benchmark_job.h — the "benchmark" job kind: the closed-loop grasp benchmark
// (server/experiment/benchmark.h) run by the server, with the same numbers as `graspd
// benchmark`.
//
// One task: it trains the models, executes every candidate of the test poses and ranks them by
// every planner. Its record is {"results": the benchmark's JSON (as `graspd benchmark --out`
// writes it), "notes": the objects' warnings and resting-pose surveys}. The objects are named in
// the server's objects folder (stock names, model folders, URDFs, object sets; no absolute path
// or `..`). A cancel or a shutdown stops it between attempts, trainings and poses; a job killed
// partway runs its task again on restart (the same inputs give the same result).
//
// Parameters: benchmark.start's (proto/requests.h BenchmarkRequest).
#pragma once

#include <memory>
#include <nlohmann/json.hpp>

#include "server/daemon/job_manager.h"
#include "server/daemon/object_registry.h"

namespace graspd::server {

// Throws ServiceError(invalid_params) for parameters that cannot run.
std::unique_ptr<JobWork> make_benchmark_job(const nlohmann::json& params,
                                            const ObjectRegistry& objects, TaskPool& pool);

}  // namespace graspd::server
