// config.cpp — validation of the server's settings.
#include "server/daemon/config.h"

#include <stdexcept>

namespace graspd::server {

bool is_loopback_address(const std::string& address) {
  return address == "127.0.0.1" || address == "::1" || address == "localhost" ||
         address.rfind("127.", 0) == 0;
}

void validate(const ServerConfig& config) {
  if (config.data_dir.empty()) throw std::invalid_argument("--data-dir is required");
  if (config.port < 0 || config.port > 65535)
    throw std::invalid_argument("--port must be in 0…65535");
  if (!config.tcp && config.unix_socket == "none")
    throw std::invalid_argument(
        "--no-tcp with --unix-socket none leaves the server no endpoint to answer on");
  if (!is_loopback_address(config.bind_address) && config.token.size() < 16)
    throw std::invalid_argument("binding " + config.bind_address +
                                " (not loopback) needs --token (at least 16 characters), which "
                                "clients then send with session.auth");
  if (config.worker_nice < 0 || config.worker_nice > 19)
    throw std::invalid_argument("--worker-nice must be in 0…19");
  if (config.workers < 0) throw std::invalid_argument("--workers must be 0 (all cores) or more");
  const Limits& l = config.limits;
  if (!(l.auth_timeout_s >= 0) || !(l.idle_timeout_s >= 0))
    throw std::invalid_argument("--auth-timeout-s and --idle-timeout-s must be ≥ 0 (0: none)");
  if (l.max_message_bytes < 1024) throw std::invalid_argument("--max-message-bytes must be ≥ 1024");
  if (l.max_connections < 1 || l.max_objects < 1 || l.max_queued_jobs < 1 ||
      l.max_points_per_cloud < 1 || l.max_pending_per_connection < 1 ||
      l.max_descriptor_queries < 1 || l.max_attempts_per_job < 1 || l.max_poses_per_job < 1)
    throw std::invalid_argument("limits must be at least 1");
}

}  // namespace graspd::server
