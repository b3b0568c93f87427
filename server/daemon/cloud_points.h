// cloud_points.h — which cloud points a request names: the one rule that descriptor.compute and
// grasp.plan share, so a point index means the same point in both.
//
// A request gives exactly one of `points` (original file or pixel indices, as the cloud was
// submitted or captured: dropped points keep their numbers), `coordinates` (x,y,z triples in
// metres, each meaning the nearest cloud point) or `all_points: true` (every stored point, in
// order). The result is column positions in the stored cloud. Bad selections throw the protocol's
// invalid-params error naming the offending entry. Pure function; safe from any thread.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <vector>

#include "core/geometry/point_cloud.h"

namespace graspd::server {

std::vector<std::uint32_t> resolve_points(const PointCloud& cloud, const nlohmann::json& params);

}  // namespace graspd::server
