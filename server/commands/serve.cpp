// serve.cpp — `graspd serve`: the daemon's flags (each also settable by a GRASPD_* environment
// variable or a --config file; flags win, then the environment, then the file).
#include <CLI/CLI.hpp>

#include "commands/commands.h"
#include "daemon/server.h"

namespace graspd::commands {

void add_serve_command(CLI::App& app, int& exit_code) {
  auto config = std::make_shared<server::ServerConfig>();
  server::ServerConfig& c = *config;
  c.objects_dir = GRASPD_DATA_DIR "/objects";
  CLI::App* cmd = app.add_subcommand(
      "serve", "run the experiment server (JSON-RPC over TCP and a Unix socket)");
  cmd->set_config("--config", "", "read settings from a TOML or INI file (keys as the long flags)");
  cmd->add_option("--data-dir", c.data_dir, "store, cache and client-visible files")
      ->envname("GRASPD_DATA_DIR")
      ->required();
  cmd->add_option("--port", c.port,
                  "TCP port (0: pick a free one, logged and in DATA_DIR/server.json)")
      ->envname("GRASPD_PORT")
      ->capture_default_str();
  cmd->add_option("--bind", c.bind_address, "TCP address; other than loopback needs --token")
      ->envname("GRASPD_BIND")
      ->capture_default_str();
  cmd->add_flag("!--no-tcp", c.tcp, "serve the Unix socket only");
  cmd->add_option("--unix-socket", c.unix_socket,
                  "socket path (default DATA_DIR/graspd.sock; none: off)")
      ->envname("GRASPD_UNIX_SOCKET");
  cmd->add_option("--token", c.token, "access token clients send with session.auth (TCP)")
      ->envname("GRASPD_TOKEN");
  cmd->add_option("--objects-dir", c.objects_dir, "the stock models")
      ->envname("GRASPD_OBJECTS_DIR");
  cmd->add_option("--workers", c.workers, "worker threads (0: one per core)")
      ->envname("GRASPD_WORKERS");
  cmd->add_option("--worker-nice", c.worker_nice, "nice increment of the worker threads (0…19)")
      ->capture_default_str();
  cmd->add_option("--log-level", c.log_level, "trace, debug, info, warn, error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}))
      ->envname("GRASPD_LOG_LEVEL");
  cmd->add_option("--log-file", c.log_file, "also log to this file")->envname("GRASPD_LOG_FILE");
  server::Limits& l = c.limits;
  cmd->add_option("--max-message-bytes", l.max_message_bytes, "longest request line")
      ->capture_default_str();
  cmd->add_option("--max-points", l.max_points_per_cloud, "points per cloud")
      ->capture_default_str();
  cmd->add_option("--max-objects", l.max_objects, "objects held")->capture_default_str();
  cmd->add_option("--max-connections", l.max_connections, "open connections")
      ->capture_default_str();
  cmd->add_option("--max-queued-jobs", l.max_queued_jobs, "queued + running jobs")
      ->capture_default_str();
  cmd->add_option("--max-pending", l.max_pending_per_connection,
                  "worker requests in progress per connection")
      ->capture_default_str();
  cmd->add_option("--max-descriptor-queries", l.max_descriptor_queries,
                  "queries per descriptor.compute")
      ->capture_default_str();
  cmd->callback([config, &exit_code] {
    run_guarded("serve", exit_code, [&] { return server::run_server(*config); });
  });
}

}  // namespace graspd::commands
