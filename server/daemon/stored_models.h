// stored_models.h — a model a succeeded experiment job trained, as the closed-loop benchmark
// takes it (benchmark.start's `model`): read from its job's report folder and checked against
// the SHA-256 the job recorded, as grasp.plan reads it (handlers_models.cpp).
#pragma once

#include <string>

#include "server/daemon/services.h"
#include "server/experiment/benchmark.h"

namespace graspd::server {

// `id` as model.list gives it (job-3/4_dch), with its row and the job's training objects.
// Throws RpcError(not_found) for an unknown id, ServiceError for a file that is gone (not_found),
// replaced (conflict) or a planted link (path_forbidden). Reads the store: call it without the
// job manager's lock (from a handler or a job's task).
GivenModel stored_model(Services& services, const std::string& id);

}  // namespace graspd::server
