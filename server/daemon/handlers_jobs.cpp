// handlers_jobs.cpp — sweep.start, experiment.start and .results, benchmark.start and .results,
// and the job.* methods: the
// wire form of jobs (job_manager.h does the work and knows nothing of it), including the
// job.progress notification its subscribers are sent.
#include <spdlog/spdlog.h>

#include "proto/jsonrpc.h"
#include "server/daemon/dispatcher.h"
#include "server/daemon/stored_models.h"
#include "server/experiment/experiment_setup.h"

namespace graspd::server {
namespace {

using nlohmann::json;
using proto::ErrorCode;
using proto::RpcError;

template <class T>
json optional_json(const std::optional<T>& value) {
  return value ? json(*value) : json(nullptr);
}

// job.status's result; job.list, job.subscribe and job.progress send the same.
json status_json(const JobStatus& s) {
  json out = {{"job", s.job},
              {"kind", to_string(s.kind)},
              {"name", s.name},
              {"state", to_string(s.state)},
              {"total", optional_json(s.total)},
              {"done", s.done},
              {"outcomes",
               {{"success", s.outcomes.success},
                {"failed", s.outcomes.failed},
                {"unfeasible", s.outcomes.unfeasible}}},
              {"created_at", s.created_at_s},
              {"started_at", optional_json(s.started_at_s)},
              {"finished_at", optional_json(s.finished_at_s)}};
  if (!s.error.empty()) out["error"] = s.error;
  if (!s.client_key.empty()) out["client_key"] = s.client_key;
  if (!s.paused.empty()) out["paused"] = s.paused;
  if (s.task_progress) out["task_progress"] = *s.task_progress;
  return out;
}

// job.results' result: a page of records, each with its task index as "attempt".
json results_json(JobRecords page) {
  json records = json::array();
  std::int64_t last = page.offset - 1;
  for (auto& [index, record] : page.records) {
    record["attempt"] = index;
    records.push_back(std::move(record));
    last = index;
  }
  const bool more = static_cast<std::int64_t>(records.size()) == page.limit;
  return {{"job", page.status.job},
          {"state", to_string(page.status.state)},
          {"offset", page.offset},
          {"count", records.size()},
          {"total", optional_json(page.status.total)},
          {"done", page.status.done},
          {"records", std::move(records)},
          {"next_offset", more ? json(last + 1) : json(nullptr)}};
}

// An experiment's or a benchmark's outcome is its last record (experiment_job.h,
// benchmark_job.h).
json job_outcome(Services& s, const std::string& id, JobKind kind) {
  const JobStatus status = s.jobs.status(id);
  if (status.kind != kind)
    throw RpcError(ErrorCode::invalid_params,
                   id + " is a " + to_string(status.kind) + " job, not " +
                       (kind == JobKind::experiment ? "an " : "a ") + to_string(kind));
  if (status.state != JobState::succeeded)
    throw RpcError(
        ErrorCode::conflict,
        id + " is " + to_string(status.state) +
            (status.state == JobState::running
                 ? " (" + std::to_string(status.done) + " of " +
                       (status.total ? std::to_string(*status.total) : "?") + " tasks done)"
                 : std::string()));
  JobRecords last = s.jobs.results(id, *status.total - 1, 1);
  json record = std::move(last.records.at(0).second);
  record["job"] = id;
  return record;
}

}  // namespace

void add_job_handlers(HandlerTable& table, Services& s) {
  s.jobs.set_progress_encoder([](const JobStatus& status) {
    return proto::to_line(proto::make_notification("job.progress", status_json(status)));
  });
  // sweep.start and experiment.start: the job's parameters are the request's, less its
  // transport options.
  const auto starter = [&s](JobKind kind) {
    return [&s, kind](const json& params, ClientSession& session) {
      json job_params = params;
      job_params.erase("client_key");
      job_params.erase("subscribe");
      const JobSubmission submitted =
          s.jobs.submit(kind, job_params, params.value("client_key", ""));
      if (submitted.created)
        s.log->info("{} ({}) queued by connection {}", submitted.job, to_string(kind), session.id);
      if (params.value("subscribe", false))
        s.jobs.subscribe(submitted.job, session.connection.lock());
      json answer = {{"job", submitted.job},
                     {"state", to_string(submitted.state)},
                     {"created", submitted.created}};
      // Physics overrides that change no outcome (experiment_setup.h).
      if (auto warnings = physics_override_notes(params.value("physics", json::object()));
          !warnings.empty())
        answer["warnings"] = std::move(warnings);
      return answer;
    };
  };
  table["sweep.start"] = starter(JobKind::sweep);
  table["experiment.start"] = starter(JobKind::experiment);
  table["experiment.results"] = [&s](const json& p, ClientSession&) {
    return job_outcome(s, p["job"], JobKind::experiment);
  };
  // A stored model is looked up before the job is queued, so that an unknown or replaced one
  // is refused at once (the job reads it again when it runs).
  table["benchmark.start"] = [&s, start = starter(JobKind::benchmark)](const json& params,
                                                                       ClientSession& session) {
    if (params.contains("model")) stored_model(s, params["model"]);
    return start(params, session);
  };
  table["benchmark.results"] = [&s](const json& p, ClientSession&) {
    return job_outcome(s, p["job"], JobKind::benchmark);
  };
  table["job.status"] = [&s](const json& p, ClientSession&) {
    return status_json(s.jobs.status(p["job"]));
  };
  table["job.list"] = [&s](const json& p, ClientSession&) {
    // The method table allows only the five state names.
    json jobs = json::array();
    for (const JobStatus& status : s.jobs.list(
             p.contains("state") ? parse_job_state(p["state"].get<std::string>()) : std::nullopt))
      jobs.push_back(status_json(status));
    return json{{"jobs", std::move(jobs)}};
  };
  table["job.cancel"] = [&s](const json& p, ClientSession& session) {
    const JobStatus status = s.jobs.cancel(p["job"]);
    s.log->info("{} cancel requested by connection {}", status.job, session.id);
    json out = status_json(status);
    out["cancel_requested"] = status.cancel_requested;  // false: it had ended already
    return out;
  };
  table["job.results"] = [&s](const json& p, ClientSession&) {
    return results_json(s.jobs.results(p["job"], p.value("offset", std::int64_t{0}),
                                       p.value("limit", std::int64_t{100})));
  };
  table["job.subscribe"] = [&s](const json& p, ClientSession& session) {
    return status_json(s.jobs.subscribe(p["job"], session.connection.lock()));
  };
  table["job.unsubscribe"] = [&s](const json& p, ClientSession& session) {
    s.jobs.unsubscribe(p["job"], session.id);
    return json{{"job", p["job"]}, {"subscribed", false}};
  };
}

}  // namespace graspd::server
