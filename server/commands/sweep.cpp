// sweep.cpp — `graspd sweep`: grasp sweeps from the command line, one JSON record per attempt
// (JSONL) and a summary shaped like the paper's Tables 1 and 2. `--paper` runs the paper's
// data set: the can in 2 poses, the drill in 3, the hammer in 2, each with the 4- and the
// 5-angle set (231 attempts, the paper's counts per object and angle set).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <Eigen/Geometry>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands/commands.h"
#include "commands/progress_bar.h"
#include "common/grasp_record_json.h"
#include "sweeps/sweep.h"

namespace graspd::commands {
namespace {

struct SweepOptions {
  std::vector<std::string> objects;
  std::string objects_dir = GRASPD_DATA_DIR "/objects";
  std::string cache_dir;
  std::vector<std::string> poses;  // "ROLL,PITCH,YAW" per start pose
  int points = 5;
  std::string angles = "4";
  std::uint64_t seed = 1;
  int threads = 0;
  bool paper = false;
  bool noise = false;
  std::string out;
};

Eigen::Matrix3f rpy(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix()
      .cast<float>();
}

// Comma-separated finite numbers; `what` names the option in error messages.
std::vector<double> parse_numbers(const std::string& text, const std::string& what) {
  std::vector<double> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size() || !std::isfinite(v))
      throw std::invalid_argument(what + ": '" + item + "' is not a number");
    out.push_back(v);
  }
  return out;
}

std::vector<double> parse_angles(const std::string& text) {
  if (text == "4" || text == "5") return angle_set(std::stoi(text));
  std::vector<double> out = parse_numbers(text, "--angles");
  if (out.empty()) throw std::invalid_argument("--angles needs 4, 5 or a list of degrees");
  return out;
}

int run_sweep_command(const SweepOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<PaperSweep> jobs;
  if (o.paper) {
    jobs = paper_sweeps(o.objects_dir, o.cache_dir);
  } else {
    if (o.objects.empty())
      throw std::invalid_argument("give --object NAME (repeatable) or --paper");
    PaperSweep job{o.angles, {}};
    job.config.angles_deg = parse_angles(o.angles);
    std::vector<Eigen::Matrix3f> poses;
    for (const std::string& text : o.poses) {
      const std::vector<double> v = parse_numbers(text, "--pose");
      if (v.size() != 3)
        throw std::invalid_argument("--pose needs ROLL,PITCH,YAW in radians, got '" + text + "'");
      poses.push_back(rpy(v[0], v[1], v[2]));
    }
    if (poses.empty()) poses.push_back(Eigen::Matrix3f::Identity());
    for (const std::string& name : o.objects)
      job.config.objects.push_back(sweep_object(name, o.objects_dir, o.cache_dir, poses,
                                                std::vector<int>(poses.size(), o.points)));
    jobs.push_back(std::move(job));
  }

  std::ofstream file;
  if (!o.out.empty()) {
    file.open(o.out, std::ios::trunc);
    if (!file) throw std::runtime_error("cannot open '" + o.out + "' for writing");
  }
  // Table 2: per object and angle set, success / failed / unfeasible.
  std::map<std::pair<std::string, std::string>, std::array<int, 3>> table;
  std::size_t attempts = 0;
  for (PaperSweep& job : jobs) {
    job.config.seed = o.seed;
    job.config.camera.noise.enabled = o.noise;
    job.config.camera.noise.seed = o.seed;
    const SweepPlan plan = plan_sweep(job.config, o.threads);
    std::cerr << "angle set " << job.angle_set_name << ": " << plan.attempts.size()
              << " attempts on " << plan.poses.size() << " poses";
    for (const PlannedPose& pose : plan.poses)
      std::fprintf(stderr, "\n  %s pose %d: %zu points seen, coverage max %.3f m, p95 %.3f m",
                   pose.object.c_str(), pose.pose_index, pose.cloud_points, pose.coverage.max_m,
                   pose.coverage.p95_m);
    std::cerr << '\n';
    std::unique_ptr<ProgressBar> bar;
    SweepCallbacks callbacks;
    if (isatty(STDERR_FILENO)) {
      bar = std::make_unique<ProgressBar>("attempts", std::cerr);
      callbacks.progress = [&](std::size_t done, std::size_t total) { bar->update(done, total); };
    }
    callbacks.on_record = [&](std::size_t i, const GraspRecord& r) {
      if (file.is_open())
        file << to_json(r, plan.poses[plan.attempt_pose[i]].pose_index, job.angle_set_name).dump()
             << '\n';
    };
    const auto records = run_sweep(plan, o.threads, callbacks);
    if (bar) bar->finish();
    for (const auto& r : records) {
      if (!r) continue;
      ++table[{r->object, job.angle_set_name}][static_cast<int>(r->outcome)];
      ++attempts;
    }
  }
  if (file.is_open()) {
    file.close();
    if (!file) throw std::runtime_error("writing '" + o.out + "' failed");
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("%-10s %7s %8s %7s %11s %6s\n", "object", "angles", "success", "failed", "unfeasible",
              "total");
  std::array<int, 3> sum{0, 0, 0};
  for (const auto& [key, counts] : table) {
    std::printf("%-10s %7s %8d %7d %11d %6d\n", key.first.c_str(), key.second.c_str(), counts[0],
                counts[1], counts[2], counts[0] + counts[1] + counts[2]);
    for (int k = 0; k < 3; ++k)
      sum[static_cast<std::size_t>(k)] += counts[static_cast<std::size_t>(k)];
  }
  std::printf("%-10s %7s %8d %7d %11d %6d\n", "total", "-", sum[0], sum[1], sum[2],
              sum[0] + sum[1] + sum[2]);
  std::cerr << attempts << " attempts in " << seconds << " s"
            << (o.out.empty() ? "" : "; wrote " + o.out) << '\n';
  return 0;
}

}  // namespace

void add_sweep_command(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<SweepOptions>();
  SweepOptions& o = *options;
  CLI::App* cmd =
      app.add_subcommand("sweep", "run grasp attempts: objects × poses × points × rolls");
  cmd->add_option("--object", o.objects,
                  "drill, hammer, can, a model folder or a mesh (repeatable)");
  cmd->add_option("--pose", o.poses, "start orientation ROLL,PITCH,YAW in radians (repeatable)");
  cmd->add_option("--points", o.points, "grasp points per pose")->check(CLI::Range(1, 1000));
  cmd->add_option("--angles", o.angles, "4, 5 (the paper's sets) or a list of degrees");
  cmd->add_option("--seed", o.seed, "seed for grasp-point sampling and sensor noise");
  cmd->add_option("--threads", o.threads, "worker threads (0 = all cores)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--paper", o.paper, "the paper's data set (Tables 1 and 2)");
  cmd->add_flag("--noise", o.noise, "sense with the Kinect-like noise model");
  cmd->add_option("--objects-dir", o.objects_dir, "where the stock models live");
  cmd->add_option("--cache-dir", o.cache_dir, "cache for convex decompositions (default: none)");
  cmd->add_option("--out", o.out, "records as JSON lines");
  cmd->callback([options, &exit_code] {
    run_guarded("sweep", exit_code, [&] { return run_sweep_command(*options); });
  });
}

}  // namespace graspd::commands
