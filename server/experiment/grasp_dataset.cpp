// grasp_dataset.cpp — plan once, run every angle set.
#include "server/experiment/grasp_dataset.h"

#include <stdexcept>

namespace graspd {

std::vector<AngleSetData> plan_grasp_data(const std::vector<PaperSweep>& sweeps, int threads,
                                          const GraspDataCallbacks& callbacks) {
  if (sweeps.empty()) throw std::invalid_argument("grasp data: no sweeps");
  std::vector<AngleSetData> data;
  for (const PaperSweep& sweep : sweeps) {
    AngleSetData set;
    set.angles = sweep.angle_set;
    set.plan = data.empty() ? plan_sweep(sweep.config, threads)
                            : with_angles(data.front().plan, sweep.config.angles_deg);
    if (callbacks.planned) callbacks.planned(to_string(set.angles), set.plan);
    data.push_back(std::move(set));
  }
  return data;
}

void run_grasp_data(std::vector<AngleSetData>& data, int threads,
                    const GraspDataCallbacks& callbacks) {
  std::size_t first = 0;  // the set's first attempt in the numbering over all sets
  for (std::size_t s = 0; s < data.size(); ++s) {
    AngleSetData& set = data[s];
    SweepCallbacks run;
    run.cancel = callbacks.cancel;
    if (callbacks.progress)
      run.progress = [&](std::size_t done, std::size_t total) {
        callbacks.progress(to_string(set.angles), done, total);
      };
    if (callbacks.selected)
      run.selected = [&](std::size_t i) { return callbacks.selected(first + i); };
    if (callbacks.on_record)
      run.on_record = [&](std::size_t i, const GraspRecord& r) {
        callbacks.on_record(s, i, first + i, r);
      };
    set.records.clear();
    const auto records = run_sweep(set.plan, threads, run);
    for (std::size_t i = 0; i < records.size(); ++i) {
      const bool wanted = !callbacks.selected || callbacks.selected(first + i);
      if (wanted && !records[i]) throw std::runtime_error("cancelled");
    }
    if (!callbacks.selected)
      for (const auto& record : records) set.records.push_back(*record);
    first += set.plan.attempts.size();
  }
}

std::vector<AngleSetData> collect_grasp_data(const std::vector<PaperSweep>& sweeps, int threads,
                                             const GraspDataCallbacks& callbacks) {
  std::vector<AngleSetData> data = plan_grasp_data(sweeps, threads, callbacks);
  run_grasp_data(data, threads, callbacks);
  return data;
}

}  // namespace graspd
