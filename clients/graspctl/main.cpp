// graspctl — the command-line client of graspd: one subcommand per method, human-readable
// output by default and the server's JSON with --json, a progress bar while following a job.
//
// Exit codes: 0 success; 1 the server answered with an error; 2 usage error; 3 no connection
// (or it broke); 4 a followed job ended failed or cancelled. `graspctl help`, no command or an
// unknown one print the list of commands.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>

#include "clients/graspctl/commands.h"
#include "proto/cli_hints.h"

using graspd::client::ConnectionError;
using graspd::proto::RpcError;
using namespace graspd::graspctl;

int main(int argc, char** argv) {
  CLI::App app{"graspctl — command-line client of the graspd experiment server", "graspctl"};
  app.set_version_flag("--version", std::string("graspctl ") + GRASPD_VERSION);
  app.require_subcommand(1);
  app.option_defaults()->always_capture_default();  // --help shows every default
  app.fallthrough();  // the options above also after the command: graspctl info --json
  Options o;
  app.add_option("--connect", o.connect,
                 "tcp://HOST:PORT, HOST:PORT or unix:PATH (env GRASPD_CONNECT)");
  app.add_option("--data-dir", o.data_dir, "find the server through DIR/server.json");
  app.add_option("--token", o.token, "access token (for servers bound beyond loopback)")
      ->envname("GRASPD_TOKEN");
  app.add_flag("--json", o.json_output, "print the server's JSON result");
  app.add_option("--timeout-s,--timeout", o.timeout_s,
                 "seconds to wait for an answer (0: no limit)");

  Action action;
  add_server_commands(app, o, action);
  add_object_commands(app, o, action);
  add_job_commands(app, o, action);
  add_experiment_command(app, o, action);
  add_benchmark_command(app, o, action);
  add_model_commands(app, o, action);

  if (argc == 2 && std::string(argv[1]) == "help") {
    std::cout << app.help();
    return 0;
  }
  // GRASPD_CHECK_ONLY=1: the command line is parsed and checked, and nothing is sent (how
  // tests/readme_commands.py checks every command the READMEs show).
  const char* check = std::getenv("GRASPD_CHECK_ONLY");
  const bool check_only = check && std::string(check) == "1";
  try {
    app.parse(argc, argv);
    return action && !check_only ? action() : 0;
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // --help is not an error
    if (code != 0) std::cerr << graspd::proto::command_line_hints(app);
    // No command, or an unknown one: the list of commands after CLI11's message.
    if (code != 0 && app.get_subcommands().empty()) std::cerr << '\n' << app.help();
    return code == 0 ? 0 : 2;
  } catch (const RpcError& e) {
    // A NUL the message carries (from a name the user gave) is shown, not taken as its end.
    std::string message = e.message();
    for (std::size_t at = message.find('\0'); at != std::string::npos; at = message.find('\0', at))
      message.replace(at, 1, "\\u0000");
    std::fprintf(stderr, "graspctl: server error %d: %s\n", static_cast<int>(e.code()),
                 message.c_str());
    return 1;
  } catch (const ConnectionError& e) {
    std::fprintf(stderr, "graspctl: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "graspctl: %s\n", e.what());
    return 2;
  }
}
