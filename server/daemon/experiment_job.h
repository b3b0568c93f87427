// experiment_job.h — the "experiment" job kind: the paper's learning experiment run by the
// server, with the same numbers as `graspd experiment` (results.json byte for byte).
//
// Its tasks are the grasp attempts of the paper's (or the scaled) configuration, exactly those
// of a sweep job with `paper: true` (sweep_job.h), and one last task that learns: it starts
// once every attempt has its record, rebuilds the data set from the plan and the records
// (after a restart, from the stored ones), runs the four experiments and writes the report
// directory (server/experiment/experiment_report.h) to DATA_DIR/reports/<report>, models included
// (report_folders.h: whole or absent, never over another folder, no link followed). Its record
// is {"results": results.json, "report_dir", "models": [names], "model_sha256": {name: hex},
// "notes"}: the digests let model.list and grasp.plan refuse a model file replaced since.
//
// The report folder belongs to the job: by default "<job>-<paper|scaled>-seed<N>" (a job id
// never repeats; a taken name gets a "-2" suffix), or the `report` name given, which is refused
// at submit when the folder exists or an unfinished job claims it. A cancel or a shutdown stops
// the learning at its next training; a cancelled job writes nothing more. A full disk while the
// report is written pauses the jobs (job_manager.h) and the writing is retried, not the
// learning.
//
// Parameters: scaled, object_set, seed, noise, physics (as sweep.start's), rows, folds, grid
// ("authors" or "extended"), bootstrap, report (a directory name).
#pragma once

#include <memory>
#include <nlohmann/json.hpp>

#include "proto/requests.h"
#include "server/daemon/config.h"
#include "server/daemon/job_manager.h"
#include "server/daemon/object_registry.h"

namespace graspd::server {

// Throws ServiceError(invalid_params or not_found) for parameters that cannot run.
std::unique_ptr<JobWork> make_experiment_job(const nlohmann::json& params,
                                             const ObjectRegistry& objects, TaskPool& pool,
                                             const Limits& limits);

// The default report directory name of job `job` with these parameters:
// <job>-<paper|scaled>-seed<N>.
std::string default_report_name(const std::string& job, const proto::ExperimentRequest& request);

}  // namespace graspd::server
