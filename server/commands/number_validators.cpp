// number_validators.cpp — see number_validators.h.
#include "server/commands/number_validators.h"

#include <CLI/CLI.hpp>
#include <cmath>
#include <stdexcept>
#include <string>

#include "physics/sweeps/sweep_shard.h"

namespace graspd::commands {

namespace {

constexpr long long kMaxThreads = 1024;

// A CLI11 check: empty when `text` is a number that satisfies `ok`, else why not.
CLI::Validator number_check(bool (*ok)(double), const char* rule, const char* name) {
  return CLI::Validator(
      [ok, rule](std::string& text) -> std::string {
        double value = 0.0;
        try {
          std::size_t used = 0;
          value = std::stod(text, &used);
          if (used != text.size()) return "'" + text + "' is not a number";
        } catch (const std::exception&) {
          return "'" + text + "' is not a number";
        }
        if (!ok(value)) return std::string("must be ") + rule + ", got " + text;
        return {};
      },
      name);
}

}  // namespace

CLI::Validator positive_number() {
  return number_check([](double v) { return v > 0.0 && std::isfinite(v); }, "positive", "POSITIVE");
}

CLI::Validator finite_number() {
  return number_check([](double v) { return static_cast<bool>(std::isfinite(v)); }, "finite",
                      "NUMBER");
}

CLI::Validator thread_count() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        long long value = -1;
        try {
          std::size_t used = 0;
          value = std::stoll(text, &used);
          if (used != text.size()) value = -1;
        } catch (const std::exception&) {
          value = -1;
        }
        if (value < 0 || value > kMaxThreads)
          return "must be 0 (every core) or a thread count from 1 to " +
                 std::to_string(kMaxThreads) + ", got '" + text + "'";
        return {};
      },
      "0-1024");
}

CLI::Validator shard_text() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        try {
          parse_shard(text);
          return {};
        } catch (const std::invalid_argument& e) {
          return e.what();
        }
      },
      "INDEX/COUNT");
}

}  // namespace graspd::commands
