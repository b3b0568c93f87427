// job_commands.cpp — graspctl sweep and job status|cancel|follow|list|results: starting grasp
// sweeps on the server and watching, cancelling and reading back its jobs.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>

#include "clients/graspctl/commands.h"
#include "proto/request_flags.h"
#include "proto/requests.h"

namespace graspd::graspctl {
namespace {

using nlohmann::json;

// --paper, --object-set, --scaled, --seed, --noise and --name come from the request table
// (proto/requests.h); the objects, their poses and the rolls take flags of their own form.
struct SweepArgs {
  proto::RequestFlags request;
  std::vector<std::string> objects;
  int points_per_pose = proto::SweepObjectRequest{}.points_per_pose;
  bool follow = false;
  std::string key;
  std::vector<std::vector<double>> poses;  // ROLL,PITCH,YAW per --pose
  std::vector<double> angles_deg;
  std::vector<std::string> physics;  // NAME=VALUE overrides
};

json sweep_params(const SweepArgs& a) {
  json p = a.request.given();
  if (!a.physics.empty()) p["physics"] = physics_overrides(a.physics);
  for (const std::string& x : a.objects) {
    json entry = {{"object", x}, {"points_per_pose", a.points_per_pose}};
    if (!a.poses.empty()) entry["poses"] = a.poses;
    p["objects"].push_back(entry);
  }
  if (!a.angles_deg.empty()) p["angles_deg"] = a.angles_deg;
  if (!a.key.empty()) p["client_key"] = a.key;
  return p;
}

void add_sweep(CLI::App& app, const Options& o, Action& action) {
  auto args = std::make_shared<SweepArgs>();
  auto* sweep = app.add_subcommand("sweep", "start a grasp sweep job");
  sweep->add_option("--object", args->objects, "mesh object ids O1,O2,… (repeatable)")
      ->delimiter(',');
  sweep->add_option("--points", args->points_per_pose, "grasp points per pose")
      ->check(CLI::Range(1, 1000));
  args->request.add(*sweep, proto::sweep_request_table(), /*server_fields=*/true,
                    {"objects", "angles_deg", "physics"});
  sweep->add_option("--physics", args->physics,
                    "a simulation parameter override NAME=VALUE (success_model=hold, "
                    "time_step_s=0.002, …; repeatable)");
  sweep
      ->add_option("--pose", args->poses,
                   "start orientation ROLL,PITCH,YAW in radians (repeatable)")
      ->delimiter(',');
  sweep
      ->add_option("--angle-deg", args->angles_deg,
                   "roll angles in degrees A,B,… (default 0,45,90,135)")
      ->delimiter(',');
  sweep->add_option("--key", args->key, "client key: retrying with it does not start a second job");
  sweep->add_flag("--follow", args->follow, "show progress until the job ends");
  sweep->callback([&o, &action, args] {
    for (const auto& pose : args->poses)
      if (pose.size() != 3)
        throw CLI::ValidationError("--pose needs ROLL,PITCH,YAW, got " +
                                   std::to_string(pose.size()) + " numbers");
    action = [&o, args] {
      auto client = open(o);
      const json started = client->call("sweep.start", sweep_params(*args));
      print_start_warnings(started);
      if (!args->follow) {
        emit(o, started, [](const json& r) {
          std::printf("%s %s\n", r.value("job", "").c_str(), r.value("state", "").c_str());
        });
        return 0;
      }
      const json status = follow(*client, started["job"], o.json_output);
      emit(o, status, print_job);
      return status["state"] == "succeeded" ? 0 : 4;
    };
  });
}

// Every record of a job, a page at a time, as JSON lines to `sink`.
std::size_t write_results(client::RpcClient& client, const std::string& job, std::ostream& sink) {
  std::size_t written = 0;
  for (json offset = 0; !offset.is_null();) {
    const json page =
        client.call("job.results", {{"job", job}, {"offset", offset}, {"limit", 1000}});
    for (const json& r : page["records"]) sink << r.dump() << '\n', ++written;
    offset = page["next_offset"];
  }
  return written;
}

void add_job_group(CLI::App& app, const Options& o, Action& action) {
  auto* job = app.add_subcommand("job", "status, list, cancel, results, follow");
  job->require_subcommand(1);
  auto id = std::make_shared<std::string>();
  for (const std::string verb : {"status", "cancel", "follow"}) {
    auto* sub = job->add_subcommand(verb, verb + " a job");
    sub->add_option("id", *id)->required();
    sub->callback([&o, &action, id, verb] {
      action = [&o, id, verb] {
        auto client = open(o);
        const json status = verb == "follow" ? follow(*client, *id, o.json_output)
                                             : client->call("job." + verb, {{"job", *id}});
        emit(o, status, print_job);
        return verb == "follow" && status["state"] != "succeeded" ? 4 : 0;
      };
    });
  }
  job->add_subcommand("list", "every job")->callback([&o, &action] {
    action = [&o] {
      emit(o, open(o)->call("job.list"), [](const json& r) {
        for (const json& j : r["jobs"]) print_job(j);
      });
      return 0;
    };
  });
  auto out = std::make_shared<std::string>();
  auto* results = job->add_subcommand("results", "every attempt record as JSON lines");
  results->add_option("id", *id)->required();
  results->add_option("--out", *out, "write to this file instead of standard output");
  results->callback([&o, &action, id, out] {
    action = [&o, id, out] {
      auto client = open(o);
      if (out->empty()) {
        write_results(*client, *id, std::cout);
        return 0;
      }
      std::ofstream file(*out);
      if (!file) throw std::runtime_error("cannot open '" + *out + "' for writing");
      const std::size_t written = write_results(*client, *id, file);
      std::fprintf(stderr, "%zu records written to %s\n", written, out->c_str());
      return 0;
    };
  });
}

}  // namespace

void add_job_commands(CLI::App& app, const Options& o, Action& action) {
  add_sweep(app, o, action);
  add_job_group(app, o, action);
}

}  // namespace graspd::graspctl
