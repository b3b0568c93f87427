// grasp_dataset.cpp — plan once, run every angle set.
#include "experiments/grasp_dataset.h"

#include <stdexcept>

namespace graspd {

std::vector<AngleSetData> collect_grasp_data(const std::vector<PaperSweep>& sweeps, int threads,
                                             const GraspDataCallbacks& callbacks) {
  if (sweeps.empty()) throw std::invalid_argument("grasp data: no sweeps");
  std::vector<AngleSetData> data;
  for (const PaperSweep& sweep : sweeps) {
    AngleSetData set;
    set.name = sweep.angle_set_name;
    set.plan = data.empty() ? plan_sweep(sweep.config, threads)
                            : with_angles(data.front().plan, sweep.config.angles_deg);
    if (callbacks.planned) callbacks.planned(set.name, set.plan);
    SweepCallbacks run;
    run.cancel = callbacks.cancel;
    if (callbacks.progress)
      run.progress = [&](std::size_t done, std::size_t total) {
        callbacks.progress(set.name, done, total);
      };
    for (auto& record : run_sweep(set.plan, threads, run)) {
      if (!record) throw std::runtime_error("cancelled");
      set.records.push_back(std::move(*record));
    }
    data.push_back(std::move(set));
  }
  return data;
}

}  // namespace graspd
