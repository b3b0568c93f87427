// param_table.h — a parameter set described once, as a table of fields: each field's name, unit,
// kind, range and meaning, and how to read and write it in the parameter struct.
//
// The physics parameters (physics/simulation/physics_params.h) and the DCH parameters
// (core/features/dch_fields.h) are tables of this kind. Everything that names a parameter is
// produced from its table: the command line's flags, the server's parameter specs and
// overrides, the records and sidecars, the caches' keys. So none of them can drift from another,
// and a new field is one new row.
//
// Values cross the table as doubles in the field's *stated* unit: degrees for an angle the
// struct holds in radians, 0/1 for a flag, the index into `choices` for an enumeration. A raw
// value is the struct's own, converted to double without loss (float, int, bool, enum).
// Tables are constant after their first use; every function here is pure and thread-safe.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <sstream>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace graspd {

enum class ParamKind { real, integer, flag, choice };

// What a field is, without how it is stored: enough for flags, specs, text and range checks.
struct ParamInfo {
  std::string name;  // snake_case with its unit: wire key, record key, flag --name-with-dashes
  std::string unit;  // "m", "s", "deg", "N", "m/s", … and "1" for none
  ParamKind kind = ParamKind::real;
  double min = 0.0, max = 0.0;  // inclusive, in `unit`; for a vector, of each component
  std::string help;
  std::vector<std::string> choices;  // ParamKind::choice: the names, by the enumerator's value
  int components = 1;                // 3 for a vector such as an axis
  bool single_precision = false;     // a float: stated as the shortest decimal of its value
  double raw_per_unit = 1.0;         // struct value = stated value × raw_per_unit
};

template <class Params>
struct ParamField : ParamInfo {
  double (*get_raw)(const Params&, int component) = nullptr;
  void (*set_raw)(Params&, int component, double raw) = nullptr;
};

// "0.0001…0.02", the range as the errors and the help print it.
std::string range_text(const ParamInfo& info);
// A choice field's names joined by `separator` ("half_line, full_line").
std::string choice_names(const ParamInfo& info, const std::string& separator = ", ");
// A stated value as a person writes it: a choice's name, true/false, or the number.
std::string value_text(const ParamInfo& info, double stated);
// Throws std::invalid_argument("NAME must be in MIN…MAX UNIT", or "… a whole number") unless
// `stated` is finite, in range, and whole where the kind needs it.
void check_stated(const ParamInfo& info, double stated);
// A flag's or option's text as a stated value: numbers; true/false/on/off/1/0 for a flag; a
// choice's name or an unambiguous beginning of one ("full" for full_line). Throws
// std::invalid_argument naming `what` (the flag) and what it takes.
double parse_stated(const ParamInfo& info, const std::string& text, const std::string& what);
// "--time-step-s" for time_step_s.
std::string flag_name(const ParamInfo& info);

template <class Params>
const ParamField<Params>* find_field(const std::vector<ParamField<Params>>& table,
                                     std::string_view name) {
  for (const ParamField<Params>& f : table)
    if (f.name == name) return &f;
  return nullptr;
}

template <class Params>
std::string field_names(const std::vector<ParamField<Params>>& table) {
  std::string names;
  for (const ParamField<Params>& f : table) {
    if (!names.empty()) names += ", ";
    names += f.name;
  }
  return names;
}

// The shortest decimal that reads back as the same float (0.001 for 1e-3f, not
// 0.0010000000474974513), so a float states the value a person wrote.
double shortest_float_decimal(double raw);

template <class Params>
double get_value(const Params& params, const ParamField<Params>& field, int component = 0) {
  double raw = field.get_raw(params, component);
  if (field.single_precision) raw = shortest_float_decimal(raw);
  return field.raw_per_unit == 1.0 ? raw : raw / field.raw_per_unit;
}

// Checked (check_stated), then stored as stated × raw_per_unit.
template <class Params>
void set_value(Params& params, const ParamField<Params>& field, double stated, int component = 0) {
  check_stated(field, stated);
  field.set_raw(params, component,
                field.raw_per_unit == 1.0 ? stated : stated * field.raw_per_unit);
}

// Every field's raw value by its exact bits, with its name: equal exactly when two parameter
// sets are equal field by field. A cache key.
template <class Params>
std::string params_key(const std::vector<ParamField<Params>>& table, const Params& params) {
  std::ostringstream key;
  key << std::hexfloat;
  for (const ParamField<Params>& f : table) {
    key << f.name << '=';
    for (int c = 0; c < f.components; ++c) key << (c ? "," : "") << f.get_raw(params, c);
    key << ' ';
  }
  return key.str();
}

// Rows. `field<&P::member>(…)` reads and writes one member of P; `field<&P::part,
// &Part::member>(…)` one member of a member. The kind follows the member's type (floating →
// real, bool → flag, integer → integer, enum → choice: give the names with `choices`); an
// Eigen::Vector3f is a real vector of 3 components.
namespace param_row {

template <class M>
struct member_of;
template <class C, class T>
struct member_of<T C::*> {
  using owner = C;
};

template <auto First, auto... Rest>
struct path_owner {
  using type = typename member_of<decltype(First)>::owner;
};
template <auto... Path>
using owner_of = typename path_owner<Path...>::type;

template <auto... Path>
auto& member(owner_of<Path...>& params) {
  return (params.*....*Path);
}
template <auto... Path>
const auto& member(const owner_of<Path...>& params) {
  return (params.*....*Path);
}

template <class T>
double to_raw(const T& v, int component) {
  if constexpr (std::is_same_v<T, Eigen::Vector3f>)
    return static_cast<double>(v[component]);
  else if constexpr (std::is_enum_v<T>)
    return static_cast<double>(static_cast<int>(v));
  else
    return static_cast<double>(v);
}

template <class T>
void from_raw(T& v, int component, double raw) {
  if constexpr (std::is_same_v<T, Eigen::Vector3f>)
    v[component] = static_cast<float>(raw);
  else if constexpr (std::is_same_v<T, bool>)
    v = raw != 0.0;
  else if constexpr (std::is_enum_v<T>)
    v = static_cast<T>(static_cast<int>(raw));
  else
    v = static_cast<T>(raw);
}

}  // namespace param_row

template <auto... Path>
ParamField<param_row::owner_of<Path...>> field(std::string name, std::string unit, double min,
                                               double max, std::string help,
                                               std::vector<std::string> choices = {}) {
  using P = param_row::owner_of<Path...>;
  using T = std::remove_cvref_t<decltype(param_row::member<Path...>(std::declval<P&>()))>;
  ParamField<P> f;
  f.name = std::move(name);
  f.unit = std::move(unit);
  f.min = min;
  f.max = max;
  f.help = std::move(help);
  f.choices = std::move(choices);
  if constexpr (std::is_same_v<T, bool>) {
    f.kind = ParamKind::flag;
  } else if constexpr (std::is_enum_v<T>) {
    f.kind = ParamKind::choice;
    f.min = 0.0;
    f.max = static_cast<double>(f.choices.size()) - 1.0;
  } else if constexpr (std::is_integral_v<T>) {
    f.kind = ParamKind::integer;
  }
  if constexpr (std::is_same_v<T, Eigen::Vector3f>) f.components = 3;
  f.single_precision = std::is_same_v<T, float> || std::is_same_v<T, Eigen::Vector3f>;
  f.get_raw = [](const P& p, int c) { return param_row::to_raw(param_row::member<Path...>(p), c); };
  f.set_raw = [](P& p, int c, double raw) {
    param_row::from_raw(param_row::member<Path...>(p), c, raw);
  };
  return f;
}

// A field whose struct holds another unit than the one stated (radians for degrees).
template <class Params>
ParamField<Params> stored_scaled(ParamField<Params> field, double raw_per_unit) {
  field.raw_per_unit = raw_per_unit;
  return field;
}

}  // namespace graspd
