// serve.cpp — `graspd serve`: the daemon's flags (each also settable by a GRASPD_* environment
// variable or a --config file; flags win, then the environment, then the file).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cctype>
#include <fstream>

#include "server/commands/commands.h"
#include "server/commands/malloc_huge_pages.h"
#include "server/commands/number_validators.h"
#include "server/commands/stock_objects.h"
#include "server/daemon/server.h"

namespace graspd::commands {
namespace {

// Settings from a file of `name = value` lines (names as the long flags without "--", '_' or
// '-'; '#' starts a comment; [sections] are ignored). A setting already given by a flag or the
// environment is kept. CLI11 cannot read config files for a subcommand, hence this.
void apply_config_file(CLI::App& cmd, const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read config file '" + path + "'");
  auto trim = [](std::string t) {
    const auto a = t.find_first_not_of(" \t\r"), b = t.find_last_not_of(" \t\r");
    return a == std::string::npos ? std::string() : t.substr(a, b - a + 1);
  };
  int number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    line = trim(line.substr(0, line.find('#')));
    if (line.empty() || line.front() == '[') continue;
    const auto eq = line.find('=');
    const std::string where = path + ":" + std::to_string(number);
    if (eq == std::string::npos) throw std::runtime_error(where + ": expected name = value");
    std::string name = trim(line.substr(0, eq)), value = trim(line.substr(eq + 1));
    std::replace(name.begin(), name.end(), '_', '-');
    if (value.size() >= 2 && (value.front() == '"' || value.front() == '\'') &&
        value.back() == value.front())
      value = value.substr(1, value.size() - 2);
    CLI::Option* option = nullptr;
    try {
      option = cmd.get_option("--" + name);
    } catch (const CLI::OptionNotFound&) {
      throw std::runtime_error(where + ": unknown setting '" + name + "'");
    }
    if (name == "config" || name == "data-dir")
      throw std::runtime_error(where + ": '" + name + "' must be given as a flag");
    if (option->count() > 0) continue;  // a flag or the environment set it
    option->add_result(value);
    try {
      option->run_callback();
    } catch (const CLI::ParseError& e) {
      throw std::runtime_error(where + ": " + e.what());
    }
  }
}

}  // namespace

void add_serve_command(CLI::App& app, int& exit_code) {
  auto config = std::make_shared<server::ServerConfig>();
  server::ServerConfig& c = *config;
  c.objects_dir = stock_objects_dir();
  CLI::App* cmd = app.add_subcommand(
      "serve", "run the experiment server (JSON-RPC over TCP and a Unix socket)");
  auto config_file = std::make_shared<std::string>();
  cmd->add_option("--config", *config_file,
                  "settings file: `name = value` lines, names as the long flags")
      ->envname("GRASPD_CONFIG");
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
  // A plain flag, not CLI11's negated form, so that GRASPD_NO_TCP=1 and `no_tcp = true` in a
  // settings file mean what they say (a negated flag inverts a value it is given).
  auto no_tcp = std::make_shared<bool>(false);
  cmd->add_flag("--no-tcp", *no_tcp, "serve the Unix socket only");
  cmd->add_option("--unix-socket", c.unix_socket,
                  "socket path (default DATA_DIR/graspd.sock; none: off)")
      ->envname("GRASPD_UNIX_SOCKET");
  cmd->add_option("--token", c.token, "access token clients send with session.auth (TCP)")
      ->envname("GRASPD_TOKEN");
  cmd->add_option("--objects-dir", c.objects_dir, "the stock models")
      ->capture_default_str()
      ->envname("GRASPD_OBJECTS_DIR");
  cmd->add_option("--workers", c.workers, "worker threads (0: one per core)")
      ->check(thread_count())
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
  cmd->add_option("--max-connections", l.max_connections, "open connections per transport")
      ->capture_default_str();
  cmd->add_option("--auth-timeout-s", l.auth_timeout_s,
                  "close TCP connections that have not authenticated by then (0: never)")
      ->capture_default_str();
  cmd->add_option(
         "--idle-timeout-s", l.idle_timeout_s,
         "close connections silent both ways this long with nothing in progress (0: never)")
      ->capture_default_str();
  cmd->add_option("--max-queued-jobs", l.max_queued_jobs, "queued + running jobs")
      ->capture_default_str();
  cmd->add_option("--max-pending", l.max_pending_per_connection,
                  "worker requests in progress per connection")
      ->capture_default_str();
  cmd->add_option("--max-descriptor-queries", l.max_descriptor_queries,
                  "queries per descriptor.compute")
      ->capture_default_str();
  cmd->add_option("--max-job-attempts", l.max_attempts_per_job,
                  "attempts one sweep may plan (objects × poses × points × angles)")
      ->capture_default_str();
  cmd->add_option("--max-job-poses", l.max_poses_per_job, "start poses one sweep may plan")
      ->capture_default_str();
  // Every flag can come from the environment too: --max-points is GRASPD_MAX_POINTS.
  for (CLI::Option* option : cmd->get_options()) {
    if (!option->get_envname().empty() || option->get_lnames().empty()) continue;
    std::string name = option->get_lnames().front();
    if (name == "help") continue;
    for (char& ch : name) ch = ch == '-' ? '_' : static_cast<char>(std::toupper(ch));
    option->envname("GRASPD_" + name);
  }
  cmd->callback([config, config_file, no_tcp, cmd, &exit_code] {
    run_guarded("serve", exit_code, [&] {
      if (!config_file->empty()) apply_config_file(*cmd, *config_file);
      config->tcp = !*no_tcp;
      config->malloc_note = malloc_huge_pages_state();
      return server::run_server(*config);
    });
  });
}

}  // namespace graspd::commands
