// grasp_dataset.h — the data stage of an experiment: the sweeps of every angle set planned and
// run, kept as plans and records for learning (grasp_experiment.h).
//
// All angle sets share one plan's poses and grasp points (with_angles): planning does not
// depend on the roll set, so the first set is planned and the others reuse it, exactly as
// planning them again would. Attempts are numbered over all sets in order (the first set's,
// then the next set's), as `graspd sweep --paper` numbers them. Deterministic for the same
// sweeps and seed, whatever the thread count (run_sweep is).
#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "physics/sweeps/paper_sweeps.h"
#include "server/experiment/grasp_experiment.h"

namespace graspd {

struct GraspDataCallbacks {
  std::function<void(const std::string& angle_set, const SweepPlan&)> planned;
  std::function<void(const std::string& angle_set, std::size_t done, std::size_t total)> progress;
  const std::atomic<bool>* cancel = nullptr;  // checked between attempts
  // Runs only the attempts this accepts (by their number over all sets); null runs every one.
  std::function<bool(std::size_t attempt)> selected;
  // Each record as it finishes (serialised): its set, its index in the set's plan and its
  // number over all sets.
  std::function<void(std::size_t set, std::size_t index, std::size_t attempt, const GraspRecord&)>
      on_record;
};

// Every angle set planned, in the order of `sweeps`; records empty. Throws
// std::invalid_argument on no sweeps.
std::vector<AngleSetData> plan_grasp_data(const std::vector<PaperSweep>& sweeps, int threads = 0,
                                          const GraspDataCallbacks& callbacks = {});

// Runs the planned attempts. Every set's records are filled when every attempt ran; with
// `selected` they are left empty (the records went to on_record). Throws
// std::runtime_error("cancelled") when cancel was set before every selected attempt ran.
void run_grasp_data(std::vector<AngleSetData>& data, int threads = 0,
                    const GraspDataCallbacks& callbacks = {});

// plan_grasp_data, then run_grasp_data.
std::vector<AngleSetData> collect_grasp_data(const std::vector<PaperSweep>& sweeps, int threads = 0,
                                             const GraspDataCallbacks& callbacks = {});

}  // namespace graspd
