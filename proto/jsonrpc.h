// jsonrpc.h — JSON-RPC 2.0 framing for graspd: error codes, request parsing and
// the shapes of responses and notifications. One message is one line of UTF-8 JSON.
//
// Used by the server (to parse what clients send) and by the clients (to build requests and
// read answers); depends only on nlohmann::json. All functions are pure and thread-safe.
#pragma once

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace graspd::proto {

inline constexpr const char* kProtocolVersion = "1.0";

// The standard codes and graspd's own (−32000…−32099); proto/README.md says when each is used.
enum class ErrorCode : int {
  parse_error = -32700,
  invalid_request = -32600,
  method_not_found = -32601,
  invalid_params = -32602,
  internal_error = -32603,
  unauthorized = -32001,    // the connection has not sent the access token
  not_found = -32002,       // an object or job id that does not exist
  limit_exceeded = -32003,  // a configured limit (objects, points, queued jobs, …) is reached
  conflict = -32004,        // the request contradicts the current state (in use, key reuse)
  path_forbidden = -32005,  // a file path outside the data directory, or missing
  shutting_down = -32006,   // the server is stopping and takes no new work
  message_too_large = -32007,
  storage_error = -32008,  // the data directory cannot be written: disk full, read-only, I/O
};

// An error to send back; handlers throw it, the dispatcher turns it into a response.
// message() is the whole message: what() would end it at a NUL byte a client's text carried.
class RpcError : public std::runtime_error {
 public:
  RpcError(ErrorCode code, const std::string& message, nlohmann::json data = nullptr)
      : std::runtime_error(message), code_(code), message_(message), data_(std::move(data)) {}
  [[nodiscard]] ErrorCode code() const { return code_; }
  [[nodiscard]] const std::string& message() const { return message_; }
  [[nodiscard]] const nlohmann::json& data() const { return data_; }

 private:
  ErrorCode code_;
  std::string message_;
  nlohmann::json data_;
};

// The common case: a request's parameters cannot work (−32602), and the message says why.
[[noreturn]] inline void throw_invalid_params(const std::string& message) {
  throw RpcError(ErrorCode::invalid_params, message);
}

struct Request {
  nlohmann::json id;  // null for a notification
  bool is_notification = false;
  std::string method;
  nlohmann::json params;  // always an object (absent params become {})
};

// Parses one line. Throws RpcError(parse_error) for text that is not JSON, and
// RpcError(invalid_request) for JSON that is not a single JSON-RPC 2.0 request (batches
// included: graspd answers them with an error, see proto/README.md). `id_out` receives the
// request's id whenever one could be read, so that the error can echo it.
// Deeper JSON than this is refused while parsing (a 60 MB nested line must not stall the
// network thread), and so is an object with a repeated key (which value was meant?).
inline constexpr int kMaxJsonDepth = 64;
Request parse_request(const std::string& line, nlohmann::json& id_out);

nlohmann::json make_request(const nlohmann::json& id, const std::string& method,
                            const nlohmann::json& params);
nlohmann::json make_result(const nlohmann::json& id, nlohmann::json result);
nlohmann::json make_error(const nlohmann::json& id, ErrorCode code, const std::string& message,
                          const nlohmann::json& data = nullptr);
nlohmann::json make_notification(const std::string& method, nlohmann::json params);

// One line on the wire: compact JSON, invalid UTF-8 replaced, terminated by '\n'.
std::string to_line(const nlohmann::json& message);

}  // namespace graspd::proto
