// request_flags.cpp — CLI11 options from ParamSpecs (see request_flags.h).
#include "proto/request_flags.h"

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdint>
#include <vector>

namespace graspd::proto {
namespace {

using nlohmann::json;

// The documented default as a person reads it (no quotes, lists joined by commas).
std::string default_text(const json& value) {
  if (value.is_null()) return "";
  if (value.is_string()) return value.get<std::string>();
  if (value.is_array()) {
    std::string text;
    for (const json& v : value) text += (text.empty() ? "" : ",") + default_text(v);
    return text;
  }
  return value.dump();
}

// Checks one number against the spec's range (of the value, or of each item).
std::string out_of_range(double v, const std::optional<double>& min,
                         const std::optional<double>& max) {
  if ((min && v < *min) || (max && v > *max))
    return "must be in " + (min ? json(*min).dump() : std::string("…")) + "…" +
           (max ? json(*max).dump() : std::string(""));
  return "";
}

// A list's flag: strings, or numbers checked item by item (whole ones for integers).
CLI::Option* add_list_flag(CLI::App& command, const ParamSpec& spec, const std::string& flag,
                           const std::shared_ptr<json>& given) {
  const std::string name = spec.name;
  CLI::Option* option = nullptr;
  if (spec.items == ParamType::string) {
    option = command.add_option_function<std::vector<std::string>>(
        flag, [given, name](const std::vector<std::string>& v) { (*given)[name] = v; },
        spec.description);
  } else if (spec.items == ParamType::number || spec.items == ParamType::integer) {
    const bool whole = spec.items == ParamType::integer;
    option = command.add_option_function<std::vector<double>>(
        flag,
        [given, name, whole](const std::vector<double>& v) {
          if (!whole) {
            (*given)[name] = v;
            return;
          }
          json& list = (*given)[name] = json::array();
          for (const double x : v) list.push_back(static_cast<std::int64_t>(x));
        },
        spec.description);
    option->check(CLI::Validator(
        [spec, whole](std::string& text) {
          try {
            const double v = std::stod(text);
            if (whole && v != std::floor(v)) return std::string("must be a whole number");
            return out_of_range(v, spec.item_minimum, spec.item_maximum);
          } catch (const std::exception&) {
            return std::string("is not a number");
          }
        },
        "", "in range"));
    if (whole) option->type_name("INT");
  } else {
    return nullptr;
  }
  option->delimiter(',');
  return option;
}

}  // namespace

std::string flag_of(const std::string& param_name) {
  std::string flag = "--" + param_name;
  for (char& c : flag)
    if (c == '_') c = '-';
  return flag;
}

void RequestFlags::add_flag(CLI::App& command, const ParamSpec& spec, const std::string& group) {
  const std::string flag = flag_of(spec.name);
  const std::shared_ptr<json> given = given_;
  const std::string name = spec.name;
  CLI::Option* option = nullptr;
  switch (spec.type) {
    case ParamType::boolean:
      option = command.add_flag_callback(
          flag, [given, name] { (*given)[name] = true; }, spec.description);
      break;
    case ParamType::integer:
    case ParamType::number: {
      const bool whole = spec.type == ParamType::integer;
      option = command.add_option_function<double>(
          flag,
          [given, name, whole](const double& v) {
            if (whole)
              (*given)[name] = static_cast<std::int64_t>(v);
            else
              (*given)[name] = v;
          },
          spec.description);
      option->check(CLI::Validator(
          [spec, whole](std::string& text) {
            double v = 0.0;
            try {
              std::size_t used = 0;
              v = std::stod(text, &used);
              if (used != text.size()) return std::string("is not a number");
            } catch (const std::exception&) {
              return std::string("is not a number");
            }
            if (whole && v != std::floor(v)) return std::string("must be a whole number");
            return out_of_range(v, spec.minimum, spec.maximum);
          },
          "", "in range"));
      if (whole) option->type_name("INT");
      break;
    }
    case ParamType::string:
      option = command.add_option_function<std::string>(
          flag, [given, name](const std::string& v) { (*given)[name] = v; }, spec.description);
      if (!spec.choices.empty()) option->check(CLI::IsMember(spec.choices));
      break;
    case ParamType::array:
      option = add_list_flag(command, spec, flag, given);
      if (!option) return;  // lists of objects have no flag form
      break;
    default:
      return;  // objects: the command's own flags
  }
  if (const std::string text = default_text(spec.default_value); !text.empty())
    option->default_str(text);
  if (spec.required) option->required();
  if (!group.empty()) option->group(group);
}

}  // namespace graspd::proto
