// served_methods.cpp — see served_methods.h.
#include "server/daemon/served_methods.h"

#include <algorithm>
#include <stdexcept>

#include "core/features/dch_fields.h"
#include "proto/methods.h"
#include "server/experiment/param_json.h"

namespace graspd::server {
namespace {

using proto::ParamType;

// Inserts the rows of `table` into `method`'s parameters after the one named `after`, with the
// values of `defaults` as their documented defaults.
template <class Params>
void add_fields(proto::MethodSpec& method, const std::string& after,
                const std::vector<ParamField<Params>>& table, const Params& defaults,
                const std::string& defaults_note) {
  auto at = std::find_if(method.params.begin(), method.params.end(),
                         [&](const proto::ParamSpec& p) { return p.name == after; });
  if (at == method.params.end()) throw std::logic_error(method.name + " has no parameter " + after);
  std::vector<proto::ParamSpec> specs;
  for (const ParamField<Params>& f : table) {
    std::vector<double> stated;
    for (int c = 0; c < f.components; ++c) stated.push_back(get_value(defaults, f, c));
    proto::ParamSpec spec = param_spec(f, value_json(f, stated));
    spec.description += defaults_note;
    specs.push_back(std::move(spec));
  }
  method.params.insert(at + 1, specs.begin(), specs.end());
}

}  // namespace

proto::ParamSpec param_spec(const ParamInfo& info, nlohmann::json default_value) {
  proto::ParamSpec spec;
  spec.name = info.name;
  spec.description = info.help + (info.unit == "1" ? "" : " (" + info.unit + ")");
  spec.default_value = std::move(default_value);
  const ParamType type = info.kind == ParamKind::flag      ? ParamType::boolean
                         : info.kind == ParamKind::choice  ? ParamType::string
                         : info.kind == ParamKind::integer ? ParamType::integer
                                                           : ParamType::number;
  if (info.kind == ParamKind::choice) spec.choices = info.choices;
  const bool ranged = info.kind == ParamKind::real || info.kind == ParamKind::integer;
  if (info.components > 1) {
    spec.type = ParamType::array;
    spec.items = type;
    spec.minimum = spec.maximum = info.components;
    if (ranged) spec.item_minimum = info.min, spec.item_maximum = info.max;
  } else {
    spec.type = type;
    if (ranged) spec.minimum = info.min, spec.maximum = info.max;
  }
  return spec;
}

const std::vector<proto::MethodSpec>& served_methods() {
  static const std::vector<proto::MethodSpec> methods = [] {
    std::vector<proto::MethodSpec> all = proto::method_specs();
    for (proto::MethodSpec& m : all)
      if (m.name == "descriptor.compute")
        add_fields(m, "preset", dch_fields(), dch_preset("schulz2017-grasp"),
                   "; default: the preset's (shown: schulz2017-grasp's)");
    return all;
  }();
  return methods;
}

const proto::MethodSpec* find_served_method(std::string_view name) {
  for (const proto::MethodSpec& m : served_methods())
    if (m.name == name) return &m;
  return nullptr;
}

}  // namespace graspd::server
