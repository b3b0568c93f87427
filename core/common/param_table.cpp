// param_table.cpp — range checks and text for the fields of a parameter table.
#include "core/common/param_table.h"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace graspd {
namespace {

std::string number_text(double v) {
  std::ostringstream text;
  text.precision(10);
  text << v;
  return text.str();
}

}  // namespace

double shortest_float_decimal(double raw) {
  char text[32];
  const auto end = std::to_chars(text, text + sizeof text, static_cast<float>(raw)).ptr;
  *end = '\0';
  return std::strtod(text, nullptr);
}

std::string choice_names(const ParamInfo& info, const std::string& separator) {
  std::string names;
  for (const std::string& c : info.choices) {
    if (!names.empty()) names += separator;
    names += c;
  }
  return names;
}

std::string range_text(const ParamInfo& info) {
  return number_text(info.min) + "…" + number_text(info.max);
}

std::string value_text(const ParamInfo& info, double stated) {
  switch (info.kind) {
    case ParamKind::flag:
      return stated != 0.0 ? "true" : "false";
    case ParamKind::choice: {
      const auto index = static_cast<std::size_t>(stated);
      return index < info.choices.size() ? info.choices[index] : number_text(stated);
    }
    default:
      return number_text(stated);
  }
}

void check_stated(const ParamInfo& info, double stated) {
  if (!std::isfinite(stated) || stated < info.min || stated > info.max) {
    if (info.kind == ParamKind::choice)
      throw std::invalid_argument(info.name + " must be one of " + choice_names(info));
    throw std::invalid_argument(info.name + " must be in " + range_text(info) +
                                (info.unit == "1" ? "" : " " + info.unit));
  }
  if (info.kind != ParamKind::real && stated != std::floor(stated))
    throw std::invalid_argument(info.name + " must be a whole number");
}

double parse_stated(const ParamInfo& info, const std::string& text, const std::string& what) {
  if (info.kind == ParamKind::flag) {
    if (text == "true" || text == "on" || text == "1") return 1.0;
    if (text == "false" || text == "off" || text == "0") return 0.0;
    throw std::invalid_argument(what + " takes true or false, not '" + text + "'");
  }
  if (info.kind == ParamKind::choice) {
    int match = -1, matches = 0;
    for (std::size_t i = 0; i < info.choices.size(); ++i) {
      const std::string& c = info.choices[i];
      if (c == text) return static_cast<double>(i);
      if (!text.empty() && c.compare(0, text.size(), text) == 0)
        match = static_cast<int>(i), ++matches;
    }
    if (matches == 1) return match;
    throw std::invalid_argument(what + ": '" + text + "' is not one of " + choice_names(info));
  }
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size())
    throw std::invalid_argument(what + ": '" + text + "' is not a number");
  return v;
}

std::string flag_name(const ParamInfo& info) {
  std::string name = "--" + info.name;
  for (char& c : name)
    if (c == '_') c = '-';
  return name;
}

}  // namespace graspd
