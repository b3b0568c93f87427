// connection.h — what the rest of the server sees of a client connection: a way to send it a
// line (a response or a notification) from any thread, and an identity for logs.
#pragma once

#include <cstdint>
#include <string>

namespace graspd::server {

class Connection {
 public:
  virtual ~Connection() = default;
  // Queues one complete line ('\n'-terminated). Thread-safe; a no-op once the connection closed.
  virtual void send(std::string line) = 0;
  // Closes the connection once everything queued so far (and the reply being prepared on the
  // network thread) has been written; no further requests are read. Network thread only.
  virtual void close_after_reply() = 0;
  [[nodiscard]] virtual std::uint64_t id() const = 0;
};

}  // namespace graspd::server
