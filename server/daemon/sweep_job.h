// sweep_job.h — the "sweep" job kind: a sweep request (proto/requests.h) turned into sweep plans
// (physics/sweeps) whose attempts are the job's tasks, one grasp attempt each.
//
// The request: either `paper: true` (the paper's data set on the stock objects, both angle
// sets) or `objects: [{object, poses, points_per_pose}]` naming mesh objects held by the
// server, with `angles_deg`, `seed`, `noise` and `physics` overrides. Planning (settling,
// sensing, grasp point sampling) is deterministic, so a resumed job plans the same attempts
// again.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "physics/sweeps/paper_sweeps.h"
#include "proto/requests.h"
#include "server/daemon/config.h"
#include "server/daemon/job_manager.h"
#include "server/daemon/object_registry.h"

namespace graspd::server {

// A sweep job's work. After plan(), `parts` and `plans` hold the configuration and plan of each
// part (the paper's configuration: angle set "4", then "5"); task i is the attempts of part 0
// in plan order, then those of part 1, and so on.
class SweepWork : public JobWork {
 public:
  std::size_t plan() override;
  nlohmann::json run(std::size_t task) override;
  [[nodiscard]] std::vector<std::string> objects() const override;
  // The record is the planned attempt's (records_file.h, planned_record_from_json).
  void check_stored(std::size_t task, const nlohmann::json& record) const override;

  proto::SweepRequest request;
  TaskPool* pool = nullptr;
  std::vector<PaperSweep> parts;
  // The paper's data set: its stock objects are loaded (and decomposed) by plan(), on a
  // worker, not by sweep.start on the network thread (seconds on a cold cache).
  std::optional<PaperSweepOptions> paper;
  std::vector<std::shared_ptr<const StoredObject>> held;  // keeps meshes and bodies alive
  std::vector<SweepPlan> plans;
  std::vector<nlohmann::json> plan_physics;  // each plan's physics as records state it
  std::vector<std::pair<std::size_t, std::size_t>> index;  // task → (part, attempt)
};

// Throws ServiceError: invalid_params or not_found for a request that cannot run, and
// limit_exceeded when the sweep would plan more poses or attempts than `limits`
// allow (counted before anything is planned). Planning spreads the poses over `pool`'s workers
// (the plan is the same for any number) and stops early once JobWork::stop_requested is set.
std::unique_ptr<SweepWork> make_sweep_job(const proto::SweepRequest& request,
                                          const ObjectRegistry& objects, TaskPool& pool,
                                          const Limits& limits);
// The same from sweep.start's params (as stored for the job): request_from_json, its refusals
// as ServiceError(invalid_params).
std::unique_ptr<SweepWork> make_sweep_job(const nlohmann::json& params,
                                          const ObjectRegistry& objects, TaskPool& pool,
                                          const Limits& limits);

}  // namespace graspd::server
