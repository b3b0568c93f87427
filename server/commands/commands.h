// commands.h — the subcommands of the graspd binary (the offline tools and `serve`). Each add_*
// registers a CLI11 subcommand whose callback runs the command and stores its exit code in
// `exit_code` (0 success, 1 runtime failure; run_graspd() turns every usage error CLI11 reports
// into 2).
#pragma once

#include <functional>

namespace CLI {
class App;
}

namespace graspd::commands {

// Runs a command's body: its return value becomes the exit code; an exception becomes
// "graspd NAME: error: …" on stderr and exit code 1.
void run_guarded(const char* name, int& exit_code, const std::function<int()>& body);

// The whole command line of the graspd binary: parses argv, runs the chosen command and returns
// the process's exit code (0, 1, or 2 for a usage error).
int run_graspd(int argc, char** argv);

void add_describe_command(CLI::App& app, int& exit_code);
void add_normals_command(CLI::App& app, int& exit_code);
void add_capture_command(CLI::App& app, int& exit_code);
void add_sweep_command(CLI::App& app, int& exit_code);
void add_merge_command(CLI::App& app, int& exit_code);
void add_experiment_command(CLI::App& app, int& exit_code);
void add_benchmark_command(CLI::App& app, int& exit_code);
void add_execute_command(CLI::App& app, int& exit_code);
void add_serve_command(CLI::App& app, int& exit_code);

}  // namespace graspd::commands
