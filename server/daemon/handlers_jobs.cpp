// handlers_jobs.cpp — sweep.start, experiment.start and .results, and the job.* methods
// (job_manager.h does the work).
#include <spdlog/spdlog.h>

#include "proto/jsonrpc.h"
#include "server/daemon/dispatcher.h"

namespace graspd::server {

using nlohmann::json;

void add_job_handlers(HandlerTable& table, Services& s) {
  // sweep.start and experiment.start: the job's parameters are the request's, less its
  // transport options.
  const auto starter = [&s](const std::string& kind) {
    return [&s, kind](const json& params, ClientSession& session) {
      json job_params = params;
      job_params.erase("client_key");
      job_params.erase("subscribe");
      const JobSubmission submitted =
          s.jobs.submit(kind, job_params, params.value("client_key", ""));
      if (submitted.created)
        s.log->info("{} ({}) queued by connection {}", submitted.job, kind, session.id);
      if (params.value("subscribe", false))
        s.jobs.subscribe(submitted.job, session.connection.lock());
      return json{{"job", submitted.job},
                  {"state", to_string(submitted.state)},
                  {"created", submitted.created}};
    };
  };
  table["sweep.start"] = starter("sweep");
  table["experiment.start"] = starter("experiment");
  // An experiment's outcome is its last record (experiment_job.h).
  table["experiment.results"] = [&s](const json& p, ClientSession&) {
    const json status = s.jobs.status(p["job"]);
    if (status["kind"] != "experiment")
      throw proto::RpcError(proto::ErrorCode::invalid_params,
                            p["job"].get<std::string>() + " is a " +
                                status["kind"].get<std::string>() + " job, not an experiment");
    if (status["state"] != "succeeded")
      throw proto::RpcError(
          proto::ErrorCode::conflict,
          p["job"].get<std::string>() + " is " + status["state"].get<std::string>() +
              (status["state"] == "running"
                   ? " (" + status["done"].dump() + " of " + status["total"].dump() + " tasks done)"
                   : std::string()));
    const std::int64_t last = status["total"].get<std::int64_t>() - 1;
    json record = s.jobs.results(p["job"], last, 1)["records"].at(0);
    record.erase("attempt");
    record["job"] = p["job"];
    return record;
  };
  table["job.status"] = [&s](const json& p, ClientSession&) { return s.jobs.status(p["job"]); };
  table["job.list"] = [&s](const json& p, ClientSession&) {
    // The method table allows only the five state names.
    return s.jobs.list(p.contains("state") ? parse_job_state(p["state"].get<std::string>())
                                           : std::nullopt);
  };
  table["job.cancel"] = [&s](const json& p, ClientSession& session) {
    json out = s.jobs.cancel(p["job"]);
    s.log->info("{} cancel requested by connection {}", p["job"].get<std::string>(), session.id);
    return out;
  };
  table["job.results"] = [&s](const json& p, ClientSession&) {
    return s.jobs.results(p["job"], p.value("offset", std::int64_t{0}),
                          p.value("limit", std::int64_t{100}));
  };
  table["job.subscribe"] = [&s](const json& p, ClientSession& session) {
    return s.jobs.subscribe(p["job"], session.connection.lock());
  };
  table["job.unsubscribe"] = [&s](const json& p, ClientSession& session) {
    s.jobs.unsubscribe(p["job"], session.id);
    return json{{"job", p["job"]}, {"subscribed", false}};
  };
}

}  // namespace graspd::server
