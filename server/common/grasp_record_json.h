// grasp_record_json.h — one grasp attempt as JSON, the same shape in `graspd sweep` JSONL files
// and in the server's job results: what was tried (object, pose, point, roll), what happened
// (outcome, reason, depth reached, width across the fingers), and everything needed to
// reproduce it: every physics parameter (physics_fields(), by name), the seed, the noise
// setting, the object set, the sampler, the attempt's index in its sweep and the graspd version.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "simulation/grasp_attempt.h"

namespace graspd {

// Where an attempt sits in its sweep, and the sweep-wide settings it ran under.
struct RecordContext {
  std::size_t attempt = 0;  // index in plan order (the order of --out files and job results)
  int pose_index = 0;
  std::string pose_name;
  std::string angle_set;
  std::uint64_t seed = 1;
  bool noise = false;
  std::string object_set = "custom";
  std::string sampler = "kmeans";
};

nlohmann::json to_json(const GraspRecord& record, const RecordContext& context);

// The physics parameters as {name: value}, every row of physics_fields() (flags as booleans,
// the success model by name).
nlohmann::json physics_json(const PhysicsParams& params);

}  // namespace graspd
