// dispatcher.h — from one request line to its answer: parse (proto/jsonrpc), look the method
// up and validate its parameters (proto/methods), check the session's authentication, then run
// the handler, on the network thread for cheap methods and on the worker pool's interactive
// queue for expensive ones. Every failure becomes a JSON-RPC error; nothing a client sends can
// throw past the dispatcher.
//
// Thread safety: handle() is called from the network thread; handlers may run on workers.
#pragma once

#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "proto/jsonrpc.h"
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

class Dispatcher {
 public:
  // Throws std::logic_error when the handlers and proto's method table disagree.
  explicit Dispatcher(Services& services);
  void handle(const std::string& line, const std::shared_ptr<ClientSession>& session);

 private:
  // The answer line ("" for a notification).
  std::string run(const Handler& handler, const nlohmann::json& id, bool notify,
                  const nlohmann::json& params, ClientSession& session, const std::string& method);
  Services& services_;
  HandlerTable handlers_;
};

}  // namespace graspd::server
