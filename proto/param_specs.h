// param_specs.h — building a method's parameter definitions (schema.h's ParamSpec) in one line
// each: param("seed", integer, "…") | ranged | choice | array_of | items_in | with_default.
// Used by the method table (methods.cpp) and the request tables (requests.h). Pure.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "proto/schema.h"

namespace graspd::proto {

inline ParamSpec param(std::string name, ParamType type, std::string description,
                       bool required = false) {
  ParamSpec p;
  p.name = std::move(name);
  p.type = type;
  p.description = std::move(description);
  p.required = required;
  return p;
}
inline ParamSpec ranged(ParamSpec p, std::optional<double> min, std::optional<double> max) {
  p.minimum = min;
  p.maximum = max;
  return p;
}
inline ParamSpec choice(ParamSpec p, std::vector<std::string> choices,
                        nlohmann::json default_value = nullptr) {
  p.choices = std::move(choices);
  p.default_value = std::move(default_value);
  return p;
}
inline ParamSpec array_of(ParamSpec p, ParamType items, std::optional<double> min_len = {},
                          std::optional<double> max_len = {}) {
  p.items = items;
  p.minimum = min_len;
  p.maximum = max_len;
  return p;
}
// Every element of an array of numbers in [min, max].
inline ParamSpec items_in(ParamSpec p, double min, double max) {
  p.item_minimum = min;
  p.item_maximum = max;
  return p;
}
inline ParamSpec with_default(ParamSpec p, nlohmann::json value) {
  p.default_value = std::move(value);
  return p;
}

// The largest integer a JSON double carries exactly (2^53): the bound of seeds.
inline constexpr double kMaxExactInteger = 9.007199254740992e15;

}  // namespace graspd::proto
