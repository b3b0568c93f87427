// param_json.h — a parameter table's fields as JSON (core/common/param_table.h): the records'
// and sidecars' parameter objects, the server's request parameters and overrides.
//
// On the wire a field is a number (real), an integer, true/false (flag), a name (choice) or an
// array of numbers (a vector), in its stated unit. Pure functions; thread-safe.
#pragma once

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/common/param_table.h"

namespace graspd {

nlohmann::json value_json(const ParamInfo& info, const std::vector<double>& stated);
// The stated values (one per component) of a JSON value; throws std::invalid_argument
// ("NAME must be …") for a wrong type, a choice name not listed, an out-of-range number.
std::vector<double> stated_of_json(const ParamInfo& info, const nlohmann::json& value);

template <class Params>
nlohmann::json fields_json(const std::vector<ParamField<Params>>& table, const Params& params) {
  nlohmann::json out = nlohmann::json::object();
  for (const ParamField<Params>& f : table) {
    std::vector<double> stated;
    for (int c = 0; c < f.components; ++c) stated.push_back(get_value(params, f, c));
    out[f.name] = value_json(f, stated);
  }
  return out;
}

// Sets the fields that `request` names (its other members are left to the caller).
template <class Params>
void apply_named_fields(const std::vector<ParamField<Params>>& table, const nlohmann::json& request,
                        Params& params) {
  for (const ParamField<Params>& f : table) {
    const auto it = request.find(f.name);
    if (it == request.end()) continue;
    const std::vector<double> stated = stated_of_json(f, *it);
    for (int c = 0; c < f.components; ++c) set_value(params, f, stated[c], c);
  }
}

// Every member of `overrides` must be a field: an unknown name is an error that lists them.
template <class Params>
void apply_overrides(const std::vector<ParamField<Params>>& table, const nlohmann::json& overrides,
                     Params& params) {
  for (const auto& [key, value] : overrides.items())
    if (!find_field(table, key))
      throw std::invalid_argument(
          key + " is not an adjustable parameter (known: " + field_names(table) + ")");
  apply_named_fields(table, overrides, params);
}

}  // namespace graspd
