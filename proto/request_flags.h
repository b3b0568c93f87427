// request_flags.h — a request table's fields (request_table.h) as command-line flags: one per
// field, named for it (`object_set` → `--object-set`), with its help, its default and its
// range or choices from the table, checked when the command line is parsed. A boolean is a
// switch (`--noise`), a list takes commas or repeats (`--rows dch,spin`). Fields whose JSON is
// an object (smoothing, physics) have no flag here: a command adds its own for them.
//
// Both `graspd experiment` (in-process) and `graspctl experiment` (a client) build their flags
// from experiment_request_table(), so they take exactly what experiment.start takes. Not
// thread-safe: one per command line.
#pragma once

#include <algorithm>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "proto/jsonrpc.h"
#include "proto/request_table.h"
#include "proto/schema.h"

namespace CLI {
class App;
}  // namespace CLI

namespace graspd::proto {

class RequestFlags {
 public:
  // A flag for each field of `table` with a flag form; with `server_fields`, those only a
  // server uses too (FieldUse::server_only). Flags go into `group` ("" for the command's own).
  // Fields named in `except` get none (the command gives them flags of its own form).
  template <class Request>
  void add(CLI::App& command, const RequestTable<Request>& table, bool server_fields,
           const std::vector<std::string>& except = {}, const std::string& group = "") {
    for (const RequestField<Request>& f : table)
      if ((server_fields || f.use == FieldUse::everywhere) &&
          std::find(except.begin(), except.end(), f.spec.name) == except.end())
        add_flag(command, f.spec, group);
  }

  // The flags that were given, as request params ({"seed": 3, "rows": ["dch"]}).
  [[nodiscard]] const nlohmann::json& given() const { return *given_; }

 private:
  void add_flag(CLI::App& command, const ParamSpec& spec, const std::string& group);
  std::shared_ptr<nlohmann::json> given_ =
      std::make_shared<nlohmann::json>(nlohmann::json::object());
};

// "--object-set" for object_set.
std::string flag_of(const std::string& param_name);

// `params` checked as a server checks the request's (the method table's rules, under the name
// `method`), then read into the struct: for commands that run a request in-process. Throws
// std::invalid_argument with the server's words.
template <class Request>
Request checked_request(const RequestTable<Request>& table, const nlohmann::json& params,
                        const std::string& method) {
  MethodSpec spec;
  spec.name = method;
  spec.params = request_params(table);
  try {
    validate_params(spec, params);
    return request_from_json(table, params);
  } catch (const RpcError& e) {
    throw std::invalid_argument(e.message());
  }
}

}  // namespace graspd::proto
