// schema.cpp — request validation against method definitions, and their OpenRPC form.
#include "proto/schema.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "proto/jsonrpc.h"

namespace graspd::proto {
namespace {

bool has_type(const nlohmann::json& value, ParamType type) {
  switch (type) {
    case ParamType::string:
      return value.is_string();
    case ParamType::integer:
      return value.is_number_integer();
    case ParamType::number:
      return value.is_number();
    case ParamType::boolean:
      return value.is_boolean();
    case ParamType::object:
      return value.is_object();
    case ParamType::array:
      return value.is_array();
    case ParamType::any:
      return true;
  }
  return false;
}

std::string format_number(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

[[noreturn]] void reject(const std::string& name, const std::string& what) {
  throw RpcError(ErrorCode::invalid_params, "'" + name + "' " + what, {{"param", name}});
}

// `what` is "" for the value itself or e.g. "length " for an array's length.
void check_range(const ParamSpec& spec, double value, const std::string& what) {
  if (spec.minimum && value < *spec.minimum)
    reject(spec.name, what + "must be at least " + format_number(*spec.minimum) + " (got " +
                          format_number(value) + ")");
  if (spec.maximum && value > *spec.maximum)
    reject(spec.name, what + "must be at most " + format_number(*spec.maximum) + " (got " +
                          format_number(value) + ")");
}

nlohmann::json type_schema(ParamType type) {
  return type == ParamType::any ? nlohmann::json::object()
                                : nlohmann::json{{"type", to_string(type)}};
}

nlohmann::json param_schema(const ParamSpec& p) {
  nlohmann::json schema = type_schema(p.type);
  const bool is_array = p.type == ParamType::array;
  if (p.minimum) schema[is_array ? "minItems" : "minimum"] = *p.minimum;
  if (p.maximum) schema[is_array ? "maxItems" : "maximum"] = *p.maximum;
  if (!p.choices.empty()) schema["enum"] = p.choices;
  if (is_array) {
    schema["items"] = type_schema(p.items);
    if (p.item_minimum) schema["items"]["minimum"] = *p.item_minimum;
    if (p.item_maximum) schema["items"]["maximum"] = *p.item_maximum;
  }
  if (!p.default_value.is_null()) schema["default"] = p.default_value;
  return schema;
}

}  // namespace

const char* to_string(ParamType type) {
  switch (type) {
    case ParamType::string:
      return "string";
    case ParamType::integer:
      return "integer";
    case ParamType::number:
      return "number";
    case ParamType::boolean:
      return "boolean";
    case ParamType::object:
      return "object";
    case ParamType::array:
      return "array";
    case ParamType::any:
      return "any";
  }
  return "any";
}

void validate_params(const MethodSpec& method, const nlohmann::json& params) {
  for (const auto& [key, value] : params.items()) {
    const std::string& name = key;  // clang 14 cannot capture a structured binding
    const auto spec = std::find_if(method.params.begin(), method.params.end(),
                                   [&](const ParamSpec& p) { return p.name == name; });
    if (spec == method.params.end()) {
      std::string known;
      for (const ParamSpec& p : method.params) known += (known.empty() ? "" : ", ") + p.name;
      reject(key, "is not a parameter of " + method.name +
                      (known.empty() ? " (it takes none)" : " (known: " + known + ")"));
    }
    if (!has_type(value, spec->type))
      reject(key, std::string("must be ") + (spec->type == ParamType::integer ? "an " : "a ") +
                      to_string(spec->type) + " (got " + value.type_name() + ")");
    if (value.is_number()) check_range(*spec, value.get<double>(), "");
    if (value.is_string() && !spec->choices.empty() &&
        std::find(spec->choices.begin(), spec->choices.end(), value.get<std::string>()) ==
            spec->choices.end()) {
      std::string allowed;
      for (const std::string& c : spec->choices) allowed += (allowed.empty() ? "" : ", ") + c;
      reject(key, "must be one of " + allowed + " (got '" + value.get<std::string>() + "')");
    }
    if (value.is_array()) {
      check_range(*spec, static_cast<double>(value.size()), "length ");
      for (std::size_t i = 0; i < value.size(); ++i) {
        const std::string element = "element " + std::to_string(i) + " ";
        if (!has_type(value[i], spec->items))
          reject(key, element + "must be " + (spec->items == ParamType::integer ? "an " : "a ") +
                          to_string(spec->items) + " (got " + value[i].type_name() + ")");
        if (!value[i].is_number()) continue;
        const double v = value[i].get<double>();
        if ((spec->item_minimum && v < *spec->item_minimum) ||
            (spec->item_maximum && v > *spec->item_maximum))
          reject(key, element + "must be in " + format_number(spec->item_minimum.value_or(-1e308)) +
                          "…" + format_number(spec->item_maximum.value_or(1e308)) + " (got " +
                          format_number(v) + ")");
      }
    }
  }
  for (const ParamSpec& p : method.params)
    if (p.required && !params.contains(p.name)) reject(p.name, "is required");
}

nlohmann::json openrpc_document(const std::vector<MethodSpec>& methods,
                                const std::string& version) {
  nlohmann::json out_methods = nlohmann::json::array();
  for (const MethodSpec& m : methods) {
    nlohmann::json params = nlohmann::json::array();
    for (const ParamSpec& p : m.params)
      params.push_back({{"name", p.name},
                        {"required", p.required},
                        {"description", p.description},
                        {"schema", param_schema(p)}});
    nlohmann::json errors = nlohmann::json::array();
    for (const int code : m.errors)
      errors.push_back({{"$ref", "#/components/errors/" + std::to_string(code)}});
    out_methods.push_back({{"name", m.name},
                           {"summary", m.summary},
                           {"paramStructure", "by-name"},
                           {"params", params},
                           {"result", {{"name", "result"}, {"schema", m.result_schema}}},
                           {"errors", errors}});
  }
  nlohmann::json errors = nlohmann::json::object();
  const std::pair<ErrorCode, const char*> codes[] = {
      {ErrorCode::parse_error, "parse error: the line is not JSON"},
      {ErrorCode::invalid_request, "invalid request: not a JSON-RPC 2.0 request object"},
      {ErrorCode::method_not_found, "method not found"},
      {ErrorCode::invalid_params, "invalid params: the message names the parameter and the rule"},
      {ErrorCode::internal_error, "internal error: a bug; the server keeps serving"},
      {ErrorCode::unauthorized, "unauthorized: send session.auth with the access token first"},
      {ErrorCode::not_found, "not found: no object or job with that id"},
      {ErrorCode::limit_exceeded, "limit exceeded: a configured limit (server.info) is reached"},
      {ErrorCode::conflict, "conflict: the request contradicts the current state"},
      {ErrorCode::path_forbidden, "path forbidden: outside the data directory, or missing"},
      {ErrorCode::shutting_down, "shutting down: the server takes no new work"},
      {ErrorCode::message_too_large, "message too large: the line exceeds the maximum size"},
      {ErrorCode::storage_error,
       "storage error: the data directory cannot be written (disk full, read-only)"},
  };
  for (const auto& [code, message] : codes)
    errors[std::to_string(static_cast<int>(code))] = {{"code", static_cast<int>(code)},
                                                      {"message", message}};
  return {{"openrpc", "1.2.6"},
          {"info",
           {{"title", "graspd"},
            {"version", version},
            {"description",
             "Grasp experiments with Directed Curvature Histograms: objects, descriptors, "
             "Bullet grasp sweeps as jobs. Newline-delimited JSON-RPC 2.0."}}},
          {"methods", out_methods},
          {"components", {{"errors", errors}}}};
}

}  // namespace graspd::proto
