// result_schema.h — the check that a method's real result has the shape its OpenRPC result
// schema gives (proto/methods.cpp), shared by the daemon tests that call the methods.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace graspd::testing {

// Where a real result disagrees with its method's result schema: a member the schema does not
// list, a required one missing, or a member of another type. "" when they agree.
inline std::string schema_mismatch(const nlohmann::json& schema, const nlohmann::json& result) {
  if (!result.is_object()) return "the result is not an object";
  if (!schema.contains("properties")) return "the schema lists no members";
  const nlohmann::json& properties = schema.at("properties");
  const auto has_type = [](const nlohmann::json& value, const std::string& type) {
    if (type == "integer") return value.is_number_integer();
    if (type == "number") return value.is_number();
    if (type == "string") return value.is_string();
    if (type == "boolean") return value.is_boolean();
    if (type == "array") return value.is_array();
    if (type == "object") return value.is_object();
    return type == "null" && value.is_null();
  };
  std::string problems;
  const auto add = [&problems](const std::string& problem) {
    if (!problems.empty()) problems += "; ";
    problems += problem;
  };
  for (const auto& [key, value] : result.items()) {
    if (!properties.contains(key)) {
      add("'" + key + "' is sent but not in the schema");
      continue;
    }
    const nlohmann::json& type = properties[key]["type"];
    bool ok = false;
    for (const nlohmann::json& t : type.is_array() ? type : nlohmann::json::array({type}))
      ok = ok || has_type(value, t);
    if (!ok) add("'" + key + "' is " + value.type_name() + ", the schema says " + type.dump());
  }
  for (const nlohmann::json& key : schema.value("required", nlohmann::json::array())) {
    const std::string name = key.get<std::string>();
    if (!result.contains(name)) add("'" + name + "' is required by the schema but not sent");
  }
  return problems;
}

}  // namespace graspd::testing
