// main.cpp — the graspd binary: the offline commands (describe, normals, capture, sweep, merge,
// experiment) and the experiment server (`graspd serve`).
//
// Exit codes: 0 success; 1 the command failed (its error on stderr); 2 usage error.
#include <CLI/CLI.hpp>

#include "commands/commands.h"

int main(int argc, char** argv) {
  CLI::App app{"graspd — grasp experiments with Directed Curvature Histograms"};
  app.set_version_flag("--version", std::string("graspd ") + GRASPD_VERSION);
  app.require_subcommand(1);
  int exit_code = 0;
  graspd::commands::add_describe_command(app, exit_code);
  graspd::commands::add_normals_command(app, exit_code);
  graspd::commands::add_capture_command(app, exit_code);
  graspd::commands::add_sweep_command(app, exit_code);
  graspd::commands::add_merge_command(app, exit_code);
  graspd::commands::add_experiment_command(app, exit_code);
  graspd::commands::add_serve_command(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;  // CLI11's own codes differ by error; --help is not one
  }
  return exit_code;
}
