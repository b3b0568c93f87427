// records_file.h — a run's records file (JSON lines, one grasp record each, in attempt order):
// written as the attempts finish, and read back against the plans that made it.
//
// RecordsWriter takes records in any order (threads finish them so) and writes each once every
// earlier one is written, keeping a digest of the bytes for a shard's manifest
// (shard_records.h). Of a shard it expects exactly the shard's attempts. Not thread-safe: call
// it from run_sweep's serialised on_record.
//
// read_planned_records reads a records file (a whole run's, such as `graspd merge` writes) for
// the plans of a run, checking record by record that it is the planned attempt under the same
// settings: records of another configuration, graspd build or object files are refused, naming
// the first difference; of the physics, every parameter that differs, with the flags that plan
// as the records were run.
#pragma once

#include <cstdint>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "physics/sweeps/sweep_shard.h"
#include "server/experiment/grasp_record_json.h"

namespace graspd {

class RecordsWriter {
 public:
  // Truncates `path`; throws std::runtime_error when it cannot be opened.
  explicit RecordsWriter(const std::string& path, SweepShard shard = {});
  // The record of attempt `attempt` (numbered over the run), shard.holds(attempt).
  void add(std::size_t attempt, const std::string& json_line);
  // Closes the file; throws std::runtime_error when a write failed or records are still held
  // back for an earlier one that never came.
  void finish();
  std::size_t written() const { return written_; }
  std::uint64_t digest() const { return digest_; }  // fnv1a of the bytes written

 private:
  std::string path_;
  SweepShard shard_;
  std::ofstream file_;
  std::map<std::size_t, std::string> pending_;
  std::size_t next_ = 0;
  std::size_t written_ = 0;
  std::uint64_t digest_;
};

// What a run was: its angle sets' plans with the configuration each was planned from.
struct PlannedSet {
  const SweepConfig* config = nullptr;
  AngleSet angle_set = AngleSet::four;
  const SweepPlan* plan = nullptr;
};

// A record that is not the planned attempt's: what() names the first difference, or every
// physics parameter that differs; `stated_physics` holds those parameters as the record states
// them (empty for other differences, and when a parameter is missing from the record), the
// overrides that would plan as the record was run.
struct RecordMismatch : std::runtime_error {
  using std::runtime_error::runtime_error;
  nlohmann::json stated_physics = nlohmann::json::object();
};

// The record `j` read as attempt `in_set` of `set`, number `in_run` of its whole run, checked
// as read_planned_records checks each line; its physics is the plan's. `plan_physics`:
// physics_json of the plan's physics when the caller keeps it (computed otherwise). Throws
// RecordMismatch, also for a record that is not one ("not a grasp record: …"). A resumed server
// job checks its stored records with it.
GraspRecord planned_record_from_json(const nlohmann::json& j, const PlannedSet& set,
                                     std::size_t in_set, std::size_t in_run,
                                     const nlohmann::json* plan_physics = nullptr);

// One record per planned attempt, in the plans' order; their physics is the plan's. Throws
// std::runtime_error naming the file, the line and the difference.
std::vector<std::vector<GraspRecord>> read_planned_records(const std::string& path,
                                                           const std::vector<PlannedSet>& sets);

}  // namespace graspd
