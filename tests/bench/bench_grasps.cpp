// bench_grasps.cpp — grasp-attempt throughput and label stability on the paper's data set.
//
//   bench_grasps [--cache-dir DIR] [--repeats N] [--passes P] [--scaled] [--set NAME=VALUE]...
//                [--against NAME=VALUE]... [--object NAME] [--no-throughput] [--no-stability]
//                [--seed N] [--breakdown]
//
// Plans the paper's sweeps (the can, the drill, the hammer; 4- and 5-angle sets; about 340
// attempts), then (1) times the attempts of each object with 1 and 2 threads, world set-up
// included (every attempt builds its own Bullet world), and prints attempts per second and
// the 2-thread speed-up (medians of --repeats timings of --passes passes each), and the rate
// of its full attempts alone (the executed ones, which run the whole script) on one thread;
// (2) reruns the whole data set with the time step halved and with the solver iterations doubled
// and prints the fraction of attempts whose outcome changes, the fraction that the other
// success model labels differently, and the fraction that changes when the whole scene moves
// by 1 µm (physically the same attempts: the floor of changes that rounding alone makes).
// --scaled plans the scaled data set instead (about 2400 attempts: a sampling error of about
// 0.5% on those fractions instead of 1.3%), --seed another seed's. --set overrides a
// physics parameter (the table's names) for planning and attempts alike. --against times one
// thread over all attempts with the planned physics and with those overrides, alternately
// (--repeats rounds, medians), and prints the cost ratio and the outcomes that change: a
// candidate default weighed on the same plans in the same run, with its most common outcome
// changes; --breakdown lists those for the stability reruns too. Not a test: it asserts nothing.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <map>
#include <variant>

#include "physics/sweeps/paper_sweeps.h"

namespace {
using Clock = std::chrono::steady_clock;
using namespace graspd;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// What a label comparison needs of a record.
struct Label {
  std::string object;
  GraspOutcome outcome;
  GraspReason reason;
  [[nodiscard]] std::string text() const {
    return std::string(to_string(outcome)) + "/" + to_string(reason);
  }
};

std::vector<Label> outcomes(const std::vector<SweepPlan>& plans, const PhysicsParams& physics,
                            int threads = 0) {
  std::vector<Label> out;
  for (SweepPlan plan : plans) {
    plan.physics = physics;
    for (const auto& r : run_sweep(plan, threads))
      out.push_back({r->object, r->outcome, r->reason});
  }
  return out;
}

// The share of attempts whose outcome differs; with `breakdown`, the most common changes
// (object, reason before → after), which show where the labels are marginal.
double changed_share(const std::vector<Label>& reference, const std::vector<Label>& labels,
                     bool breakdown) {
  std::map<std::string, int> changes;
  std::size_t n = 0;
  for (std::size_t i = 0; i < reference.size(); ++i) {
    if (reference[i].outcome == labels[i].outcome) continue;
    ++n;
    ++changes[reference[i].object + ": " + reference[i].text() + " -> " + labels[i].text()];
  }
  if (breakdown) {
    std::vector<std::pair<int, std::string>> sorted;
    for (const auto& [what, count] : changes) sorted.emplace_back(-count, what);
    std::sort(sorted.begin(), sorted.end());
    for (std::size_t i = 0; i < std::min<std::size_t>(sorted.size(), 8); ++i)
      std::printf("      %4d  %s\n", -sorted[i].first, sorted[i].second.c_str());
  }
  return 100.0 * static_cast<double>(n) / static_cast<double>(reference.size());
}

// NAME=VALUE onto `physics`; false (with a message) when NAME is not a parameter.
bool apply_override(const std::string& text, PhysicsParams& physics) {
  const std::size_t eq = text.find('=');
  const PhysicsField* field =
      eq == std::string::npos ? nullptr : find_physics_field(text.substr(0, eq));
  if (!field) {
    std::fprintf(stderr, "--set %s: not NAME=VALUE with a physics parameter's name\n",
                 text.c_str());
    return false;
  }
  const std::string value = text.substr(eq + 1);
  set_value(physics, *field, parse_stated(*field, value, "--set " + field->name));
  return true;
}

void print_label_mix(const std::vector<SweepPlan>& plans, const std::vector<Label>& labels) {
  std::map<std::string, std::array<int, 3>> counts;
  std::size_t k = 0;
  for (const SweepPlan& plan : plans)
    for (const GraspInput& attempt : plan.attempts)
      ++counts[attempt.object->name][static_cast<int>(labels[k++].outcome)];
  std::printf("%-10s %8s %8s %11s %9s %9s\n", "object", "success", "failed", "unfeasible",
              "executed", "succ/exec");
  for (const auto& [name, c] : counts) {
    const int executed = c[0] + c[1];
    std::printf("%-10s %8d %8d %11d %8.0f%% %8.0f%%\n", name.c_str(), c[0], c[1], c[2],
                100.0 * executed / (executed + c[2]), executed ? 100.0 * c[0] / executed : 0.0);
  }
  std::printf("\n");
}

// Attempts per second of `plan` on `threads` threads (median of `repeats` sweeps).
double attempt_rate(const SweepPlan& plan, int threads, int repeats) {
  std::vector<double> rates;
  for (int r = 0; r < repeats; ++r) {
    const auto start = Clock::now();
    run_sweep(plan, threads);
    rates.push_back(static_cast<double>(plan.attempts.size()) /
                    std::chrono::duration<double>(Clock::now() - start).count());
  }
  return median(rates);
}

// `passes` copies of the attempts in one sweep: long enough to time, and balanced across the
// threads as a real sweep is (no idle tail after every short pass).
SweepPlan repeated(SweepPlan plan, int passes) {
  const std::vector<GraspInput> once = plan.attempts;
  for (int pass = 1; pass < passes; ++pass)
    plan.attempts.insert(plan.attempts.end(), once.begin(), once.end());
  plan.attempt_pose.assign(plan.attempts.size(), 0);
  return plan;
}

// Each object's attempts with 1 and 2 threads, world set-up included; then its full attempts
// alone (those `labels` says were executed, to the end of the script) on 1 thread.
void time_attempts(const std::vector<SweepPlan>& plans, const std::vector<Label>& labels,
                   int repeats, int passes, const std::string& only) {
  std::map<std::string, SweepPlan> by_object, executed;
  std::size_t k = 0;
  for (const SweepPlan& plan : plans)
    for (const GraspInput& attempt : plan.attempts) {
      const std::string& name = attempt.object->name;
      if (!only.empty() && name != only) {
        ++k;
        continue;
      }
      by_object[name].physics = executed[name].physics = plan.physics;
      by_object[name].attempts.push_back(attempt);
      if (labels[k++].outcome != GraspOutcome::unfeasible)
        executed[name].attempts.push_back(attempt);
    }
  std::printf("%-10s %9s %13s %13s %9s %10s %17s\n", "object", "attempts", "1 thread /s",
              "2 threads /s", "speed-up", "executed", "executed 1 th. /s");
  for (const auto& [name, plan] : by_object) {
    const SweepPlan all = repeated(plan, passes);
    const double one = attempt_rate(all, 1, repeats), two = attempt_rate(all, 2, repeats);
    const SweepPlan& full = executed.at(name);
    const double full_rate =
        full.attempts.empty() ? 0.0 : attempt_rate(repeated(full, passes), 1, repeats);
    std::printf("%-10s %9zu %13.1f %13.1f %8.2fx %10zu %17.1f\n", name.c_str(),
                plan.attempts.size(), one, two, two / one, full.attempts.size(), full_rate);
    std::fflush(stdout);
  }
}

// The same attempts with the whole scene (object and grasp point) moved by `shift_m` along
// world X: physically the same attempts, only the rounding differs (the support is a slab
// 2 m wide, far larger than the shift, and gravity is along Z).
std::vector<SweepPlan> shifted(std::vector<SweepPlan> plans, float shift_m) {
  for (SweepPlan& plan : plans)
    for (GraspInput& attempt : plan.attempts) {
      attempt.object_pose.translation.x() += shift_m;
      attempt.point.x() += shift_m;
    }
  return plans;
}

// Outcome changes when the time step is halved, the solver iterations doubled, with the other
// success model, and (the floor the others are to be read against) when the scene moves by a
// micrometre, on the same plans.
void print_stability(const std::vector<SweepPlan>& plans, const std::vector<Label>& reference,
                     bool breakdown) {
  const PhysicsParams base = plans[0].physics;
  auto changed = [&](const PhysicsParams& other) {
    return changed_share(reference, outcomes(plans, other), breakdown);
  };
  // The residual threshold is a sum of squared impulses, which shrink with the step: a quarter
  // of it ends a halved step's iterations at the same relative convergence. The doubled
  // iterations all run (no threshold): the check is against a solve taken further.
  PhysicsParams half_step = base;
  half_step.time_step_s /= 2;
  half_step.solver_residual_threshold /= 4;
  PhysicsParams double_iterations = base;
  double_iterations.solver_iterations *= 2;
  double_iterations.solver_residual_threshold = 0;
  PhysicsParams other_model = base;
  other_model.success_model =
      base.success_model == SuccessModel::hold ? SuccessModel::grasp_fix : SuccessModel::hold;
  std::printf("\nlabel stability on %zu attempts (outcome changes)\n", reference.size());
  std::printf("  time step %.5f -> %.5f s (residual threshold %g -> %g):\n", base.time_step_s,
              half_step.time_step_s, base.solver_residual_threshold,
              half_step.solver_residual_threshold);
  std::printf("    %.1f%%\n", changed(half_step));
  std::printf("  solver iterations %d -> %d (residual threshold %g -> 0):\n",
              base.solver_iterations, double_iterations.solver_iterations,
              base.solver_residual_threshold);
  std::printf("    %.1f%%\n", changed(double_iterations));
  std::printf("  success model %s -> %s:\n", to_string(base.success_model),
              to_string(other_model.success_model));
  std::printf("    %.1f%%\n", changed(other_model));
  std::printf("  scene moved 1 um along x (rounding alone):\n");
  std::printf("    %.1f%%\n",
              changed_share(reference, outcomes(shifted(plans, 1e-6f), base), breakdown));
}

// The planned physics against `candidate` on one thread, alternating, on the same plans.
void compare(const std::vector<SweepPlan>& plans, const PhysicsParams& candidate, int repeats) {
  std::vector<double> base_s, candidate_s;
  std::vector<Label> base_labels, candidate_labels;
  auto timed = [&](const PhysicsParams& physics, std::vector<double>& seconds) {
    const auto start = Clock::now();
    auto labels = outcomes(plans, physics, 1);
    seconds.push_back(std::chrono::duration<double>(Clock::now() - start).count());
    return labels;
  };
  for (int r = 0; r < repeats; ++r) {
    base_labels = timed(plans[0].physics, base_s);
    candidate_labels = timed(candidate, candidate_s);
  }
  const double n = static_cast<double>(base_labels.size());
  std::printf("against the overrides (%zu attempts, 1 thread, median of %d):\n", base_labels.size(),
              repeats);
  std::printf("  planned physics %8.1f attempts/s\n", n / median(base_s));
  std::printf("  overrides       %8.1f attempts/s  (%.2fx)\n", n / median(candidate_s),
              median(base_s) / median(candidate_s));
  std::printf("  outcomes changed:\n");
  std::printf("    %.1f%%\n\n", changed_share(base_labels, candidate_labels, true));
  print_label_mix(plans, candidate_labels);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"grasp attempts per second and label stability"};
  std::string cache = "/tmp/graspd_hull_cache";
  int repeats = 3;
  int passes = 8;
  std::vector<std::string> overrides, against;
  bool no_throughput = false;
  bool no_stability = false;
  bool scaled = false;
  bool breakdown = false;
  std::string only;
  std::uint64_t seed = 1;
  app.add_option("--cache-dir", cache, "convex decomposition cache");
  app.add_option("--repeats", repeats, "timings per figure (median reported)");
  app.add_option("--passes", passes,
                 "passes over an object's attempts per timing (short timings are mostly noise)");
  app.add_option("--set", overrides, "NAME=VALUE: a physics parameter for this run (repeatable)");
  app.add_option("--against", against,
                 "NAME=VALUE: compare the planned physics with these overrides (repeatable)");
  app.add_option("--object", only, "time only this object's attempts (can, drill, hammer)");
  app.add_option("--seed", seed, "the sweeps' seed (poses' noise, label sampling)");
  app.add_flag("--scaled", scaled, "the scaled data set instead of the paper's");
  app.add_flag("--no-throughput", no_throughput, "skip the timings");
  app.add_flag("--no-stability", no_stability, "skip the label-stability reruns");
  app.add_flag("--breakdown", breakdown,
               "list the most common outcome changes (object, reason before -> after)");
  CLI11_PARSE(app, argc, argv);

  std::vector<SweepPlan> plans;
  for (PaperSweep& sweep : paper_sweeps(PaperSweepOptions{
           ObjectSet::schulz2017, scaled, GRASPD_DATA_DIR "/objects", cache, {}, {}, {}})) {
    sweep.config.seed = seed;
    for (const std::string& text : overrides)
      if (!apply_override(text, sweep.config.physics)) return 2;
    // The angle sets share poses and grasp points (with_angles).
    plans.push_back(plans.empty() ? plan_sweep(sweep.config)
                                  : with_angles(plans.front(), sweep.config.angles_deg));
  }
  const std::vector<Label> labels = outcomes(plans, plans[0].physics);
  print_label_mix(plans, labels);
  if (!against.empty()) {
    PhysicsParams candidate = plans[0].physics;
    for (const std::string& text : against)
      if (!apply_override(text, candidate)) return 2;
    compare(plans, candidate, std::max(1, repeats));
  }
  if (!no_throughput) time_attempts(plans, labels, std::max(1, repeats), std::max(1, passes), only);
  if (!no_stability) print_stability(plans, labels, breakdown);
  return 0;
}
