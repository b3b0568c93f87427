// physics_flags.cpp — see physics_flags.h.
#include "server/commands/physics_flags.h"

#include <CLI/CLI.hpp>
#include <stdexcept>

namespace graspd::commands {
namespace {

std::string flag_name(const char* field) {
  std::string name = std::string("--") + field;
  for (char& c : name)
    if (c == '_') c = '-';
  return name;
}

std::string default_text(const PhysicsField& field) {
  const double v = get_value(PhysicsParams{}, field);
  if (std::holds_alternative<SuccessModel PhysicsParams::*>(field.member))
    return to_string(static_cast<SuccessModel>(static_cast<int>(v)));
  if (std::holds_alternative<bool PhysicsParams::*>(field.member))
    return v != 0.0 ? "true" : "false";
  std::ostringstream text;
  text << v;
  return text.str();
}

}  // namespace

void PhysicsFlags::add_to(CLI::App& command) {
  CLI::Option_group* group = command.add_option_group("Physics", "simulation parameters");
  for (const PhysicsField& field : physics_fields()) {
    const std::string unit =
        std::string(field.unit) == "1" ? "" : std::string(" [") + field.unit + "]";
    auto given = given_;
    const std::string name = field.name;
    group->add_option_function<std::string>(
        flag_name(field.name), [given, name](const std::string& v) { (*given)[name] = v; },
        std::string(field.help) + unit + " (default " + default_text(field) + ")");
  }
}

void PhysicsFlags::apply(PhysicsParams& params) const {
  for (const auto& [name, text] : *given_) {
    const PhysicsField& field = *find_physics_field(name);
    double v = 0.0;
    if (std::holds_alternative<SuccessModel PhysicsParams::*>(field.member)) {
      v = static_cast<double>(parse_success_model(text));
    } else if (std::holds_alternative<bool PhysicsParams::*>(field.member)) {
      if (text == "true" || text == "1" || text == "on")
        v = 1.0;
      else if (text == "false" || text == "0" || text == "off")
        v = 0.0;
      else
        throw std::invalid_argument(flag_name(field.name) + " takes true or false, not '" + text +
                                    "'");
    } else {
      std::size_t used = 0;
      try {
        v = std::stod(text, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != text.size())
        throw std::invalid_argument(flag_name(field.name) + ": '" + text + "' is not a number");
    }
    try {
      set_value(params, field, v);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(flag_name(field.name) + ": " + e.what());
    }
  }
}

}  // namespace graspd::commands
