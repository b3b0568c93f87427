// commands.h — the offline subcommands of the graspd binary. Each add_* registers a CLI11
// subcommand whose callback runs the command and stores its exit code in `exit_code`
// (0 success, 1 runtime failure; usage errors are reported by CLI11 with code 2).
#pragma once

namespace CLI {
class App;
}

namespace graspd::commands {

void add_describe_command(CLI::App& app, int& exit_code);
void add_normals_command(CLI::App& app, int& exit_code);
void add_capture_command(CLI::App& app, int& exit_code);
void add_sweep_command(CLI::App& app, int& exit_code);

}  // namespace graspd::commands
