// benchmark.cpp — `graspd benchmark`: the closed-loop grasp benchmark in-process
// (server/experiment/benchmark.h). Trains the models, executes every planner's picks on the
// unseen objects' resting poses, prints the table and writes the JSON result.
#include <CLI/CLI.hpp>
#include <fstream>
#include <iostream>
#include <memory>

#include "physics/simulation/physics_params.h"
#include "proto/jsonrpc.h"
#include "proto/request_flags.h"
#include "proto/requests.h"
#include "server/commands/commands.h"
#include "server/commands/number_validators.h"
#include "server/commands/param_flags.h"
#include "server/commands/stock_objects.h"
#include "server/experiment/benchmark.h"

namespace graspd::commands {
namespace {

struct BenchmarkCommandOptions {
  proto::RequestFlags request_flags;  // --train, --test, --rows, --k, … (the request table)
  std::string out;
  std::string objects_dir = stock_objects_dir();
  std::string cache_dir;
  int threads = 0;
  ParamFlags physics;
};

proto::BenchmarkRequest request_of_flags(const BenchmarkCommandOptions& o) {
  nlohmann::json params = o.request_flags.given();
  params["physics"] = o.physics.overrides(physics_fields());
  return proto::checked_request(proto::benchmark_request_table(), params, "benchmark");
}

int run_benchmark_command(const BenchmarkCommandOptions& o) {
  const proto::BenchmarkRequest request = request_of_flags(o);
  std::vector<std::string> notes;
  const BenchmarkResult result =
      run_benchmark(request, o.objects_dir, o.cache_dir, o.threads, &notes);
  for (const std::string& note : notes) std::cerr << note << '\n';
  std::cerr << "trained on " << result.training_executed << " executed attempts ("
            << result.training_attempts << " planned) in " << result.training_s
            << " s; test poses planned and every candidate executed in " << result.test_s << " s\n";
  print_benchmark(std::cout, result);
  if (!o.out.empty()) {
    std::ofstream file(o.out, std::ios::binary | std::ios::trunc);
    file << benchmark_json(result).dump(1) << '\n';
    file.close();
    if (!file) throw std::runtime_error("writing '" + o.out + "' failed");
    std::cerr << "wrote " << o.out << '\n';
  }
  return 0;
}

}  // namespace

void add_benchmark_command(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<BenchmarkCommandOptions>();
  BenchmarkCommandOptions& o = *options;
  CLI::App* cmd = app.add_subcommand(
      "benchmark",
      "closed-loop grasping on unseen objects: each planner's picks executed, success@k");
  o.request_flags.add(*cmd, proto::benchmark_request_table(), /*server_fields=*/false);
  cmd->add_option("--out", o.out, "the result as JSON (settings, poses, planners, intervals)");
  cmd->add_option("--threads", o.threads, "worker threads (0 = all cores)")->check(thread_count());
  cmd->add_option("--objects-dir", o.objects_dir, "where the stock models live");
  cmd->add_option("--cache-dir", o.cache_dir, "cache for convex decompositions (default: none)");
  o.physics.add_all(*cmd, physics_fields(), PhysicsParams{}, "Physics");
  cmd->callback([options, &exit_code] {
    run_guarded("benchmark", exit_code, [&] { return run_benchmark_command(*options); });
  });
}

}  // namespace graspd::commands
