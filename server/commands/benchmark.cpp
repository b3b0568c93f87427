// benchmark.cpp — `graspd benchmark`: the closed-loop grasp benchmark in-process
// (server/experiment/benchmark.h). Trains the models, executes every planner's picks on the
// unseen objects' resting poses, prints the table and writes the report folder (--out DIR:
// benchmark_report.h).
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <memory>

#include "physics/simulation/physics_params.h"
#include "proto/benchmark_table.h"
#include "proto/jsonrpc.h"
#include "proto/request_flags.h"
#include "proto/requests.h"
#include "server/commands/commands.h"
#include "server/commands/number_validators.h"
#include "server/commands/param_flags.h"
#include "server/commands/stock_objects.h"
#include "server/experiment/benchmark.h"
#include "server/experiment/benchmark_report.h"

namespace graspd::commands {
namespace {

struct BenchmarkCommandOptions {
  proto::RequestFlags request_flags;  // --train, --test, --model, --planners, … (the table)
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
  print_physics_notes(o.physics);
  std::vector<std::string> notes;
  BenchmarkEnvironment environment;
  environment.objects_dir = o.objects_dir;
  environment.cache_dir = o.cache_dir;
  environment.threads = o.threads;
  environment.notes = &notes;
  check_benchmark_request(request);  // before the model file is read
  if (!request.model.empty()) environment.model = model_from_file(request.model);
  const BenchmarkResult result = run_benchmark(request, environment);
  for (const std::string& note : notes) std::cerr << "note: " << note << '\n';
  if (!request.model.empty())
    std::cerr << "model planners use " << request.model << '\n';
  else if (!result.models.empty())
    std::cerr << "trained on " << result.training_executed << " executed attempts ("
              << result.training_attempts << " planned) in " << result.training_s << " s\n";
  std::cerr << "test poses planned and every candidate executed in " << result.test_s << " s\n";
  const nlohmann::json results = benchmark_json(result);
  std::cout << proto::benchmark_table(results);
  if (const std::string answer = proto::benchmark_answer_text(results); !answer.empty())
    std::cout << '\n' << answer;
  if (!o.out.empty()) {
    std::filesystem::create_directories(o.out);
    write_benchmark_report(result, ConfinedDir::open_root(o.out, o.out));
    std::cerr << "report in " << o.out << "/report.md (results.json, report.html, "
              << "candidates.csv" << (result.models.empty() ? "" : ", models/") << ")\n";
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
  cmd->add_option("--out", o.out,
                  "report folder: results.json, report.md, report.html, candidates.csv, models/");
  cmd->add_option("--threads", o.threads, "worker threads (0 = all cores)")->check(thread_count());
  add_object_folder_options(*cmd, o.objects_dir, o.cache_dir);
  o.physics.add_all(*cmd, physics_fields(), PhysicsParams{}, "Physics");
  cmd->callback([options, &exit_code] {
    run_guarded("benchmark", exit_code, [&] { return run_benchmark_command(*options); });
  });
}

}  // namespace graspd::commands
