// number_validators.h — CLI11 checks for numeric options of the graspd subcommands: an option
// (or each item of a delimited list) that must be a positive finite, or a finite, number, with
// a message that names the rule and the value; a thread count; and a shard's INDEX/COUNT
// (sweep_shard.h). CLI11
// stays out of this header: include <CLI/CLI.hpp> where the validator is used.
#pragma once

namespace CLI {
class Validator;
}

namespace graspd::commands {

CLI::Validator positive_number();
CLI::Validator finite_number();
CLI::Validator shard_text();  // parse_shard's rules
// A thread count: 0 (every core) or 1 to 1024.
CLI::Validator thread_count();

}  // namespace graspd::commands
