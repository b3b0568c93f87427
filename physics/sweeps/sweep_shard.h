// sweep_shard.h — a fixed partition of a sweep's attempts, for running one sweep as N
// independent jobs (Slurm array tasks, Kubernetes indexed jobs) whose records merge into
// exactly the unsharded run's.
//
// Shard i of N holds the attempts whose index in plan order is i modulo N: round robin rather
// than blocks, so every shard gets its share of every object and pose and the shards take about
// equally long. Every shard plans the whole sweep (planning is deterministic and does not depend
// on the thread count), so a shard needs nothing from another; plan_digest says whether two
// shards planned the same sweep.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "physics/sweeps/sweep.h"

namespace graspd {

struct SweepShard {
  std::size_t index = 0;  // 0 … count-1
  std::size_t count = 1;

  bool holds(std::size_t attempt) const { return attempt % count == index; }
  // How many of the attempts 0 … total-1 this shard holds.
  std::size_t attempts_of(std::size_t total) const {
    return total / count + (index < total % count ? 1 : 0);
  }
  std::string text() const { return std::to_string(index) + "/" + std::to_string(count); }
};

// "i/N" with 0 ≤ i < N ≤ 100000; throws std::invalid_argument naming the problem.
SweepShard parse_shard(const std::string& text);

// A digest of everything that decides a plan's records: the objects (name, mass, friction,
// convex pieces), every attempt's input in plan order and every physics parameter. Chain
// several plans by passing the previous digest as `hash`.
std::uint64_t plan_digest(const SweepPlan& plan, std::uint64_t hash);

// plan_digest of `plan` after the settings its records carry (the angle set's name, the seed,
// the noise setting, the object set and the sampler of `config`).
std::uint64_t sweep_digest(const SweepConfig& config, AngleSet angle_set, const SweepPlan& plan,
                           std::uint64_t hash);

}  // namespace graspd
