// server.h — `graspd serve` as one object: opens the data directory (SQLite store, decomposition
// cache, server.json with the endpoints), restores objects and unfinished jobs, starts the
// worker pool and the network thread, and on SIGINT/SIGTERM stops accepting, lets running
// tasks finish (their records are committed) and exits cleanly.
#pragma once

#include "server/daemon/config.h"

namespace graspd::server {

// Blocks until a signal stops the server. Returns the process exit code (0 after a clean stop).
// Throws std::runtime_error / std::invalid_argument when it cannot start (bad config, port in
// use, unusable data directory).
int run_server(ServerConfig config);

}  // namespace graspd::server
