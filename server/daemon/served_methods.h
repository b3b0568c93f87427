// served_methods.h — the method table graspd serves: proto's (proto/methods.h), completed with
// the parameters whose vocabulary a lower layer owns. descriptor.compute gets one parameter per
// row of core's DCH table (core/features/dch_fields.h), so its names, units, ranges and choices
// are those the handler parses with and the records write.
//
// The dispatcher validates requests by this table and rpc.discover publishes it. Built once on
// first use; constant and thread-safe after that.
#pragma once

#include <nlohmann/json.hpp>
#include <string_view>
#include <vector>

#include "core/common/param_table.h"
#include "proto/schema.h"

namespace graspd::server {

const std::vector<proto::MethodSpec>& served_methods();
// nullptr for an unknown name.
const proto::MethodSpec* find_served_method(std::string_view name);

// A table field as a request parameter: its type, range (of each element for a vector),
// choices, and a description with its unit; `default_value` is documented as the default.
proto::ParamSpec param_spec(const ParamInfo& info, nlohmann::json default_value);

}  // namespace graspd::server
