// dispatcher.cpp — see dispatcher.h.
#include "server/daemon/dispatcher.h"

#include <spdlog/spdlog.h>

#include <chrono>

#include "server/daemon/served_methods.h"
#include "server/daemon/service_error.h"

namespace graspd::server {

using nlohmann::json;
using proto::ErrorCode;
using proto::RpcError;

namespace {

// The protocol's error code of the same name as the refusal.
ErrorCode code_of(Refusal refusal) {
  switch (refusal) {
    case Refusal::invalid_params:
      return ErrorCode::invalid_params;
    case Refusal::not_found:
      return ErrorCode::not_found;
    case Refusal::conflict:
      return ErrorCode::conflict;
    case Refusal::limit_exceeded:
      return ErrorCode::limit_exceeded;
    case Refusal::shutting_down:
      return ErrorCode::shutting_down;
    case Refusal::path_forbidden:
      return ErrorCode::path_forbidden;
    case Refusal::storage_error:
      return ErrorCode::storage_error;
  }
  return ErrorCode::internal_error;
}

// A service's refusal as the protocol's error, its subjects (and the errno) as data.
json error_for(const json& id, const ServiceError& e) {
  json data = json::object();
  for (const auto& [kind, subject] : e.subjects()) data[kind] = subject;
  if (e.os_error() != 0) data["errno"] = e.os_error();
  return proto::make_error(id, code_of(e.refusal()), e.message(), data.empty() ? json() : data);
}

}  // namespace

Dispatcher::Dispatcher(Services& services) : services_(services) {
  add_server_handlers(handlers_, services);
  add_object_handlers(handlers_, services);
  add_descriptor_handlers(handlers_, services);
  add_job_handlers(handlers_, services);
  add_model_handlers(handlers_, services);
  for (const proto::MethodSpec& spec : served_methods())
    if (!handlers_.count(spec.name)) throw std::logic_error("no handler for " + spec.name);
  for (const auto& [name, _] : handlers_)
    if (!find_served_method(name)) throw std::logic_error("handler without definition: " + name);
}

std::string Dispatcher::run(const Handler& handler, const json& id, bool notify, const json& params,
                            ClientSession& session, const std::string& method) {
  json response;
  const auto start = std::chrono::steady_clock::now();
  try {
    response = proto::make_result(id, handler(params, session));
  } catch (const RpcError& e) {
    response = proto::make_error(id, e.code(), e.message(), e.data());
  } catch (const ServiceError& e) {
    response = error_for(id, e);
  } catch (const StorageError& e) {  // the disk refused the write; nothing was stored
    services_.log->warn("{}: {}", method, e.what());
    response = proto::make_error(id, ErrorCode::storage_error,
                                 std::string("the data directory refuses writes: ") + e.what());
  } catch (const std::exception& e) {
    // A bug or an unexpected library failure: reported, logged, never fatal.
    services_.log->error("{} failed: {}", method, e.what());
    response = proto::make_error(id, ErrorCode::internal_error, method + " failed: " + e.what());
  }
  std::string line = notify ? std::string() : proto::to_line(response);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // Operators see slow requests; every request at debug level.
  if (seconds >= 1.0)
    services_.log->info("connection {}: {} took {:.2f} s", session.id, method, seconds);
  else
    services_.log->debug("connection {}: {} in {:.3f} ms", session.id, method, seconds * 1e3);
  return line;
}

void Dispatcher::handle(const std::string& line, const std::shared_ptr<ClientSession>& session) {
  if (std::optional<PreparedRequest> request = prepare(line, session))
    dispatch(std::move(*request), session);
}

std::optional<PreparedRequest> Dispatcher::prepare(const std::string& line,
                                                   const std::shared_ptr<ClientSession>& session) {
  PreparedRequest out;
  try {
    proto::Request request = proto::parse_request(line, out.id);
    out.notify = request.is_notification;
    out.spec = find_served_method(request.method);
    if (!out.spec)
      throw RpcError(ErrorCode::method_not_found,
                     "unknown method '" + request.method + "' (rpc.discover lists them)");
    if (!session->authenticated && request.method != "session.auth")
      throw RpcError(ErrorCode::unauthorized,
                     "this server needs an access token: call session.auth first");
    proto::validate_params(*out.spec, request.params);
    out.params = std::move(request.params);
    return out;
  } catch (const RpcError& e) {
    if (!out.notify)
      session->reply(proto::to_line(proto::make_error(out.id, e.code(), e.message(), e.data())));
  } catch (const std::exception& e) {
    services_.log->error("request failed: {}", e.what());
    if (!out.notify)
      session->reply(
          proto::to_line(proto::make_error(out.id, ErrorCode::internal_error, e.what())));
  }
  return std::nullopt;
}

void Dispatcher::dispatch(PreparedRequest request, const std::shared_ptr<ClientSession>& session) {
  const json& id = request.id;
  const bool notify = request.notify;
  try {
    const proto::MethodSpec& spec = *request.spec;
    const Handler& handler = handlers_.at(spec.name);
    if (!spec.runs_on_worker) {
      if (std::string reply = run(handler, id, notify, request.params, *session, spec.name);
          !reply.empty())
        session->reply(std::move(reply));
      return;
    }
    if (services_.stopping) throw RpcError(ErrorCode::shutting_down, "the server is shutting down");
    if (session->pending >= services_.config.limits.max_pending_per_connection)
      throw RpcError(ErrorCode::limit_exceeded, "this connection already has " +
                                                    std::to_string(session->pending.load()) +
                                                    " requests in progress, its limit");
    ++session->pending;
    ++services_.pending_requests;
    services_.pool.submit_interactive([this, &handler, id, notify, session,
                                       params = std::move(request.params), method = spec.name] {
      std::string reply = run(handler, id, notify, params, *session, method);
      // Counted down before the answer leaves: a client that reads it sees the request done.
      --session->pending;
      --services_.pending_requests;
      if (!reply.empty()) session->reply(std::move(reply));
    });
  } catch (const RpcError& e) {
    if (!notify)
      session->reply(proto::to_line(proto::make_error(id, e.code(), e.message(), e.data())));
  } catch (const std::exception& e) {
    services_.log->error("request failed: {}", e.what());
    if (!notify)
      session->reply(proto::to_line(proto::make_error(id, ErrorCode::internal_error, e.what())));
  }
}

}  // namespace graspd::server
