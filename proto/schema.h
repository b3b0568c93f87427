// schema.h — the definition of a method: its named parameters with types and ranges, its result
// and its errors. The server validates every request against these definitions and rpc.discover
// publishes them as an OpenRPC document, so the two cannot disagree.
//
// Definitions are plain constant data; validate_params and openrpc_document are pure.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace graspd::proto {

enum class ParamType { string, integer, number, boolean, object, array, any };

struct ParamSpec {
  std::string name;
  ParamType type = ParamType::any;
  bool required = false;
  std::string description;
  std::optional<double> minimum, maximum;            // numbers, integers; array length for arrays
  std::vector<std::string> choices;                  // strings: the allowed values
  ParamType items = ParamType::any;                  // arrays: the type of every element
  std::optional<double> item_minimum, item_maximum;  // arrays of numbers: every element's range
  nlohmann::json default_value = nullptr;            // documented default (null: none)
};

struct MethodSpec {
  std::string name;
  std::string summary;
  std::vector<ParamSpec> params;
  nlohmann::json result_schema;  // JSON Schema of the result
  std::vector<int> errors;       // server-defined error codes this method can return
  // Expensive methods run on the worker pool; the rest answer on the network thread.
  bool runs_on_worker = false;
};

// Throws RpcError(invalid_params) naming the first offending parameter: an unknown name, a
// missing required one, a wrong type, a number outside [minimum, maximum], a string not among
// the choices, an array of the wrong length or element type, an element outside its range. Numbers
// in JSON are always finite.
void validate_params(const MethodSpec& method, const nlohmann::json& params);

// An OpenRPC 1.2.6 document for `methods`, with graspd's error codes as components.
nlohmann::json openrpc_document(const std::vector<MethodSpec>& methods, const std::string& version);

const char* to_string(ParamType type);

}  // namespace graspd::proto
