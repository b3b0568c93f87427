// execute.cpp — `graspd execute`: grasps a user's planner chose, executed as the benchmark
// executes its candidates (server/experiment/given_grasps.h): one line per attempt on stdout,
// the attempt records as JSON with --out, the sensed cloud the indices refer to with
// --cloud-out (PCD with normals).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <memory>

#include "core/io/cloud_io.h"
#include "physics/simulation/physics_params.h"
#include "proto/request_flags.h"
#include "proto/requests.h"
#include "server/commands/commands.h"
#include "server/commands/number_validators.h"
#include "server/commands/param_flags.h"
#include "server/commands/stock_objects.h"
#include "server/experiment/given_grasps.h"
#include "server/experiment/shard_files.h"

namespace graspd::commands {
namespace {

struct ExecuteCommandOptions {
  proto::RequestFlags request_flags;  // --object, --pose, --points, … (the request table)
  std::string out, cloud_out;
  std::string objects_dir = stock_objects_dir();
  std::string cache_dir;
  int threads = 0;
  ParamFlags physics;
};

int run_execute_command(const ExecuteCommandOptions& o) {
  nlohmann::json params = o.request_flags.given();
  params["physics"] = o.physics.overrides(physics_fields());
  const proto::ExecuteRequest request =
      proto::checked_request(proto::execute_request_table(), params, "execute");
  std::vector<std::string> notes;
  const ExecutedGrasps executed =
      execute_grasps(request, o.objects_dir, o.cache_dir, o.threads, false, &notes);
  for (const std::string& note : notes) std::cerr << "note: " << note << '\n';
  std::printf("%s in pose %s (of %zu: the sensed cloud has %zu points)\n",
              executed.pose.object.c_str(), executed.pose.pose_name.c_str(),
              executed.pose_names.size(), executed.pose.cloud->size());
  std::printf("%8s %9s %11s  %s\n", "point", "roll deg", "outcome", "reason");
  std::size_t successes = 0;
  for (const GraspRecord& r : executed.records) {
    std::printf("%8u %9.1f %11s  %s\n", r.cloud_index, r.roll_deg, to_string(r.outcome),
                to_string(r.reason));
    successes += r.outcome == GraspOutcome::success;
  }
  std::printf("%zu of %zu attempts succeeded\n", successes, executed.records.size());
  if (!o.out.empty()) write_file_atomically(o.out, executed_json(executed).dump(1) + "\n");
  if (!o.cloud_out.empty()) write_point_cloud_pcd(o.cloud_out, *executed.pose.cloud);
  return 0;
}

}  // namespace

void add_execute_command(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<ExecuteCommandOptions>();
  ExecuteCommandOptions& o = *options;
  CLI::App* cmd = app.add_subcommand(
      "execute",
      "execute chosen grasps (cloud points × rolls) on an object's resting pose as the "
      "benchmark does");
  o.request_flags.add(*cmd, proto::execute_request_table(), /*server_fields=*/false);
  cmd->add_option("--out", o.out, "the attempt records as JSON");
  cmd->add_option("--cloud-out", o.cloud_out,
                  "the sensed cloud (PCD, with normals) whose point indices --points takes");
  cmd->add_option("--threads", o.threads, "worker threads (0 = all cores)")->check(thread_count());
  add_object_folder_options(*cmd, o.objects_dir, o.cache_dir);
  o.physics.add_all(*cmd, physics_fields(), PhysicsParams{}, "Physics");
  cmd->callback([options, &exit_code] {
    run_guarded("execute", exit_code, [&] { return run_execute_command(*options); });
  });
}

}  // namespace graspd::commands
