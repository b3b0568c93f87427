// handlers_jobs.cpp — sweep.start and the job.* methods (job_manager.h does the work).
#include <spdlog/spdlog.h>

#include "daemon/dispatcher.h"

namespace graspd::server {

using nlohmann::json;

void add_job_handlers(HandlerTable& table, Services& s) {
  table["sweep.start"] = [&s](const json& params, ClientSession& session) {
    json job_params = params;
    job_params.erase("client_key");
    job_params.erase("subscribe");
    const JobSubmission submitted =
        s.jobs.submit("sweep", job_params, params.value("client_key", ""));
    if (submitted.created)
      s.log->info("{} (sweep) queued by connection {}", submitted.job, session.id);
    if (params.value("subscribe", false))
      s.jobs.subscribe(submitted.job, session.connection.lock());
    return json{{"job", submitted.job}, {"state", submitted.state}, {"created", submitted.created}};
  };
  table["job.status"] = [&s](const json& p, ClientSession&) { return s.jobs.status(p["job"]); };
  table["job.list"] = [&s](const json& p, ClientSession&) {
    return s.jobs.list(p.value("state", ""));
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
