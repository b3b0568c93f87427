// method_groups.h — private to proto: the method table in groups, one file each beside the
// server's handler file of the same group (server/daemon/handlers_<group>.cpp), and what the
// groups share to write their entries (result schemas, error codes, common parameters).
#pragma once

#include <initializer_list>
#include <nlohmann/json.hpp>
#include <utility>
#include <vector>

#include "proto/jsonrpc.h"
#include "proto/param_specs.h"
#include "proto/schema.h"

namespace graspd::proto::method_groups {

// Each appends its group's methods to `m`, in documentation order.
void server_methods(std::vector<MethodSpec>& m);      // methods_server.cpp
void object_methods(std::vector<MethodSpec>& m);      // methods_objects.cpp
void descriptor_methods(std::vector<MethodSpec>& m);  // methods_descriptors.cpp
void job_methods(std::vector<MethodSpec>& m);         // methods_jobs.cpp
void model_methods(std::vector<MethodSpec>& m);       // methods_models.cpp

inline constexpr int kNotFound = static_cast<int>(ErrorCode::not_found);
inline constexpr int kLimit = static_cast<int>(ErrorCode::limit_exceeded);
inline constexpr int kConflict = static_cast<int>(ErrorCode::conflict);
inline constexpr int kPath = static_cast<int>(ErrorCode::path_forbidden);
inline constexpr int kStopping = static_cast<int>(ErrorCode::shutting_down);

// A result's schema from (name, type) pairs. A name ending in '?' is optional (sent only in some
// cases); every other member is required. A type "integer|null" allows either.
nlohmann::json object_schema(std::initializer_list<std::pair<const char*, const char*>> fields);
// A job request's own parameters, then those of submitting it (client_key, subscribe).
std::vector<ParamSpec> with_submit_params(std::vector<ParamSpec> params);
ParamSpec job_id();
ParamSpec object_id(const char* what);
// A job's status; job.cancel adds whether the cancellation was new.
nlohmann::json job_status_schema(bool with_cancel_requested = false);
// A stored object: meshes (model, mesh, primitive) have the first optional group, clouds the
// second.
nlohmann::json object_summary_schema();

}  // namespace graspd::proto::method_groups
