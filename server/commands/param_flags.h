// param_flags.h — the command line's flags for a parameter table (core/common/param_table.h),
// one per field: `--time-step-s 0.002`, `--shake true`, `--success-model grasp_fix`,
// `--band-shape full_line`, `--axis 0,0,1`. Each is checked against the table when applied, so
// the flags say and accept exactly what the server's parameters and the records do.
#pragma once

#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/common/param_table.h"
#include "server/experiment/param_json.h"

namespace CLI {
class App;
class Option;
}  // namespace CLI

namespace graspd::commands {

class ParamFlags;

// The physics flags given that change no outcome (physics_override_notes), as "note: …" lines
// on stderr, before a run.
void print_physics_notes(const ParamFlags& physics_flags);

class ParamFlags {
 public:
  // One option for `info`, named flag_name(info) and any `aliases` ("--radius"), in `group`
  // (none: the command's own), with `default_text` shown as its default and `note` after its
  // help. A value outside the field's range is a usage error when the command line is parsed.
  CLI::Option* add(CLI::App& command, const ParamInfo& info, const std::string& default_text,
                   const std::string& group, const std::string& aliases = "",
                   const std::string& note = "");
  // A flag without a value that stands for `field_name` given `text` ("--strict-range" for
  // truncate_toward_zero false).
  CLI::Option* add_switch(CLI::App& command, const std::string& name, const std::string& field_name,
                          const std::string& text, const std::string& help,
                          const std::string& group);

  // add() for every field of `table`, defaults from `defaults`.
  template <class Params>
  void add_all(CLI::App& command, const std::vector<ParamField<Params>>& table,
               const Params& defaults, const std::string& group) {
    for (const ParamField<Params>& f : table) add(command, f, text(f, defaults), group);
  }

  // Applies the flags that were given, in table order. Throws std::invalid_argument naming the
  // flag.
  template <class Params>
  void apply(const std::vector<ParamField<Params>>& table, Params& params) const {
    for (const ParamField<Params>& f : table) {
      const auto it = given_->find(f.name);
      if (it == given_->end()) continue;
      const std::vector<double> stated = parse(f, it->second);
      try {
        for (int c = 0; c < f.components; ++c) set_value(params, f, stated[c], c);
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(flag_name(f) + ": " + e.what());
      }
    }
  }

  bool given(const std::string& field_name) const { return given_->count(field_name) > 0; }

  // The flags that were given as overrides by name ({"time_step_s": 0.002}), as a request's
  // `physics` member carries them. Throws std::invalid_argument naming the flag.
  template <class Params>
  nlohmann::json overrides(const std::vector<ParamField<Params>>& table) const {
    nlohmann::json out = nlohmann::json::object();
    for (const ParamField<Params>& f : table)
      if (const auto it = given_->find(f.name); it != given_->end())
        out[f.name] = value_json(f, parse(f, it->second));
    return out;
  }

  template <class Params>
  static std::string text(const ParamField<Params>& f, const Params& params) {
    std::string out;
    for (int c = 0; c < f.components; ++c) {
      if (c) out += ',';
      out += value_text(f, get_value(params, f, c));
    }
    return out;
  }

 private:
  // One stated value per component; "X,Y,Z" for a vector.
  static std::vector<double> parse(const ParamInfo& info, const std::string& text);

  std::shared_ptr<std::map<std::string, std::string>> given_ =
      std::make_shared<std::map<std::string, std::string>>();
};

}  // namespace graspd::commands
