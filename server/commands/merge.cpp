// merge.cpp — `graspd merge`: the records of a sharded sweep's shards (`graspd sweep --shard`)
// as one file, byte for byte the unsharded run's (server/experiment/shard_records.h).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>

#include "server/commands/commands.h"
#include "server/experiment/shard_records.h"

namespace graspd::commands {

void add_merge_command(CLI::App& app, int& exit_code) {
  struct Options {
    std::vector<std::string> inputs;
    std::string out;
  };
  auto options = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "merge", "merge the records of a sharded sweep's shards, in attempt order");
  cmd->add_option("inputs", options->inputs,
                  "shard records files, their .shard.json manifests, or folders of them")
      ->required();
  cmd->add_option("--out", options->out, "the merged records (JSON lines)")->required();
  cmd->callback([options, &exit_code] {
    run_guarded("merge", exit_code, [&] {
      const MergeSummary merged = merge_shard_records(options->inputs, options->out);
      std::fprintf(stderr, "merged %zu shards, %zu attempts (plan %s) into %s\n", merged.shards,
                   merged.attempts, merged.plan_digest.c_str(), options->out.c_str());
      return 0;
    });
  });
}

}  // namespace graspd::commands
