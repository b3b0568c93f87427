// cli_hints.cpp — see cli_hints.h.
#include "proto/cli_hints.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <numeric>
#include <vector>

namespace graspd::proto {
namespace {

// The command the user reached: the last parsed subcommand, all the way down.
const CLI::App* deepest(const CLI::App& app) {
  const CLI::App* at = &app;
  for (;;) {
    const std::vector<CLI::App*> parsed = at->get_subcommands();
    if (parsed.empty()) return at;
    at = parsed.back();
  }
}

}  // namespace

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  std::iota(row.begin(), row.end(), 0);
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

std::string command_line_hints(const CLI::App& app) {
  const CLI::App* command = deepest(app);
  std::string out;
  // Unknown arguments may have fallen through to a parent: gather them from the whole tree.
  for (const std::string& arg : app.remaining(/*recurse=*/true)) {
    if (arg.rfind("--", 0) == 0) {
      const std::string flag =
          arg.substr(2, arg.find('=') == std::string::npos ? std::string::npos : arg.find('=') - 2);
      std::string best;
      std::size_t best_distance = 4;  // further than 3 edits is no typo
      // The command's own flags first, then its parents' (global flags).
      for (const CLI::App* level = command; level; level = level->get_parent())
        for (const CLI::Option* option : level->get_options())
          for (const std::string& name : option->get_lnames()) {
            const std::size_t d = edit_distance(flag, name);
            if (d < best_distance) best = name, best_distance = d;
          }
      if (!best.empty()) out += "--" + flag + ": did you mean --" + best + "?\n";
    } else if (arg.rfind('-', 0) != 0 && !command->get_subcommands({}).empty()) {
      std::string names;
      for (const CLI::App* sub : command->get_subcommands({}))
        names += (names.empty() ? "" : ", ") + sub->get_name();
      out += "'" + arg + "' is not a command of " +
             (command->get_name().empty() ? std::string("this program") : command->get_name()) +
             " (" + names + ")\n";
      break;
    }
  }
  return out;
}

}  // namespace graspd::proto
