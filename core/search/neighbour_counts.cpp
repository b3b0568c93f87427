// neighbour_counts.cpp — see neighbour_counts.h.
#include "core/search/neighbour_counts.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "core/common/parallel.h"
#include "core/search/radius_grid.h"

namespace graspd {

namespace {
void check_arguments(const PointCloud& cloud, float radius_m) {
  if (cloud.empty()) throw std::invalid_argument("neighbour counts: the cloud is empty");
  if (!(radius_m > 0.0f) || !std::isfinite(radius_m))
    throw std::invalid_argument("neighbour counts: the radius must be a positive number");
}
}  // namespace

NeighbourCounts count_neighbours(const PointCloud& cloud, float radius_m, std::size_t max_samples,
                                 int threads) {
  check_arguments(cloud, radius_m);
  return count_neighbours(cloud, RadiusGrid(cloud.points, radius_m), radius_m, max_samples,
                          threads);
}

NeighbourCounts count_neighbours(const PointCloud& cloud, const RadiusGrid& grid, float radius_m,
                                 std::size_t max_samples, int threads) {
  check_arguments(cloud, radius_m);
  if (radius_m > grid.cell_size_m())
    throw std::invalid_argument("neighbour counts: the radius exceeds the grid's cell size");
  if (grid.point_order().size() != cloud.size())
    throw std::invalid_argument("neighbour counts: the grid was built over another cloud");
  const std::size_t n = cloud.size();
  const std::size_t samples = std::max<std::size_t>(1, std::min(n, max_samples));
  std::vector<std::size_t> counts(samples);
#pragma omp parallel num_threads(resolve_thread_count(threads))
  {
    std::vector<std::uint32_t> neighbours;
#pragma omp for schedule(dynamic, 64)
    for (std::int64_t s = 0; s < static_cast<std::int64_t>(samples); ++s) {
      const std::size_t i = static_cast<std::size_t>(s) * n / samples;
      neighbours.clear();
      grid.radius_search(cloud.points, cloud.points.col(static_cast<Eigen::Index>(i)), radius_m,
                         neighbours);
      counts[static_cast<std::size_t>(s)] = neighbours.size();
    }
  }
  std::sort(counts.begin(), counts.end());
  NeighbourCounts out;
  out.radius_m = radius_m;
  out.sampled = samples;
  out.p5 = counts[samples * 5 / 100];
  out.median = counts[samples / 2];
  out.p95 = counts[std::min(samples - 1, samples * 95 / 100)];
  return out;
}

std::string to_string(const NeighbourCounts& counts) {
  std::ostringstream s;
  s << "neighbours within " << counts.radius_m << " m: median " << counts.median
    << " (5%–95%: " << counts.p5 << "–" << counts.p95 << ") at " << counts.sampled
    << " sampled points";
  return s.str();
}

std::string radius_scale_warning(const PointCloud& cloud, const NeighbourCounts& counts) {
  const Eigen::Vector3f extent =
      cloud.points.rowwise().maxCoeff() - cloud.points.rowwise().minCoeff();
  std::ostringstream s;
  if (counts.median < 5) {
    s << "the radius " << counts.radius_m << " m gathers a median of " << counts.median
      << " neighbours (the point included): it is small for this cloud's point spacing, and the "
         "descriptors say little";
    if (extent.maxCoeff() > 10.0f)
      s << ". The cloud spans " << extent.x() << " × " << extent.y() << " × " << extent.z()
        << " units, and graspd's lengths are metres: is the file in millimetres? (scale it by "
           "0.001)";
    return s.str();
  }
  if (cloud.size() >= 100 && counts.median * 2 > cloud.size()) {
    s << "the radius " << counts.radius_m << " m gathers a median of " << counts.median << " of "
      << cloud.size() << " points: it covers most of the cloud (which spans " << extent.x() << " × "
      << extent.y() << " × " << extent.z() << " m), so the descriptors are not local";
    return s.str();
  }
  return {};
}

}  // namespace graspd
