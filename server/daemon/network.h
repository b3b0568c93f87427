// network.h — the server's sockets: a TCP acceptor (loopback by default) and a Unix-socket
// acceptor, one session per connection reading newline-delimited requests and writing
// responses in order of completion. Runs on one network thread (Asio's io_context), which
// never blocks: expensive requests go to the worker pool (dispatcher.h).
//
// A line longer than the configured maximum gets a message_too_large error and the connection
// is closed; a connection beyond the limit gets limit_exceeded and is closed; both leave every
// other connection untouched. A long line (256 KiB or more: a cloud or mesh as JSON numbers,
// up to seconds and a gigabyte to parse) is parsed on a thread of its own, one line at a time,
// while its connection is not read: the network thread goes on answering everyone else, and
// the memory that parses take is one line's. SIGINT / SIGTERM make run() return after the
// acceptors closed.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "server/daemon/dispatcher.h"
#include "server/daemon/services.h"

namespace graspd::server {

class Network {
 public:
  // Binds the acceptors (throws std::runtime_error when the address or socket is unusable) and
  // records the bound port and socket path in `services`.
  Network(Services& services, Dispatcher& dispatcher);
  ~Network();
  Network(const Network&) = delete;
  Network& operator=(const Network&) = delete;

  // Serves until SIGINT or SIGTERM. Then it stops accepting, sets services.stopping and runs
  // `drain` (letting running work finish) on another thread while the open connections are
  // still answered (server.health says "stopping"); returns once `drain` is done (sessions
  // are closed by shutdown()).
  void run_until_signal(const std::function<void()>& drain);
  // Closes every session and runs the network thread until their last writes are done.
  void shutdown();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace graspd::server
