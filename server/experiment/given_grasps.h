// given_grasps.h — grasps a user's own planner chose, executed exactly as the closed-loop
// benchmark (benchmark.h) executes its candidates, so that any planner can be scored the same
// way: the object settles in the named resting pose, is sensed from the PR2's head with the
// benchmark's camera and normals (the same request fields give the cloud the benchmark's test
// pose had: a candidates.csv cloud_index names the same point here), and each chosen point ×
// each roll is attempted once with the experiment's protocol and success model.
//
// Points are indices into that sensed cloud, or coordinates (world frame, metres) snapped to the
// nearest sensed point; the gripper approaches along the point's estimated normal, inward.
// Deterministic for any thread count. `graspd execute` and the server's grasp.execute run it.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "physics/sweeps/sweep.h"
#include "proto/requests.h"
#include "server/experiment/grasp_record_json.h"

namespace graspd {

struct ExecutedGrasps {
  PlannedPose pose;                     // its settled pose and sensed cloud
  std::vector<std::string> pose_names;  // every pose the request could have named
  std::vector<GraspRecord> records;     // point-major: each point's rolls in turn
  std::vector<RecordContext> contexts;  // one per record (sampler "given")
};

// {object, pose, poses: every pose name, cloud_points, records: the attempt records as sweeps
// write them (grasp_record_json.h)}.
nlohmann::json executed_json(const ExecutedGrasps& executed);

// Throws std::invalid_argument naming the parameter for an unknown pose (listing the known
// ones), no points, both points and coordinates, a point index outside the cloud, coordinates
// that are not triples, or an object that cannot be loaded. `confined` (the server): the object
// must lie in objects_dir, meshes included.
ExecutedGrasps execute_grasps(const proto::ExecuteRequest& request, const std::string& objects_dir,
                              const std::string& cache_dir, int threads, bool confined = false,
                              std::vector<std::string>* notes = nullptr);

}  // namespace graspd
