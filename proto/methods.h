// methods.h — every method graspd serves, defined once (schema.h). The server dispatches and
// validates by these definitions, rpc.discover publishes them, graspctl and the tests read them.
// Parameters whose vocabulary a lower layer owns (descriptor.compute's DCH fields, from core's
// table) are added by the server (server/daemon/served_methods.h), since proto sees no other layer.
#pragma once

#include <string_view>
#include <vector>

#include "proto/schema.h"

namespace graspd::proto {

// In documentation order; the table is built once and never changes.
const std::vector<MethodSpec>& method_specs();

// nullptr for an unknown name.
const MethodSpec* find_method(std::string_view name);

}  // namespace graspd::proto
