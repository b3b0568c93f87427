// methods_server.cpp — the method table's entries for server.info, server.health, rpc.discover and
// session.auth.
#include <string>

#include "proto/method_groups.h"

namespace graspd::proto::method_groups {

using nlohmann::json;
using T = ParamType;

void server_methods(std::vector<MethodSpec>& m) {
  m.push_back({"server.info",
               "version, protocol version, cores, limits and uptime",
               {},
               object_schema({{"name", "string"},
                              {"version", "string"},
                              {"protocol_version", "string"},
                              {"pid", "integer"},
                              {"cores", "integer"},
                              {"workers", "integer"},
                              {"uptime_s", "number"},
                              {"auth_required", "boolean"},
                              {"endpoints", "object"},
                              {"limits", "object"}}),
               {},
               false});
  m.push_back({"server.health",
               "liveness and load: connections, objects, queued and running jobs",
               {},
               object_schema({{"status", "string"},
                              {"connections", "integer"},
                              {"objects", "integer"},
                              {"jobs", "object"},
                              {"pending_requests", "integer"},
                              {"storage", "string"}}),
               {},
               false});
  m.push_back({"rpc.discover",
               "this API as an OpenRPC document",
               {},
               object_schema({{"openrpc", "string"},
                              {"info", "object"},
                              {"methods", "array"},
                              {"components", "object"}}),
               {},
               false});
  m.push_back({"session.auth",
               "authenticate this connection with the server's access token",
               {param("token", T::string, "the token the server was started with", true)},
               object_schema({{"authenticated", "boolean"}}),
               {static_cast<int>(ErrorCode::unauthorized)},
               false});
}

}  // namespace graspd::proto::method_groups
