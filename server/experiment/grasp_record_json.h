// grasp_record_json.h — one grasp attempt as JSON, the same shape in `graspd sweep` JSONL files
// and in the server's job results: what was tried (object, pose, point, roll), what happened
// (outcome, reason, depth reached, width across the fingers), and everything needed to
// reproduce it: every physics parameter (physics_fields(), by name), the seed, the noise
// setting, the object set, the sampler, the attempt's index in its sweep and the graspd version.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "physics/simulation/grasp_attempt.h"
#include "physics/sweeps/sweep.h"

namespace graspd {

// Where an attempt sits in its sweep, and the sweep-wide settings it ran under.
struct RecordContext {
  std::size_t attempt = 0;  // index in plan order (the order of --out files and job results)
  int pose_index = 0;
  std::string pose_name;
  AngleSet angle_set = AngleSet::four;
  std::uint64_t seed = 1;
  bool noise = false;
  std::string object_set = "custom";
  std::string sampler = "kmeans";
};

// The context of the attempt numbered `attempt` over its whole run, planned on `pose` by a sweep
// of `config` with the roll set named `angle_set`.
RecordContext sweep_record_context(const SweepConfig& config, AngleSet angle_set,
                                   const PlannedPose& pose, std::size_t attempt);

nlohmann::json to_json(const GraspRecord& record, const RecordContext& context);

// A record's outcome and reason, strictly: std::invalid_argument when either is missing, not a
// string, or not a name to_json writes.
std::pair<GraspOutcome, GraspReason> outcome_of(const nlohmann::json& record);

// The record's own fields back from to_json's shape (its `physics` is left at the defaults: the
// caller compares physics_json). Throws nlohmann::json::exception on a missing or ill-typed
// field and std::invalid_argument on an unknown outcome, reason or approach stop.
GraspRecord record_from_json(const nlohmann::json& json);

// The physics parameters as {name: value}, every row of physics_fields() (flags as booleans,
// the success model by name).
nlohmann::json physics_json(const PhysicsParams& params);

}  // namespace graspd
