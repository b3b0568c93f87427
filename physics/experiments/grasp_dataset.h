// grasp_dataset.h — the data stage of an experiment: the sweeps of every angle set run to the
// end, kept as plans and records for learning (grasp_experiment.h).
//
// All angle sets share one plan's poses and grasp points (with_angles): planning does not
// depend on the roll set, so the first set is planned and the others reuse it, exactly as
// planning them again would. Deterministic for the same sweeps and seed, whatever the thread
// count (run_sweep is).
#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "experiments/grasp_experiment.h"
#include "sweeps/paper_sweeps.h"

namespace graspd {

struct GraspDataCallbacks {
  std::function<void(const std::string& angle_set, const SweepPlan&)> planned;
  std::function<void(const std::string& angle_set, std::size_t done, std::size_t total)> progress;
  const std::atomic<bool>* cancel = nullptr;  // checked between attempts
};

// Throws std::invalid_argument on no sweeps, and std::runtime_error("cancelled") when cancel
// was set before every attempt ran.
std::vector<AngleSetData> collect_grasp_data(const std::vector<PaperSweep>& sweeps, int threads = 0,
                                             const GraspDataCallbacks& callbacks = {});

}  // namespace graspd
