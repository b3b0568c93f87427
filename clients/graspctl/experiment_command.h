// experiment_command.h — `graspctl experiment`: start the paper's experiment on the server,
// follow it, and print its AUC table and where the report is; `graspctl models` and `plan`
// use the classifiers it trained.
#pragma once

#include <functional>

#include "client_session.h"

namespace CLI {
class App;
}

namespace graspd::graspctl {

// Registers the subcommand; its callback sets `action` (run after parsing).
void add_experiment_command(CLI::App& app, const Options& options, std::function<int()>& action);

// `graspctl models` (model.list) and `graspctl plan` (grasp.plan: the model as a planner).
void add_model_commands(CLI::App& app, const Options& options, std::function<int()>& action);

// The AUC table of an experiment's results.json: a row per experiment, a column per feature
// row, the bootstrap interval of DCH beside it.
void print_auc_table(const nlohmann::json& results);

}  // namespace graspd::graspctl
