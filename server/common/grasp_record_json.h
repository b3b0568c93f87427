// grasp_record_json.h — one grasp attempt as JSON, the same shape in `graspd sweep` JSONL files
// and in the server's job results: outcome, reason, pose, point, roll and every physics
// parameter that can change the label.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "simulation/grasp_attempt.h"

namespace graspd {

nlohmann::json to_json(const GraspRecord& record, int pose_index,
                       const std::string& angle_set_name);

}  // namespace graspd
