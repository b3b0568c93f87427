// run_guarded.cpp — the shared error handling of the offline commands.
#include <exception>
#include <iostream>

#include "server/commands/commands.h"

namespace graspd::commands {

void run_guarded(const char* name, int& exit_code, const std::function<int()>& body) {
  try {
    exit_code = body();
  } catch (const std::exception& e) {
    std::cerr << "graspd " << name << ": error: " << e.what() << '\n';
    exit_code = 1;
  }
}

}  // namespace graspd::commands
