// graspd_cli.cpp — the graspd binary's command line: its subcommands, `help`, the list of
// commands for no or an unknown command, and the exit codes (commands.h). Here rather than in
// main.cpp so that it compiles with this library's precompiled CLI11.
#include <CLI/CLI.hpp>
#include <cstdlib>
#include <iostream>
#include <string>

#include "proto/cli_hints.h"
#include "server/commands/commands.h"

namespace graspd::commands {
namespace {
bool has_subcommand(const CLI::App& app, const std::string& name) {
  for (const CLI::App* sub : app.get_subcommands({}))
    if (sub->check_name(name)) return true;
  return false;
}
}  // namespace

int run_graspd(int argc, char** argv) {
  CLI::App app{"graspd — grasp experiments with Directed Curvature Histograms", "graspd"};
  app.set_version_flag("--version", std::string("graspd ") + GRASPD_VERSION);
  app.require_subcommand(1);
  app.option_defaults()->always_capture_default();  // --help shows every default
  int exit_code = 0;
  add_describe_command(app, exit_code);
  add_normals_command(app, exit_code);
  add_capture_command(app, exit_code);
  add_sweep_command(app, exit_code);
  add_merge_command(app, exit_code);
  add_experiment_command(app, exit_code);
  add_benchmark_command(app, exit_code);
  add_execute_command(app, exit_code);
  add_serve_command(app, exit_code);
  // `graspd help`, no command or an unknown one: the list of commands.
  const std::string first = argc > 1 ? argv[1] : "";
  if (first == "help") {
    std::cout << app.help();
    return 0;
  }
  if (first.empty() || (first[0] != '-' && !has_subcommand(app, first))) {
    if (!first.empty()) std::cerr << "graspd: unknown command '" << first << "'\n\n";
    std::cerr << app.help();
    return 2;
  }
  // GRASPD_CHECK_ONLY=1: the command line is parsed and checked as always, then nothing runs
  // (how tests/readme_commands.py checks every command the READMEs show).
  if (const char* check = std::getenv("GRASPD_CHECK_ONLY"); check && std::string(check) == "1")
    for (CLI::App* sub : app.get_subcommands({})) sub->callback([] {});
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // CLI11's own codes differ by error; --help is not one
    if (code != 0) std::cerr << proto::command_line_hints(app);
    return code == 0 ? 0 : 2;
  }
  return exit_code;
}

}  // namespace graspd::commands
