// rpc_client.h — a blocking JSON-RPC client for graspd over TCP or a Unix socket, used by
// graspctl, graspd-load and the integration tests. Speaks only proto/.
//
// Endpoints: "tcp://HOST:PORT", "HOST:PORT", "unix:PATH", or a path (contains '/'). One
// client is one connection; it is not thread-safe (use one per thread). Notifications that
// arrive while waiting for a response go to the notification handler.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>

#include "proto/jsonrpc.h"

namespace graspd::client {

// Connecting failed, or the connection broke or timed out.
class ConnectionError : public std::runtime_error {
  using std::runtime_error::runtime_error;
};

class RpcClient {
 public:
  // timeout_s bounds every wait for data (0: wait forever). Throws ConnectionError.
  explicit RpcClient(const std::string& endpoint, double timeout_s = 0.0);
  ~RpcClient();
  RpcClient(const RpcClient&) = delete;
  RpcClient& operator=(const RpcClient&) = delete;

  // Sends a request and waits for its response. Throws proto::RpcError (proto/jsonrpc.h: the server
  // answered with a JSON-RPC error; its code may be one this client does not know) or
  // ConnectionError.
  nlohmann::json call(const std::string& method,
                      const nlohmann::json& params = nlohmann::json::object());

  void set_notification_handler(std::function<void(const nlohmann::json&)> handler) {
    on_notification_ = std::move(handler);
  }
  // Waits up to timeout_s for one notification; nullopt on timeout.
  std::optional<nlohmann::json> wait_notification(double timeout_s);

  // Raw access for tests and tools: one line out (a '\n' is appended), one line in.
  void send_line(const std::string& line);
  std::string read_line();  // without the '\n'; throws ConnectionError on EOF/timeout

 private:
  bool fill(double timeout_s);  // false on timeout
  int fd_ = -1;
  double timeout_s_;
  std::string buffer_;
  std::int64_t next_id_ = 1;
  std::function<void(const nlohmann::json&)> on_notification_;
};

// A connected stream socket (blocking, TCP_NODELAY) for `endpoint`, for callers that run their
// own event loop (graspd-load). Throws ConnectionError.
int connect_endpoint(const std::string& endpoint);

// The endpoint a server started with --data-dir DIR wrote to DIR/server.json (its TCP address
// when it has one, else its Unix socket). Throws ConnectionError when the file is missing.
std::string endpoint_from_data_dir(const std::string& data_dir);

}  // namespace graspd::client
