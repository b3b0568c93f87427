// voxel_sampling.h — evenly spaced candidate points: one cloud point per occupied cube of a
// grid, the point nearest the mean of the cube's points (a real point with its real normal).
// What a planner scores instead of every pixel: on a 1 cm grid a can's view keeps a few
// hundred of its tens of thousands of points. Deterministic (ties go to the point listed
// first). Units: metres. Pure.
#pragma once

#include <cstdint>
#include <vector>

#include "core/geometry/point_cloud.h"

namespace graspd {

// Among the columns `among` of `cloud` (finite points), one per cube of edge spacing_m, in
// increasing column order. Throws std::invalid_argument for a spacing that is not positive.
std::vector<std::uint32_t> voxel_representatives(const PointCloud& cloud,
                                                 const std::vector<std::uint32_t>& among,
                                                 float spacing_m);

}  // namespace graspd
