// neighbour_counts.h — how many neighbours a support radius gathers on a cloud: the check that a
// radius in metres fits the cloud's scale. A cloud stored in millimetres gathers only the point
// itself within 0.05 "metres", and every descriptor comes out flat yet `ok`; a radius wider than
// the object gathers all of it. Callers report the counts and pass on the warning.
#pragma once

#include <cstddef>
#include <string>

#include "core/geometry/point_cloud.h"

namespace graspd {

class RadiusGrid;

struct NeighbourCounts {
  float radius_m = 0.0f;
  std::size_t sampled = 0;  // points measured
  // Points within radius_m of a sampled point, itself included: 5th percentile, median, 95th.
  std::size_t p5 = 0, median = 0, p95 = 0;
};

// Counts at up to `max_samples` points spread evenly over the cloud's columns (all points when
// the cloud is smaller). Deterministic for any thread count. Throws std::invalid_argument on an
// empty cloud or a radius that is not a positive number.
NeighbourCounts count_neighbours(const PointCloud& cloud, float radius_m,
                                 std::size_t max_samples = 2000, int threads = 0);
// The same counts on a grid already built over cloud.points (as a DchEngine holds one), so a
// caller that computes descriptors next does not build the grid twice. Throws
// std::invalid_argument as above, when radius_m exceeds grid.cell_size_m() and when the grid
// holds another number of points than the cloud.
NeighbourCounts count_neighbours(const PointCloud& cloud, const RadiusGrid& grid, float radius_m,
                                 std::size_t max_samples = 2000, int threads = 0);

// "neighbours within 0.05 m: median 41 (5%–95%: 12–77) of 2000 sampled points".
std::string to_string(const NeighbourCounts& counts);

// A warning, or "" when the counts look sane: a median under 5 neighbours (the radius is small
// for the point spacing; with a hint about millimetres when the cloud spans more than 10 units)
// or a median over half of a cloud of 100 points or more (the radius covers most of it).
std::string radius_scale_warning(const PointCloud& cloud, const NeighbourCounts& counts);

}  // namespace graspd
