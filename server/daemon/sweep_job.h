// sweep_job.h — the "sweep" job kind: sweep.start's parameters turned into sweep plans (physics/
// sweeps) whose attempts are the job's tasks, one grasp attempt each.
//
// Parameters: either `paper: true` (the paper's 231-attempt data set on the stock objects) or
// `objects: [{object, poses, points_per_pose}]` naming mesh objects held by the server, with
// `angles_deg`, `seed`, `noise` and `physics` overrides. Planning (settling, sensing, grasp
// point sampling) is deterministic, so a resumed job plans the same attempts again.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "daemon/config.h"
#include "daemon/job_manager.h"
#include "daemon/object_registry.h"

namespace graspd::server {

// Throws RpcError(invalid_params / not_found) for parameters that cannot run, and
// RpcError(limit_exceeded) when the sweep would plan more poses or attempts than `limits`
// allow (counted before anything is planned). Planning spreads the poses over `pool`'s workers
// (the plan is the same for any number) and stops early once JobWork::stop_requested is set.
std::unique_ptr<JobWork> make_sweep_job(const nlohmann::json& params, const ObjectRegistry& objects,
                                        TaskPool& pool, const Limits& limits);

}  // namespace graspd::server
