// benchmark_report.h — what a closed-loop benchmark (benchmark.h) leaves behind: results.json,
// report.md, report.html (the tables, and the 3D view of each test pose with each planner's
// picks coloured by what happened when they were executed), candidates.csv (every candidate
// executed, with its outcome) and, when it trained them, models/4_<row>.model (the files
// `graspd benchmark --model` and grasp.plan's experiment models are).
//
// results.json: {graspd_version, configuration (the request), k, train_objects, test_objects,
// training_attempts, training_executed, poses: [{object, pose, candidates, candidate_successes,
// unfeasible}], planners: {NAME: TALLY + plan_time_s: {median, p95} + picks_per_pose},
// upper_bound: TALLY}, where TALLY is {success_at_1, success_at_1_ci, success_at_k,
// success_at_k_ci, n_poses, top_successes, n_picks, pick_successes, per_object: {OBJECT:
// TALLY without per_object}}; intervals are Wilson's 95%, picks_per_pose[i] the candidate
// indices (candidates.csv's `candidate`) a planner picked on poses[i], best first. Pure
// functions but the writer.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/common/confined_dir.h"
#include "server/experiment/benchmark.h"

namespace graspd {

nlohmann::json benchmark_json(const BenchmarkResult& result);

std::string benchmark_markdown(const BenchmarkResult& result);
std::string benchmark_html(const BenchmarkResult& result);

// object,pose,candidate,cloud_index,x_m,y_m,z_m,normal_x,normal_y,normal_z,roll_deg,outcome
std::string candidates_csv(const BenchmarkResult& result);

// Every file above into `dir`. Throws what ConfinedDir throws (a full disk, a planted link).
void write_benchmark_report(const BenchmarkResult& result, const ConfinedDir& dir);

}  // namespace graspd
