// dispatcher.h — from one request line to its answer: parse (proto/jsonrpc), look the method
// up and validate its parameters (proto/methods), check the session's authentication, then run
// the handler, on the network thread for cheap methods and on the worker pool's interactive
// queue for expensive ones. Every failure becomes a JSON-RPC error; nothing a client sends can
// throw past the dispatcher.
//
// The two halves are separate so that a long line can be parsed off the network thread
// (network.cpp): prepare() (parse, look up, check, validate) may run on any thread; dispatch()
// runs on the network thread, where cheap handlers run.
//
// Thread safety: handle() and dispatch() are called from the network thread, prepare() from
// any thread; handlers may run on workers.
#pragma once

#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "proto/jsonrpc.h"
#include "proto/schema.h"
#include "server/daemon/connection.h"
#include "server/daemon/services.h"

namespace graspd::server {

// Per-connection state the handlers may read or change.
struct ClientSession {
  // Set once before the first request and never changed; empty once the connection closed.
  std::weak_ptr<Connection> connection;
  std::uint64_t id = 0;  // the connection's number, for logs
  std::string peer;      // the client's address without its port ("unix" on the Unix socket)
  std::atomic<bool> authenticated{true};
  std::atomic<std::size_t> pending{0};  // requests of this connection on the worker pool
  int failed_auth = 0;                  // session.auth runs on the network thread only

  void reply(std::string line) const {
    if (const auto c = connection.lock()) c->send(std::move(line));
  }
};

using Handler = std::function<nlohmann::json(const nlohmann::json& params, ClientSession& session)>;
using HandlerTable = std::map<std::string, Handler>;

// Registration, one file per group of methods.
void add_server_handlers(HandlerTable& table, Services& services);
void add_object_handlers(HandlerTable& table, Services& services);
void add_descriptor_handlers(HandlerTable& table, Services& services);
void add_job_handlers(HandlerTable& table, Services& services);
void add_model_handlers(HandlerTable& table, Services& services);

// A request that parsed and passed its method's checks, ready to run.
struct PreparedRequest {
  nlohmann::json id;
  bool notify = false;
  const proto::MethodSpec* spec = nullptr;
  nlohmann::json params;
};

class Dispatcher {
 public:
  // Throws std::logic_error when the handlers and proto's method table disagree.
  explicit Dispatcher(Services& services);
  // prepare() then dispatch().
  void handle(const std::string& line, const std::shared_ptr<ClientSession>& session);
  // The request, or nullopt once its error has been sent (malformed, unknown method, not
  // authenticated, invalid parameters).
  std::optional<PreparedRequest> prepare(const std::string& line,
                                         const std::shared_ptr<ClientSession>& session);
  // Runs a cheap method here and queues an expensive one on the worker pool.
  void dispatch(PreparedRequest request, const std::shared_ptr<ClientSession>& session);

 private:
  // The answer line ("" for a notification).
  std::string run(const Handler& handler, const nlohmann::json& id, bool notify,
                  const nlohmann::json& params, ClientSession& session, const std::string& method);
  Services& services_;
  HandlerTable handlers_;
};

}  // namespace graspd::server
