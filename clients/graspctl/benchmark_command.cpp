// benchmark_command.cpp — graspctl benchmark: the closed-loop benchmark as a server job
// (benchmark.start), followed to its end, its table printed from benchmark.results.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>

#include "clients/graspctl/commands.h"
#include "proto/request_flags.h"
#include "proto/requests.h"

namespace graspd::graspctl {

using nlohmann::json;

namespace {

// One line per planner: success@1 and success@k with their Wilson intervals, the planning time.
void print_benchmark_table(const json& results) {
  std::size_t candidates = 0, successes = 0;
  for (const json& pose : results["poses"]) {
    candidates += pose["candidates"].get<std::size_t>();
    successes += pose["candidate_successes"].get<std::size_t>();
  }
  std::printf("%zu test poses of %zu objects, %zu candidates executed, %zu successful\n",
              results["poses"].size(), results["test_objects"].size(), candidates, successes);
  const int k = results["k"];
  std::printf("%-22s %18s %20s %14s\n", "planner", "success@1",
              ("success@" + std::to_string(k)).c_str(), "plan ms p50");
  for (const auto& [name, p] : results["planners"].items()) {
    std::printf("%-22s %3zu/%-3zu %.2f-%.2f %4zu/%-4zu %.2f-%.2f", name.c_str(),
                p["top_successes"].get<std::size_t>(), p["poses"].get<std::size_t>(),
                p["success_at_1_ci"][0].get<double>(), p["success_at_1_ci"][1].get<double>(),
                p["pick_successes"].get<std::size_t>(), p["picks"].get<std::size_t>(),
                p["success_at_k_ci"][0].get<double>(), p["success_at_k_ci"][1].get<double>());
    if (p.contains("planning_s"))
      std::printf(" %14.3f\n", p["planning_s"]["median"].get<double>() * 1000.0);
    else
      std::printf(" %14s\n", "-");
  }
}

struct BenchmarkArgs {
  proto::RequestFlags request;       // benchmark.start's, from its table
  std::vector<std::string> physics;  // NAME=VALUE overrides
  bool no_wait = false;
  std::string key;
};

}  // namespace

void add_benchmark_command(CLI::App& app, const Options& o, Action& action) {
  auto args = std::make_shared<BenchmarkArgs>();
  auto* cmd = app.add_subcommand(
      "benchmark", "run the closed-loop benchmark on the server; print success@k per planner");
  args->request.add(*cmd, proto::benchmark_request_table(), /*server_fields=*/true);
  cmd->add_option("--physics", args->physics,
                  "a simulation parameter override NAME=VALUE (repeatable)");
  cmd->add_option("--key", args->key, "client key: retrying with it does not start a second job");
  cmd->add_flag("--no-wait", args->no_wait, "print the job id and return");
  cmd->callback([&o, &action, args] {
    action = [&o, args] {
      json p = args->request.given();
      if (!args->physics.empty()) p["physics"] = physics_overrides(args->physics);
      if (!args->key.empty()) p["client_key"] = args->key;
      auto client = open(o);
      int code = 0;
      const std::string job =
          start_and_follow(o, *client, "benchmark.start", p, args->no_wait, code);
      if (job.empty()) return code;
      const json outcome = client->call("benchmark.results", {{"job", job}});
      emit(o, outcome, [&](const json& r) {
        print_benchmark_table(r["results"]);
        for (const json& note : r.value("notes", json::array()))
          std::printf("note: %s\n", note.get<std::string>().c_str());
      });
      return 0;
    };
  });
}

}  // namespace graspd::graspctl
