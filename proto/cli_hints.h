// cli_hints.h — what graspd and graspctl say after a command line CLI11 refused, so that a
// typo costs one glance: for each unknown flag the nearest one the command takes
// (`--radus-m` → "did you mean --radius-m?"), for an unknown subcommand the valid ones.
// Pure: the caller prints the text.
#pragma once

#include <string>

namespace CLI {
class App;
}  // namespace CLI

namespace graspd::proto {

// After app.parse threw: hints for the arguments the deepest parsed (sub)command left over,
// one line each ("" when there is nothing to suggest).
std::string command_line_hints(const CLI::App& app);

// The edit distance of two flag names (insertions, deletions, substitutions).
std::size_t edit_distance(const std::string& a, const std::string& b);

}  // namespace graspd::proto
