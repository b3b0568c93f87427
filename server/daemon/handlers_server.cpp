// handlers_server.cpp — server.info, server.health, rpc.discover and session.auth.
#include <unistd.h>

#include <thread>

#include <spdlog/spdlog.h>

#include "server/daemon/dispatcher.h"
#include "server/daemon/served_methods.h"

namespace graspd::server {
namespace {

using nlohmann::json;

// Comparison whose time does not depend on where the strings first differ.
bool same_token(const std::string& a, const std::string& b) {
  unsigned char diff = a.size() == b.size() ? 0 : 1;
  for (std::size_t i = 0; i < a.size(); ++i)
    diff |= static_cast<unsigned char>(a[i] ^ (i < b.size() ? b[i] : 0));
  return diff == 0;
}

}  // namespace

void add_server_handlers(HandlerTable& table, Services& s) {
  table["server.info"] = [&s](const json&, ClientSession&) {
    const Limits& l = s.config.limits;
    const double uptime =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - s.started).count();
    return json{{"name", "graspd"},
                {"version", GRASPD_VERSION},
                {"protocol_version", proto::kProtocolVersion},
                {"pid", static_cast<std::int64_t>(getpid())},
                {"cores", s.cores},
                {"workers", s.pool.workers()},
                {"uptime_s", uptime},
                {"auth_required", !s.config.token.empty()},
                {"endpoints",
                 {{"tcp", s.config.tcp ? json(s.config.bind_address + ":" +
                                              std::to_string(s.tcp_port.load()))
                                       : json(nullptr)},
                  {"unix", s.unix_socket.empty() ? json(nullptr) : json(s.unix_socket)}}},
                {"limits",
                 {{"max_message_bytes", l.max_message_bytes},
                  {"max_points_per_cloud", l.max_points_per_cloud},
                  {"max_objects", l.max_objects},
                  {"max_connections", l.max_connections},
                  {"max_queued_jobs", l.max_queued_jobs},
                  {"max_pending_per_connection", l.max_pending_per_connection},
                  {"max_descriptor_queries", l.max_descriptor_queries},
                  {"max_attempts_per_job", l.max_attempts_per_job},
                  {"max_poses_per_job", l.max_poses_per_job},
                  {"auth_timeout_s", l.auth_timeout_s},
                  {"idle_timeout_s", l.idle_timeout_s}}}};
  };
  table["server.health"] = [&s](const json&, ClientSession&) {
    const auto [queued, running] = s.jobs.queued_and_running();
    return json{{"status", s.stopping ? "stopping" : "ok"},
                {"connections", s.connections.load()},
                {"objects", s.objects.size()},
                {"jobs", {{"queued", queued}, {"running", running}}},
                {"pending_requests", s.pending_requests.load()},
                {"storage", [&] {
                   const std::string problem = s.jobs.storage_problem();
                   return problem.empty() ? std::string("ok") : problem;
                 }()}};
  };
  table["rpc.discover"] = [](const json&, ClientSession&) {
    static const json document = proto::openrpc_document(served_methods(), GRASPD_VERSION);
    return document;
  };
  table["session.auth"] = [&s](const json& params, ClientSession& session) {
    if (!s.config.token.empty()) {
      if (const double wait = s.auth_throttle.wait_s(session.peer); wait > 0) {
        if (const auto c = session.connection.lock()) c->close_after_reply();
        throw proto::RpcError(proto::ErrorCode::unauthorized,
                              "too many wrong tokens from " + session.peer +
                                  " (or from everyone) in the last minute; try again in " +
                                  std::to_string(static_cast<int>(wait) + 1) + " s");
      }
    }
    if (!s.config.token.empty() &&
        !same_token(params["token"].get<std::string>(), s.config.token)) {
      s.auth_throttle.record_failure(session.peer);
      // Guessing is slowed down: a few tries per connection, then it is closed.
      constexpr int kTries = 3;
      s.log->warn("connection {}: wrong access token", session.id);
      if (++session.failed_auth >= kTries) {
        if (const auto c = session.connection.lock()) c->close_after_reply();
        throw proto::RpcError(proto::ErrorCode::unauthorized,
                              "wrong access token; closing the connection after " +
                                  std::to_string(kTries) + " failed attempts");
      }
      throw proto::RpcError(proto::ErrorCode::unauthorized, "wrong access token");
    }
    session.authenticated = true;
    return json{{"authenticated", true}};
  };
}

}  // namespace graspd::server
