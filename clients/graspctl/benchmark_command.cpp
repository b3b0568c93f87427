// benchmark_command.cpp — graspctl benchmark: the closed-loop benchmark as a server job
// (benchmark.start), followed to its end, its table printed from benchmark.results.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>

#include "clients/graspctl/commands.h"
#include "proto/benchmark_table.h"
#include "proto/request_flags.h"
#include "proto/requests.h"

namespace graspd::graspctl {

using nlohmann::json;

namespace {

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
        std::printf("%s", proto::benchmark_table(r["results"]).c_str());
        if (const std::string a = proto::benchmark_answer_text(r["results"]); !a.empty())
          std::printf("\n%s", a.c_str());
        std::printf("report in DATA_DIR/%s\n", r.value("report_dir", "").c_str());
        for (const json& note : r.value("notes", json::array()))
          std::printf("note: %s\n", note.get<std::string>().c_str());
      });
      return 0;
    };
  });
}

}  // namespace graspd::graspctl
