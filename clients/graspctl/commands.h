// commands.h — graspctl's subcommands, one registration function per group, as the graspd
// binary's server/commands/ does. Each adds its subcommands to `app`; a subcommand's callback
// sets `action`, which main() runs after parsing, so that a usage error or --help never opens
// a connection. Each group keeps its arguments in a struct the callbacks share, and `options`
// (the connection flags) must outlive the parse and the action.
#pragma once

#include <functional>

#include "clients/graspctl/client_session.h"

namespace CLI {
class App;
}

namespace graspd::graspctl {

using Action = std::function<int()>;

// info, health (exit 1 unless status and storage are ok), discover, call METHOD [PARAMS].
void add_server_commands(CLI::App& app, const Options& options, Action& action);

// object submit|list|get|delete, capture, describe.
void add_object_commands(CLI::App& app, const Options& options, Action& action);

// sweep, job status|cancel|follow|list|results.
void add_job_commands(CLI::App& app, const Options& options, Action& action);

// experiment: start the paper's experiment, follow it, print its AUC table and the report.
void add_experiment_command(CLI::App& app, const Options& options, Action& action);

// benchmark: start the closed-loop benchmark, follow it, print success@k per planner.
void add_benchmark_command(CLI::App& app, const Options& options, Action& action);

// models (model.list) and plan (grasp.plan: a trained model as a planner).
void add_model_commands(CLI::App& app, const Options& options, Action& action);
void add_plan_command(CLI::App& app, const Options& options, Action& action);

}  // namespace graspd::graspctl
