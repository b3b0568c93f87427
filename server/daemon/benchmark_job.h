// benchmark_job.h — the "benchmark" job kind: the closed-loop grasp benchmark
// (server/experiment/benchmark.h) run by the server, with the same numbers as `graspd
// benchmark`.
//
// One task: it trains the models (or reads the stored one `model` names), executes every
// candidate of the test poses, ranks them by every planner and writes the report folder
// (benchmark_report.h) to DATA_DIR/reports/<job>-benchmark-seed<N> (a taken name gets "-2", …;
// written aside and renamed into place, as an experiment's: report_folders.h). Its record is
// {"results": the report's results.json, "report_dir": "reports/<name>", "notes": the objects'
// warnings and resting-pose surveys}. Its progress while it runs is JobWork::task_progress. The
// objects are named in the server's objects folder (stock names, model folders, URDFs, object sets;
// no absolute path or `..`). A cancel or a shutdown stops it between attempts, trainings and poses;
// a job killed partway runs its task again on restart (the same inputs give the same result).
//
// Parameters: benchmark.start's (proto/requests.h BenchmarkRequest).
#pragma once

#include <functional>
#include <memory>
#include <nlohmann/json.hpp>

#include "server/daemon/job_manager.h"
#include "server/daemon/object_registry.h"
#include "server/experiment/benchmark.h"

namespace graspd::server {

// A stored model by its id (stored_models.h); called by the job's task, never by the factory.
using StoredModelLookup = std::function<GivenModel(const std::string& id)>;

// Throws ServiceError(invalid_params) for parameters that cannot run.
std::unique_ptr<JobWork> make_benchmark_job(const nlohmann::json& params,
                                            const ObjectRegistry& objects, TaskPool& pool,
                                            StoredModelLookup stored_model);

}  // namespace graspd::server
