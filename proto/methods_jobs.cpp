// methods_jobs.cpp — the method table's entries for sweep.start, experiment.start and
// benchmark.start (their parameters are the request tables of requests.h), experiment.results,
// benchmark.results and the job.* methods.
#include <string>

#include "proto/method_groups.h"
#include "proto/requests.h"

namespace graspd::proto::method_groups {

using nlohmann::json;
using T = ParamType;

namespace {

// A job start's answer; `warnings` names physics overrides that change no outcome.
json started_schema() {
  return object_schema(
      {{"job", "string"}, {"state", "string"}, {"created", "boolean"}, {"warnings?", "array"}});
}

}  // namespace

void job_methods(std::vector<MethodSpec>& m) {
  m.push_back({"sweep.start",
               "start a grasp sweep job; returns its id at once",
               with_submit_params(request_params(sweep_request_table())),
               started_schema(),
               {kNotFound, kLimit, kConflict, kStopping},
               false});
  m.push_back(
      {"experiment.start",
       "start the paper's learning experiment as a job: its attempts, then the SVMs and ROC",
       with_submit_params(request_params(experiment_request_table())),
       started_schema(),
       {kLimit, kConflict, kPath, kStopping},
       false});
  m.push_back({"experiment.results",
               "a finished experiment's results.json, report directory and model ids",
               {job_id()},
               object_schema({{"job", "string"},
                              {"results", "object"},
                              {"report_dir", "string"},
                              {"models", "array"},
                              {"model_sha256", "object"},
                              {"notes", "array"}}),
               {kNotFound, kConflict},
               false});
  m.push_back(
      {"benchmark.start",
       "start the closed-loop benchmark as a job: models trained, every planner's picks executed",
       with_submit_params(request_params(benchmark_request_table())),
       started_schema(),
       {kNotFound, kLimit, kConflict, kStopping},
       false});
  m.push_back({"benchmark.results",
               "a finished benchmark's results (success@1 and @k per planner) and notes",
               {job_id()},
               object_schema({{"job", "string"},
                              {"results", "object"},
                              {"report_dir", "string"},
                              {"notes", "array"}}),
               {kNotFound, kConflict},
               false});
  m.push_back({"job.status",
               "a job's state and progress",
               {job_id()},
               job_status_schema(),
               {kNotFound},
               false});
  m.push_back({"job.list",
               "every job, oldest first",
               {choice(param("state", T::string, "only jobs in this state"),
                       {"queued", "running", "succeeded", "failed", "cancelled"})},
               object_schema({{"jobs", "array"}}),
               {},
               false});
  m.push_back({"job.cancel",
               "cancel a job; attempts already running finish and are kept",
               {job_id()},
               job_status_schema(/*with_cancel_requested=*/true),
               {kNotFound},
               false});
  m.push_back(
      {"job.results",
       "a page of a job's attempt records, in plan order",
       {job_id(), with_default(ranged(param("offset", T::integer, "first record"), 0, {}), 0),
        with_default(ranged(param("limit", T::integer, "records per page"), 1, 1000), 100)},
       object_schema({{"job", "string"},
                      {"state", "string"},
                      {"offset", "integer"},
                      {"count", "integer"},
                      {"total", "integer|null"},
                      {"done", "integer"},
                      {"records", "array"},
                      {"next_offset", "integer|null"}}),
       {kNotFound},
       false});
  m.push_back({"job.subscribe",
               "send job.progress notifications about this job to this connection",
               {job_id()},
               job_status_schema(),
               {kNotFound},
               false});
  m.push_back({"job.unsubscribe",
               "stop job.progress notifications",
               {job_id()},
               object_schema({{"job", "string"}, {"subscribed", "boolean"}}),
               {kNotFound},
               false});
}

}  // namespace graspd::proto::method_groups
