// bench_grasps.cpp — grasp-attempt throughput and label stability on the paper's data set.
//
//   bench_grasps [--cache-dir DIR] [--repeats N] [--passes P]
//
// Plans the paper's sweeps (the can, the drill, the hammer; 4- and 5-angle sets; 231
// attempts), then (1) times the attempts of each object with 1 and 2 threads, world set-up
// included (every attempt builds its own Bullet world), and prints attempts per second and
// the 2-thread speed-up (medians of --repeats timings of --passes passes each); (2) reruns the
// whole data set with the time step halved and with the solver iterations doubled and prints the
// fraction of attempts whose outcome changes, and the fraction that the grasp-fix success model
// labels differently. Not a test: it asserts nothing.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>

#include "sweeps/paper_sweeps.h"

namespace {
using Clock = std::chrono::steady_clock;
using namespace graspd;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

std::vector<GraspOutcome> outcomes(const std::vector<SweepPlan>& plans,
                                   const PhysicsParams& physics) {
  std::vector<GraspOutcome> out;
  for (SweepPlan plan : plans) {
    plan.physics = physics;
    for (const auto& r : run_sweep(plan, 0)) out.push_back(r->outcome);
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"grasp attempts per second and label stability"};
  std::string cache = "/tmp/graspd_hull_cache";
  int repeats = 3;
  int passes = 8;
  app.add_option("--cache-dir", cache, "convex decomposition cache");
  app.add_option("--repeats", repeats, "timings per figure (median reported)");
  app.add_option("--passes", passes,
                 "passes over an object's attempts per timing (short timings are mostly noise)");
  CLI11_PARSE(app, argc, argv);

  std::vector<SweepPlan> plans;
  for (const PaperSweep& sweep :
       paper_sweeps({ObjectSet::schulz2017, false, GRASPD_DATA_DIR "/objects", cache}))
    plans.push_back(plan_sweep(sweep.config));
  std::map<std::string, SweepPlan> by_object;
  for (const SweepPlan& plan : plans)
    for (std::size_t i = 0; i < plan.attempts.size(); ++i) {
      SweepPlan& p = by_object[plan.attempts[i].object->name];
      p.physics = plan.physics;
      p.attempts.push_back(plan.attempts[i]);
      p.attempt_pose.push_back(0);
    }
  std::printf("%-10s %9s %13s %13s %9s  %s\n", "object", "attempts", "1 thread /s", "2 threads /s",
              "speed-up", "pieces");
  for (auto& [name, plan] : by_object) {
    // One sweep of `passes` copies of the object's attempts: long enough to time, and balanced
    // across the threads as a real sweep is (no idle tail after every short pass).
    const std::size_t single = plan.attempts.size();
    const std::vector<GraspInput> once = plan.attempts;
    for (int pass = 1; pass < passes; ++pass)
      plan.attempts.insert(plan.attempts.end(), once.begin(), once.end());
    plan.attempt_pose.assign(plan.attempts.size(), 0);
    double rate[2];
    for (int t = 1; t <= 2; ++t) {
      std::vector<double> rates;
      for (int r = 0; r < repeats; ++r) {
        const auto start = Clock::now();
        for (int pass = 0; pass < passes; ++pass) run_sweep(plan, t);
        rates.push_back(
            static_cast<double>(plan.attempts.size() * static_cast<std::size_t>(passes)) /
            std::chrono::duration<double>(Clock::now() - start).count());
      }
      rate[t - 1] = median(rates);
    }
    std::printf("%-10s %9zu %13.1f %13.1f %8.2fx  %zu\n", name.c_str(), single, rate[0], rate[1],
                rate[1] / rate[0], plan.attempts[0].object->shape.hulls.size());
    std::fflush(stdout);
  }

  const PhysicsParams base = plans[0].physics;
  const auto reference = outcomes(plans, base);
  PhysicsParams half_step = base;
  half_step.time_step_s /= 2;
  PhysicsParams double_iterations = base;
  double_iterations.solver_iterations *= 2;
  auto changed = [&](const std::vector<GraspOutcome>& other) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < reference.size(); ++i) n += reference[i] != other[i];
    return static_cast<double>(n) / static_cast<double>(reference.size());
  };
  std::printf("\nlabel stability on the paper's %zu attempts (outcome changes)\n",
              reference.size());
  std::printf("  time step %.5f -> %.5f s: %.1f%%\n", base.time_step_s, half_step.time_step_s,
              100.0 * changed(outcomes(plans, half_step)));
  std::printf("  solver iterations %d -> %d: %.1f%%\n", base.solver_iterations,
              double_iterations.solver_iterations,
              100.0 * changed(outcomes(plans, double_iterations)));
  PhysicsParams grasp_fix = base;
  grasp_fix.success_model = SuccessModel::grasp_fix;
  std::printf("  success model hold -> grasp_fix: %.1f%%\n",
              100.0 * changed(outcomes(plans, grasp_fix)));
  return 0;
}
