// experiment.cpp — `graspd experiment`: the paper's learning experiment in-process. Runs the
// grasp data (the paper's or the scaled configuration), the four train/test experiments for
// every feature row, prints the AUC table and writes the report directory
// (server/experiment/experiment_report.h).
//
// On a cluster the data stage runs as shards (`--shard i/N --out-records F`, sweep_shard.h), the
// shards are merged (`graspd merge`), and `--records` runs the learning stage on the merged
// records: it plans again (deterministic) and reads the outcomes instead of simulating them.
// The learning stage's cross-validation trainings shard the same way (`--grid-shard i/N
// --out-grid F` on the records, search_shard.h), and `--grid-results` combines them.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include "core/common/fnv1a.h"
#include "physics/simulation/physics_params.h"
#include "proto/experiment_answer.h"
#include "proto/jsonrpc.h"
#include "proto/request_flags.h"
#include "proto/requests.h"
#include "server/commands/commands.h"
#include "server/commands/number_validators.h"
#include "server/commands/param_flags.h"
#include "server/commands/progress_bar.h"
#include "server/commands/stock_objects.h"
#include "server/experiment/attempt_features.h"
#include "server/experiment/experiment_report.h"
#include "server/experiment/experiment_setup.h"
#include "server/experiment/grasp_dataset.h"
#include "server/experiment/grid_shards.h"
#include "server/experiment/leave_one_out.h"
#include "server/experiment/records_file.h"
#include "server/experiment/search_shard.h"
#include "server/experiment/shard_files.h"
#include "server/experiment/shard_records.h"

namespace graspd::commands {
namespace {

// The command line: the experiment's request (its flags from the request table, as
// experiment.start takes it), and what only the in-process command has.
struct ExperimentCommandOptions {
  proto::RequestFlags request_flags;  // --scaled, --object-set, --seed, --noise, --rows, …
  proto::ExperimentRequest request;   // built from them once parsed
  bool paper = false;  // the default; the flag is accepted for symmetry with --scaled
  std::string out;
  std::string objects_dir = stock_objects_dir();
  std::string cache_dir;
  int threads = 0;
  double smooth_sigma_m = 0.0, smooth_radius_m = 0.0;
  std::string shard;        // "i/N": run this shard of the data stage only
  std::string out_records;  // the data stage's records (JSON lines)
  std::string records;      // learn from these records instead of running the data stage
  std::string grid_shard;   // "i/N": score only this shard of the learning stage's trainings
  std::string out_grid;     // … into this grid shard file
  std::vector<std::string> grid_results;  // combine these grid shards instead of training
  ParamFlags physics;
};

// The data stage: plan, then run the attempts (all, or the shard's) into `data`, writing them to
// --out-records. A shard writes its manifest and leaves `data`'s records empty.
void run_data_stage(const ExperimentCommandOptions& o, const std::vector<PaperSweep>& sweeps,
                    std::vector<AngleSetData>& data, GraspDataCallbacks callbacks) {
  std::optional<SweepShard> shard;
  if (!o.shard.empty()) shard = parse_shard(o.shard);
  if (shard) std::filesystem::remove(shard_manifest_path(o.out_records));
  std::optional<RecordsWriter> writer;
  if (!o.out_records.empty()) writer.emplace(o.out_records, shard.value_or(SweepShard{}));
  if (shard) callbacks.selected = [&](std::size_t attempt) { return shard->holds(attempt); };
  callbacks.on_record = [&](std::size_t s, std::size_t index, std::size_t attempt,
                            const GraspRecord& r) {
    if (!writer) return;
    const SweepPlan& plan = data[s].plan;
    const PlannedPose& pose = plan.poses[plan.attempt_pose[index]];
    writer->add(
        attempt,
        to_json(r, sweep_record_context(sweeps[s].config, data[s].angles, pose, attempt)).dump());
  };
  run_grasp_data(data, o.threads, callbacks);
  if (writer) writer->finish();
  if (!shard) return;
  std::uint64_t plan_hash = kFnv1aOffset;
  std::size_t total = 0;
  nlohmann::json angle_sets = nlohmann::json::array();
  for (std::size_t s = 0; s < data.size(); ++s) {
    plan_hash = sweep_digest(sweeps[s].config, data[s].angles, data[s].plan, plan_hash);
    total += data[s].plan.attempts.size();
    angle_sets.push_back(to_string(data[s].angles));
  }
  nlohmann::json configuration =
      proto::request_json(proto::experiment_request_table(), o.request, /*all=*/true);
  configuration["data_set"] = to_string(paper_configuration(o.request.scaled));
  configuration["angle_sets"] = angle_sets;
  write_shard_manifest(
      shard_manifest("experiment", *shard, total, plan_hash, *writer, o.out_records, configuration),
      o.out_records);
  std::fprintf(stderr,
               "shard %s: %zu of %zu attempts in %s; when every shard is done: graspd merge, then "
               "graspd experiment --records\n",
               shard->text().c_str(), writer->written(), total, o.out_records.c_str());
}

// One grid shard of the learning stage: score its trainings and write them to --out-grid.
int run_grid_shard(const ExperimentCommandOptions& o, const ExperimentRun& run,
                   ExperimentCache& features, const std::string& digest) {
  const SweepShard shard = parse_shard(o.grid_shard);
  GridShardFile file;
  file.shard = shard;
  file.learning_digest = digest;
  file.searches = score_search_shard(run.data, paper_experiments(), run.options, features, shard);
  write_grid_shard(o.out_grid, file);
  std::size_t scored = 0, total = 0;
  for (const SearchScores& s : file.searches) {
    scored += s.tasks.size();
    total += s.size.tasks();
  }
  std::fprintf(stderr,
               "grid shard %s: %zu of %zu trainings in %s; when every grid shard is done: graspd "
               "experiment … --records %s --grid-results <their files or folder>\n",
               shard.text().c_str(), scored, total, o.out_grid.c_str(), o.records.c_str());
  return 0;
}

void print_auc_table(const std::vector<ExperimentResult>& results) {
  if (results.empty()) return;
  std::printf("%-10s", "AUC");
  for (const RowResult& row : results.front().rows) std::printf(" %10s", row.row.c_str());
  std::printf("\n");
  for (const ExperimentResult& result : results) {
    std::printf("%-10s", (std::string(to_string(result.spec.train_angles)) + " -> " +
                          to_string(result.spec.test_angles))
                             .c_str());
    for (const RowResult& row : result.rows)
      std::printf(" %10.3f%s", row.roc.auc, row.roc.constant_scores ? "!" : "");
    std::printf("\n");
  }
}

// The request the flags give, checked as the server checks experiment.start's params.
proto::ExperimentRequest request_of_flags(const ExperimentCommandOptions& o) {
  nlohmann::json params = o.request_flags.given();
  if (o.smooth_sigma_m > 0.0) {
    params["smoothing"] = {{"sigma_m", o.smooth_sigma_m}};
    if (o.smooth_radius_m > 0.0) params["smoothing"]["radius_m"] = o.smooth_radius_m;
  }
  params["physics"] = o.physics.overrides(physics_fields());
  return proto::checked_request(proto::experiment_request_table(), params, "experiment");
}

// Every object held out in turn (leave_one_out.h): the pooled table on stdout with the
// per-object tables, the report folder with --out.
int run_leave_one_out_command(const ExperimentCommandOptions& o, ExperimentRun& run,
                              ExperimentCache& features, double data_s) {
  const auto start = std::chrono::steady_clock::now();
  const LeaveOneOutResult loo = run_leave_one_out(run.data, paper_experiments(), run.options,
                                                  run.options.train_objects, features);
  const double learning_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("pooled over %zu held-out objects\n", loo.folds.size());
  print_auc_table(loo.pooled);
  std::printf("%s", leave_one_out_markdown(loo).c_str());
  if (!o.out.empty()) {
    std::filesystem::create_directories(o.out);
    const ConfinedDir out = ConfinedDir::open_root(o.out, o.out);
    for (const std::string& note : write_leave_one_out_report(run, loo, out))
      std::fprintf(stderr, "note: %s\n", note.c_str());
  }
  std::fprintf(stderr, "data %.1f s, learning %.1f s%s\n", data_s, learning_s,
               o.out.empty() ? "" : ("; report in " + o.out + "/report.md").c_str());
  return 0;
}

int run_experiment_command(ExperimentCommandOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  const auto since = [](std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  };
  o.request = request_of_flags(o);
  print_physics_notes(o.physics);
  ExperimentRun run = experiment_settings(o.request, o.threads, o.objects_dir);

  // The grid shards are checked before the data are planned again.
  std::string grid_digest;
  std::optional<std::vector<SearchScores>> grid_scores;
  if (!o.grid_shard.empty() || !o.grid_results.empty())
    grid_digest = learning_digest(read_file_bytes(o.records), run.options);
  if (!o.grid_results.empty()) grid_scores = read_grid_shards(o.grid_results, grid_digest);

  const proto::SweepRequest sweep = proto::experiment_sweep(o.request);
  std::vector<std::string> notes;
  std::vector<PaperSweep> sweeps =
      paper_sweeps(paper_sweep_options(sweep, o.objects_dir, o.cache_dir), &notes);
  for (const std::string& note : notes) std::fprintf(stderr, "%s\n", note.c_str());
  configure_sweeps(sweeps, sweep);
  run.physics = sweeps.front().config.physics;
  std::unique_ptr<ProgressBar> bar;
  GraspDataCallbacks callbacks;
  callbacks.planned = [&](const std::string& set, const SweepPlan& plan) {
    std::fprintf(stderr, "angle set %s: %zu attempts on %zu poses\n", set.c_str(),
                 plan.attempts.size(), plan.poses.size());
    if (isatty(STDERR_FILENO)) bar = std::make_unique<ProgressBar>("attempts", std::cerr);
  };
  callbacks.progress = [&](const std::string&, std::size_t done, std::size_t total) {
    if (bar) bar->update(done, total);
  };
  run.data = plan_grasp_data(sweeps, o.threads, callbacks);
  if (o.records.empty()) {
    run_data_stage(o, sweeps, run.data, callbacks);
    if (bar) bar->finish();
    if (!o.shard.empty()) return 0;
  } else {
    std::vector<PlannedSet> sets;
    for (std::size_t s = 0; s < sweeps.size(); ++s)
      sets.push_back({&sweeps[s].config, run.data[s].angles, &run.data[s].plan});
    std::vector<std::vector<GraspRecord>> records = read_planned_records(o.records, sets);
    for (std::size_t s = 0; s < sets.size(); ++s) run.data[s].records = std::move(records[s]);
    if (bar) bar->finish();
  }
  const double data_s = since(start);

  const auto learning_start = std::chrono::steady_clock::now();
  ExperimentCache features(o.threads);
  if (!o.request.leave_one_out.empty()) {
    if (!o.grid_shard.empty() || grid_scores)
      throw std::invalid_argument("--leave-one-out does not take grid shards");
    return run_leave_one_out_command(o, run, features, data_s);
  }
  if (!o.grid_shard.empty()) return run_grid_shard(o, run, features, grid_digest);
  if (grid_scores)
    use_search_scores(run.data, paper_experiments(), run.options, features, *grid_scores);
  run.results = run_experiments(run.data, paper_experiments(), run.options, features);
  const double learning_s = since(learning_start);
  print_auc_table(run.results);
  if (const std::string answer = proto::experiment_answer_text(experiment_results_json(run));
      !answer.empty())
    std::printf("\n%s", answer.c_str());
  if (!o.out.empty()) {
    std::filesystem::create_directories(o.out);
    const ConfinedDir out = ConfinedDir::open_root(o.out, o.out);
    for (const std::string& note : write_experiment_report(run, features, out).notes)
      std::fprintf(stderr, "note: %s\n", note.c_str());
  }
  std::fprintf(stderr, "data %.1f s, learning %.1f s%s\n", data_s, learning_s,
               o.out.empty() ? "" : ("; report in " + o.out + "/report.md").c_str());
  return 0;
}

}  // namespace

void add_experiment_command(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<ExperimentCommandOptions>();
  ExperimentCommandOptions& o = *options;
  CLI::App* cmd = app.add_subcommand(
      "experiment", "the paper's experiment: grasp data, SVMs per descriptor, ROC on the hammer");
  o.request_flags.add(*cmd, proto::experiment_request_table(), /*server_fields=*/false);
  cmd->add_flag("--paper", o.paper, "the paper's configuration (the default)")
      ->excludes("--scaled");
  CLI::Option* out =
      cmd->add_option("--out", o.out, "report directory (results.json, report.md, plots, data)");
  cmd->add_option("--threads", o.threads, "worker threads (0 = all cores)")->check(thread_count());
  cmd->add_option("--smooth-sigma-m,--smooth-sigma", o.smooth_sigma_m,
                  "Gaussian smoothing of the sensed clouds before normals, sigma in metres")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--smooth-radius-m,--smooth-radius", o.smooth_radius_m,
                  "smoothing neighbourhood in metres (default 2 x sigma)")
      ->check(CLI::PositiveNumber);
  add_object_folder_options(*cmd, o.objects_dir, o.cache_dir);
  CLI::Option* out_records = cmd->add_option(
      "--out-records", o.out_records, "the data stage's records as JSON lines, in attempt order");
  cmd->add_option("--shard", o.shard,
                  "INDEX/COUNT: run only this shard of the data stage (no learning) into "
                  "--out-records, with a manifest for `graspd merge`")
      ->check(shard_text())
      ->needs(out_records)
      ->excludes(out);
  cmd->add_option("--records", o.records,
                  "learn from these records (a merged or whole run's) instead of simulating; "
                  "they must be this configuration's")
      ->excludes(out_records)
      ->excludes("--shard");
  CLI::Option* records = cmd->get_option("--records");
  CLI::Option* out_grid = cmd->add_option("--out-grid", o.out_grid,
                                          "the grid shard's scores (JSON; name it *.grid.json)");
  CLI::Option* grid_shard =
      cmd->add_option("--grid-shard", o.grid_shard,
                      "INDEX/COUNT: run only this shard of the learning stage's cross-validation "
                      "trainings on --records, into --out-grid (no report)")
          ->check(shard_text())
          ->needs(records)
          ->needs(out_grid)
          ->excludes(out);
  out_grid->needs(grid_shard);
  cmd->add_option("--grid-results", o.grid_results,
                  "combine these grid shards (files, or folders of *.grid.json) instead of "
                  "training the grid again; with --records")
      ->needs(records)
      ->excludes(grid_shard);
  o.physics.add_all(*cmd, physics_fields(), PhysicsParams{}, "Physics");
  cmd->callback([options, &exit_code] {
    run_guarded("experiment", exit_code, [&] { return run_experiment_command(*options); });
  });
}

}  // namespace graspd::commands
