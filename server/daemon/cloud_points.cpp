// cloud_points.cpp — resolve_points (cloud_points.h): request point selections to cloud columns.
#include "server/daemon/cloud_points.h"

#include <numeric>

#include "core/search/knn_index.h"
#include "server/daemon/service_error.h"

namespace graspd::server {

using nlohmann::json;

std::vector<std::uint32_t> resolve_points(const PointCloud& cloud, const json& p) {
  const bool all = p.value("all_points", false);
  if (int(p.contains("points")) + int(p.contains("coordinates")) + int(all) != 1)
    refuse_params(
        "give one of 'points' (indices), 'coordinates' (x,y,z triples) or 'all_points': true");
  std::vector<std::uint32_t> columns;
  if (all) {
    columns.resize(cloud.size());
    std::iota(columns.begin(), columns.end(), 0u);
    return columns;
  }
  if (p.contains("points")) {
    for (const json& v : p["points"]) {
      const std::int64_t original = v.get<std::int64_t>();
      const auto column = original < 0 || original > UINT32_MAX
                              ? std::nullopt
                              : find_by_original_index(cloud, static_cast<std::uint32_t>(original));
      if (!column)
        refuse_params("point " + v.dump() + " is not in the cloud (" +
                      std::to_string(cloud.size()) + " valid points)");
      columns.push_back(static_cast<std::uint32_t>(*column));
    }
    return columns;
  }
  const json& c = p["coordinates"];
  if (c.size() % 3 != 0) refuse_params("'coordinates' needs x,y,z triples");
  const KnnIndex index(cloud.points);
  std::vector<std::uint32_t> found;
  std::vector<float> distances;
  for (std::size_t i = 0; i < c.size(); i += 3) {
    const Eigen::Vector3f at(c[i].get<float>(), c[i + 1].get<float>(), c[i + 2].get<float>());
    if (!at.allFinite())
      refuse_params("'coordinates' entry " + std::to_string(i / 3) +
                    " is not a finite position in metres");
    index.knn_search(at, 1, found, distances);
    if (found.empty())
      refuse_params("no cloud point near 'coordinates' entry " + std::to_string(i / 3));
    columns.push_back(found[0]);
  }
  return columns;
}

}  // namespace graspd::server
