// sweep.cpp — `graspd sweep`: grasp sweeps from the command line, one JSON record per attempt
// (JSONL, in attempt order) and a summary shaped like the paper's Tables 1 and 2. `--paper`
// runs the paper's data set (paper_sweeps.h) and prints the paper's tables beside ours;
// `--scaled` the scaled version of it. `--shard i/N` runs one shard of the sweep (sweep_shard.h)
// and writes its manifest beside the records, for `graspd merge`.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "core/common/fnv1a.h"
#include "core/geometry/rotations.h"
#include "physics/simulation/physics_params.h"
#include "physics/sweeps/paper_sweeps.h"
#include "physics/sweeps/sweep_shard.h"
#include "server/commands/cloud_preparation.h"
#include "server/commands/commands.h"
#include "server/commands/number_validators.h"
#include "server/commands/param_flags.h"
#include "server/commands/progress_bar.h"
#include "server/commands/stock_objects.h"
#include "server/experiment/grasp_record_json.h"
#include "server/experiment/records_file.h"
#include "server/experiment/shard_records.h"

namespace graspd::commands {
namespace {

struct SweepOptions {
  std::vector<std::string> objects;
  std::string objects_dir = stock_objects_dir();
  std::string cache_dir;
  std::vector<std::vector<double>> poses;  // ROLL,PITCH,YAW (rad) per start pose
  int points = 5;
  std::string angle_set = "4";              // --angle-set: the paper's set of 4 or of 5 rolls
  std::vector<double> angles_deg;           // --angle-deg: these rolls instead (the set "custom")
  std::vector<std::string> retired_angles;  // --angles, refused with a pointer to the two above
  std::uint64_t seed = 1;
  int threads = 0;
  bool paper = false;
  bool scaled = false;
  int rest_poses = 3;  // --paper with --object: resting poses per object
  std::string object_set = "schulz2017";
  std::string sampler = "kmeans";
  bool noise = false;
  bool per_pose = false;
  std::string out;
  std::string shard;  // "i/N", empty for the whole sweep
  ParamFlags physics;
};

using Counts = OutcomeCounts;  // success, failed, unfeasible

void print_row(const std::string& object, const std::string& angles, const Counts& ours,
               const Counts* paper) {
  const int total = ours[0] + ours[1] + ours[2], executed = ours[0] + ours[1];
  std::printf("%-10s %6s %8d %7d %11d %6d   %5.0f%% %5.0f%%", object.c_str(), angles.c_str(),
              ours[0], ours[1], ours[2], total, total ? 100.0 * executed / total : 0.0,
              executed ? 100.0 * ours[0] / executed : 0.0);
  if (paper)
    std::printf("   | %4d %4d %4d %4d", (*paper)[0], (*paper)[1], (*paper)[2],
                (*paper)[0] + (*paper)[1] + (*paper)[2]);
  std::printf("\n");
}

// Table 2 (per object and angle set), Table 1 (per angle set) and per object, with the paper's
// counts beside ours for --paper (its printed totals for the hammer are swapped; these are the
// sums of its own counts).
void print_tables(const std::map<std::pair<std::string, std::string>, Counts>& table, bool paper) {
  std::printf("%-10s %6s %8s %7s %11s %6s %8s %6s%s\n", "object", "angles", "success", "failed",
              "unfeasible", "total", "executed", "succ.",
              paper ? "   | paper: S    F    U    T" : "");
  std::map<std::string, Counts> by_set, by_object;
  Counts all{0, 0, 0}, paper_all{0, 0, 0};
  std::map<std::string, Counts> paper_by_set;
  for (const auto& [key, counts] : table) {
    const auto known = paper_table2().find(key);
    const Counts* reference = paper && known != paper_table2().end() ? &known->second : nullptr;
    print_row(key.first, key.second, counts, reference);
    for (std::size_t k = 0; k < 3; ++k) {
      by_set[key.second][k] += counts[k];
      by_object[key.first][k] += counts[k];
      all[k] += counts[k];
      if (reference) {
        paper_by_set[key.second][k] += (*reference)[k];
        paper_all[k] += (*reference)[k];
      }
    }
  }
  for (const auto& [set, counts] : by_set)
    print_row("all", set, counts, paper ? &paper_by_set[set] : nullptr);
  for (const auto& [object, counts] : by_object) print_row(object, "all", counts, nullptr);
  print_row("total", "-", all, paper ? &paper_all : nullptr);
}

// Success / failed / unfeasible per object, pose and angle set.
void print_pose_table(const std::map<std::array<std::string, 3>, Counts>& table) {
  std::printf("\n%-10s %-10s %6s %8s %7s %11s %6s %8s %6s\n", "object", "pose", "angles", "success",
              "failed", "unfeasible", "total", "executed", "succ.");
  for (const auto& [key, c] : table) {
    const int total = c[0] + c[1] + c[2], executed = c[0] + c[1];
    std::printf("%-10s %-10s %6s %8d %7d %11d %6d   %5.0f%% %5.0f%%\n", key[0].c_str(),
                key[1].c_str(), key[2].c_str(), c[0], c[1], c[2], total,
                total ? 100.0 * executed / total : 0.0, executed ? 100.0 * c[0] / executed : 0.0);
  }
}

// The roll angles of --angle-set or --angle-deg and the set's name in the records and the
// summary: "4", "5", or "custom" for a list, as the server names them.
PaperSweep angle_sweep(const SweepOptions& o) {
  if (o.angles_deg.empty()) {
    PaperSweep job{*parse_angle_set(o.angle_set), {}};  // "4" or "5": the flag's choices
    job.config.angles_deg = angle_set(std::stoi(o.angle_set));
    return job;
  }
  PaperSweep job{AngleSet::custom, {}};
  job.config.angles_deg = o.angles_deg;
  return job;
}

// What a shard's manifest records of the command line (for people, and merge's messages).
nlohmann::json shard_configuration(const SweepOptions& o, const std::vector<PaperSweep>& jobs) {
  nlohmann::json angle_sets = nlohmann::json::array();
  for (const PaperSweep& job : jobs) angle_sets.push_back(to_string(job.angle_set));
  return {{"data_set", o.paper    ? "paper"
                       : o.scaled ? "scaled"
                                  : "objects"},
          {"object_set", jobs.front().config.object_set},
          {"objects", o.objects},
          {"seed", o.seed},
          {"noise", o.noise},
          {"sampler", to_string(jobs.front().config.sampler)},
          {"angle_sets", angle_sets}};
}

// The sweeps the options ask for: the paper's (both angle sets; its objects or --object's in
// their resting poses), or --object's in --pose's orientations with one angle set.
std::vector<PaperSweep> sweep_jobs(const SweepOptions& o) {
  std::vector<PaperSweep> jobs;
  if (o.paper || o.scaled) {
    PaperSweepOptions paper;
    paper.object_set = parse_object_set(o.object_set);
    paper.scaled = o.scaled;
    paper.objects_dir = o.objects_dir;
    paper.cache_dir = o.cache_dir;
    paper.objects = o.objects;  // none: the paper's three
    paper.resting.max_poses = o.rest_poses;
    paper.resting.seed = o.seed;
    std::vector<std::string> notes;
    jobs = paper_sweeps(paper, &notes);
    for (const std::string& note : notes) std::fprintf(stderr, "%s\n", note.c_str());
  } else {
    if (o.objects.empty())
      throw std::invalid_argument("give --object NAME (repeatable), --paper or --scaled");
    PaperSweep job = angle_sweep(o);
    if (o.sampler != "kmeans" && o.sampler != "labels")
      throw std::invalid_argument("--sampler takes kmeans or labels");
    job.config.sampler = o.sampler == "labels" ? GraspSampler::labels : GraspSampler::kmeans;
    std::vector<Eigen::Matrix3f> poses;
    for (const std::vector<double>& v : o.poses) {
      if (v.size() != 3)
        throw std::invalid_argument("--pose needs ROLL,PITCH,YAW in radians, got " +
                                    std::to_string(v.size()) + " numbers");
      poses.push_back(rpy_rotation(v[0], v[1], v[2]));
    }
    if (poses.empty()) poses.push_back(Eigen::Matrix3f::Identity());
    for (const std::string& name : o.objects)
      job.config.objects.push_back(sweep_object(name, o.objects_dir, o.cache_dir, poses,
                                                std::vector<int>(poses.size(), o.points)));
    jobs.push_back(std::move(job));
  }
  return jobs;
}

// One angle set's plan on stderr: its attempts, and each pose's points and coverage.
void print_plan(const std::string& angle_set, const SweepPlan& plan) {
  std::cerr << "angle set " << angle_set << ": " << plan.attempts.size() << " attempts on "
            << plan.poses.size() << " poses";
  for (const PlannedPose& pose : plan.poses)
    std::fprintf(stderr,
                 "\n  %s %s: %zu points seen, %zu grasp points, coverage max %.3f m, p95 %.3f m",
                 pose.object.c_str(), pose.pose_name.c_str(), pose.cloud_points, pose.grasp_points,
                 pose.coverage.max_m, pose.coverage.p95_m);
  std::cerr << '\n';
}

// An attempt that got as far as the shake: a success or a drop during it, the object never
// fixed to the palm.
bool reached_shake(const GraspRecord& r) {
  return !r.attached &&
         (r.outcome == GraspOutcome::success || r.reason == GraspReason::dropped_on_shake);
}

int run_sweep_command(const SweepOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  std::optional<SweepShard> shard;
  if (!o.shard.empty()) shard = parse_shard(o.shard);  // (checked, with --out, by the parser)
  std::vector<PaperSweep> jobs = sweep_jobs(o);

  // A manifest left by an earlier run of this shard would vouch for the records being replaced.
  if (shard) std::filesystem::remove(shard_manifest_path(o.out));
  std::optional<RecordsWriter> writer;
  if (!o.out.empty()) writer.emplace(o.out, shard.value_or(SweepShard{}));
  std::map<std::pair<std::string, std::string>, Counts> table;
  std::map<std::array<std::string, 3>, Counts> pose_table;
  std::size_t attempts = 0, attempts_run = 0, shaken = 0;
  std::uint64_t plan_hash = kFnv1aOffset;  // a shard's: of everything that decides the records
  double planning_s = 0.0;
  SweepPlan first_plan;
  double attempts_s = 0.0;
  auto since = [](std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  };
  for (PaperSweep& job : jobs) {
    job.config.seed = o.seed;
    job.config.camera.noise.enabled = o.noise;
    job.config.camera.noise.seed = o.seed;
    o.physics.apply(physics_fields(), job.config.physics);
    if (&job == &jobs.front()) print_physics_notes(o.physics);
    const auto planning_start = std::chrono::steady_clock::now();
    // The paper's angle sets share their poses and grasp points: plan them once.
    const bool replan = &job == &jobs.front() || !(o.paper || o.scaled);
    const SweepPlan plan =
        replan ? plan_sweep(job.config, o.threads) : with_angles(first_plan, job.config.angles_deg);
    if (&job == &jobs.front()) first_plan = plan;
    planning_s += since(planning_start);
    if (shard) plan_hash = sweep_digest(job.config, job.angle_set, plan, plan_hash);
    print_plan(to_string(job.angle_set), plan);
    std::unique_ptr<ProgressBar> bar;
    SweepCallbacks callbacks;
    if (isatty(STDERR_FILENO)) {
      bar = std::make_unique<ProgressBar>("attempts", std::cerr);
      callbacks.progress = [&](std::size_t done, std::size_t total) { bar->update(done, total); };
    }
    const std::size_t first = attempts;  // attempts are numbered over every angle set
    callbacks.selected = [&](std::size_t i) { return !shard || shard->holds(first + i); };
    callbacks.on_record = [&](std::size_t i, const GraspRecord& r) {
      if (!writer) return;
      const PlannedPose& pose = plan.poses[plan.attempt_pose[i]];
      writer->add(
          first + i,
          to_json(r, sweep_record_context(job.config, job.angle_set, pose, first + i)).dump());
    };
    const auto attempts_start = std::chrono::steady_clock::now();
    const auto records = run_sweep(plan, o.threads, callbacks);
    attempts_s += since(attempts_start);
    if (bar) bar->finish();
    for (std::size_t i = 0; i < records.size(); ++i) {
      if (!records[i]) continue;
      ++attempts_run;
      const GraspRecord& r = *records[i];
      shaken += reached_shake(r);
      ++table[{r.object, to_string(job.angle_set)}][static_cast<int>(r.outcome)];
      const PlannedPose& pose = plan.poses[plan.attempt_pose[i]];
      ++pose_table[{r.object, pose.pose_name, to_string(job.angle_set)}]
                  [static_cast<int>(r.outcome)];
    }
    attempts += plan.attempts.size();
  }
  if (writer) writer->finish();
  if (shard) {
    write_shard_manifest(shard_manifest("sweep", *shard, attempts, plan_hash, *writer, o.out,
                                        shard_configuration(o, jobs)),
                         o.out);
    std::fprintf(stderr, "shard %s: %zu of %zu attempts; manifest %s\n", shard->text().c_str(),
                 attempts_run, attempts, shard_manifest_path(o.out).c_str());
  }
  const double seconds = since(start);
  print_tables(table, o.paper && !o.scaled);
  if (o.per_pose) print_pose_table(pose_table);
  if (jobs.front().config.physics.shake)
    std::fprintf(stderr, "shake: %zu of %zu attempts were shaken (the others failed before it%s)\n",
                 shaken, attempts_run,
                 jobs.front().config.physics.success_model == SuccessModel::grasp_fix
                     ? " or were fixed to the palm"
                     : "");
  std::fprintf(stderr, "%zu attempts in %.1f s (planning %.1f s, attempts %.1f s: %.0f/s)%s\n",
               attempts_run, seconds, planning_s, attempts_s,
               attempts_s > 0 ? double(attempts_run) / attempts_s : 0.0,
               o.out.empty() ? "" : ("; wrote " + o.out).c_str());
  return 0;
}

}  // namespace

void add_sweep_command(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<SweepOptions>();
  SweepOptions& o = *options;
  CLI::App* cmd =
      app.add_subcommand("sweep", "run grasp attempts: objects × poses × points × rolls");
  cmd->add_option("--object", o.objects,
                  "drill, hammer, can, a model folder, a URDF or a mesh: O1,O2,… (repeatable); "
                  "with --paper or --scaled, these objects in their resting poses (an object "
                  "set, a folder of model folders, stands for its members)")
      ->delimiter(',')
      ->default_str("none");
  cmd->add_option("--pose", o.poses, "start orientation ROLL,PITCH,YAW in radians (repeatable)")
      ->default_str("upright")
      ->delimiter(',')
      ->check(finite_number());
  cmd->add_option("--points", o.points, "grasp points per pose")->check(CLI::Range(1, 1000));
  CLI::Option* set = cmd->add_option("--angle-set", o.angle_set,
                                     "the paper's rolls: 4 (0,45,90,135) or 5 (0,36,72,108,144)")
                         ->check(CLI::IsMember({"4", "5"}));
  cmd->add_option("--angle-deg", o.angles_deg, "these rolls in degrees A,B,… instead of a set")
      ->delimiter(',')
      ->check(finite_number())
      ->default_str("none")
      ->excludes(set);
  // --angles meant a set (4) or a list of degrees (4,5): gone, with a pointer to its successors.
  cmd->add_option("--angles", o.retired_angles)->group("");
  cmd->add_option("--seed", o.seed, "seed for grasp-point sampling and sensor noise");
  cmd->add_option("--threads", o.threads, "worker threads (0 = all cores)")->check(thread_count());
  cmd->add_flag("--paper", o.paper, "the paper's data set (Tables 1 and 2)");
  cmd->add_option("--rest-poses", o.rest_poses,
                  "--paper/--scaled with --object: resting poses swept per object")
      ->check(CLI::Range(1, 16));
  cmd->add_flag("--scaled", o.scaled, "the paper's data set scaled up: every pose, finer sampling");
  cmd->add_option("--object-set", o.object_set,
                  "--paper/--scaled objects: schulz2017 (the authors') or gazebo (stock)")
      ->check(CLI::IsMember({"schulz2017", "gazebo"}));
  cmd->add_option("--sampler", o.sampler,
                  "grasp points for --object: kmeans (--points per pose) or labels (the authors')")
      ->check(CLI::IsMember({"kmeans", "labels"}));
  cmd->add_flag("--noise", o.noise, "sense with the Kinect-like noise model");
  cmd->add_flag("--per-pose", o.per_pose, "also print the counts per object, pose and angle set");
  add_object_folder_options(*cmd, o.objects_dir, o.cache_dir);
  CLI::Option* out = cmd->add_option("--out", o.out, "records as JSON lines, in attempt order");
  cmd->add_option("--shard", o.shard,
                  "INDEX/COUNT: run only shard INDEX (from 0) of COUNT; --out gets a manifest "
                  "beside it for `graspd merge`")
      ->check(shard_text())
      ->needs(out);
  o.physics.add_all(*cmd, physics_fields(), PhysicsParams{}, "Physics");
  cmd->callback([options, &exit_code] {
    if (!options->retired_angles.empty())
      throw CLI::ValidationError("--angles",
                                 "is gone: --angle-set 4|5 names one of the paper's "
                                 "roll sets, --angle-deg A,B lists degrees");
    run_guarded("sweep", exit_code, [&] { return run_sweep_command(*options); });
  });
}

}  // namespace graspd::commands
