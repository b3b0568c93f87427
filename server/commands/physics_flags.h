// physics_flags.h — the command line's physics flags, one per row of the parameter table
// (physics_fields()): `--time-step-s 0.002`, `--solver-iterations 100`, `--shake true`,
// `--success-model grasp_fix`, … Each is checked against the table's range when applied.
#pragma once

#include <map>
#include <memory>
#include <string>

#include "physics/simulation/physics_params.h"

namespace CLI {
class App;
}

namespace graspd::commands {

class PhysicsFlags {
 public:
  // Adds every flag to `command` in an option group "Physics".
  void add_to(CLI::App& command);
  // Applies the flags that were given. Throws std::invalid_argument naming the flag.
  void apply(PhysicsParams& params) const;

 private:
  std::shared_ptr<std::map<std::string, std::string>> given_ =
      std::make_shared<std::map<std::string, std::string>>();
};

}  // namespace graspd::commands
