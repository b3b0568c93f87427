// param_flags.cpp — see param_flags.h.
#include "server/commands/param_flags.h"

#include <CLI/CLI.hpp>
#include <cstdio>

#include "physics/simulation/physics_params.h"
#include "server/experiment/experiment_setup.h"

namespace graspd::commands {

CLI::Option* ParamFlags::add(CLI::App& command, const ParamInfo& info,
                             const std::string& default_text, const std::string& group,
                             const std::string& aliases, const std::string& note) {
  std::string type = info.components > 1 ? "X,Y,Z" : "FLOAT";
  if (info.kind == ParamKind::choice) {
    type = "{" + choice_names(info, ",") + "}";
  } else if (info.kind == ParamKind::flag) {
    type = "BOOLEAN";
  } else {
    if (info.kind == ParamKind::integer) type = "INT";
    type += ":" + range_text(info);
  }
  const std::string help = info.help + (info.unit == "1" ? "" : " [" + info.unit + "]");
  // Checked as the command line is parsed, so that a bad value is a usage error (exit 2).
  auto store = [given = given_, field = &info](const std::string& v) {  // rows outlive the app
    std::vector<double> stated;
    try {
      stated = parse(*field, v);
    } catch (const std::invalid_argument& e) {
      throw CLI::ValidationError(e.what());
    }
    for (const double value : stated) try {
        check_stated(*field, value);
      } catch (const std::invalid_argument& e) {
        throw CLI::ValidationError(flag_name(*field) + ": " + e.what());
      }
    (*given)[field->name] = v;
  };
  CLI::Option* option =
      command
          .add_option_function<std::string>(
              flag_name(info) + (aliases.empty() ? "" : "," + aliases), store, help + note)
          ->type_name(type)
          ->default_str(default_text);
  if (!group.empty()) option->group(group);
  return option;
}

CLI::Option* ParamFlags::add_switch(CLI::App& command, const std::string& name,
                                    const std::string& field_name, const std::string& text,
                                    const std::string& help, const std::string& group) {
  auto given = given_;
  return command
      .add_flag_callback(
          name, [given, field_name, text] { (*given)[field_name] = text; }, help)
      ->group(group);
}

std::vector<double> ParamFlags::parse(const ParamInfo& info, const std::string& text) {
  std::vector<std::string> parts;
  if (info.components == 1) {
    parts.push_back(text);
  } else {
    for (std::size_t start = 0;;) {
      const std::size_t comma = text.find(',', start);
      parts.push_back(text.substr(start, comma == std::string::npos ? comma : comma - start));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    if (parts.size() != static_cast<std::size_t>(info.components))
      throw std::invalid_argument(flag_name(info) + " takes " + std::to_string(info.components) +
                                  " numbers A,B,…, not '" + text + "'");
  }
  std::vector<double> stated;
  for (const std::string& part : parts) stated.push_back(parse_stated(info, part, flag_name(info)));
  return stated;
}

void print_physics_notes(const ParamFlags& physics_flags) {
  for (const std::string& note : physics_override_notes(physics_flags.overrides(physics_fields())))
    std::fprintf(stderr, "note: %s\n", note.c_str());
}

}  // namespace graspd::commands
