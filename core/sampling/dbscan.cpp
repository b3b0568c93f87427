// dbscan.cpp — see dbscan.h.
#include "core/sampling/dbscan.h"

#include <cmath>
#include <stdexcept>

#include "core/search/radius_grid.h"

namespace graspd {

std::vector<int> dbscan(const Eigen::Matrix3Xf& points, float eps_m, int min_points) {
  if (!(eps_m > 0.0f) || !std::isfinite(eps_m) || min_points < 1)
    throw std::invalid_argument("DBSCAN: eps must be positive and min_points at least 1");
  const auto n = static_cast<std::size_t>(points.cols());
  std::vector<int> label(n, kDbscanNoise);
  if (n == 0) return label;
  const RadiusGrid grid(points, eps_m);
  std::vector<char> visited(n, 0);
  std::vector<std::uint32_t> neighbours, frontier;
  int clusters = 0;
  for (std::size_t seed = 0; seed < n; ++seed) {
    if (visited[seed]) continue;
    visited[seed] = 1;
    neighbours.clear();
    grid.radius_search(points, points.col(static_cast<Eigen::Index>(seed)), eps_m, neighbours);
    if (neighbours.size() < static_cast<std::size_t>(min_points)) continue;  // noise for now
    const int cluster = clusters++;
    label[seed] = cluster;
    frontier.clear();
    // Every neighbour of a core point joins the cluster; unvisited ones are expanded in turn.
    auto absorb = [&] {
      for (const std::uint32_t r : neighbours) {
        if (label[r] == kDbscanNoise) label[r] = cluster;
        if (!visited[r]) {
          visited[r] = 1;
          frontier.push_back(r);
        }
      }
    };
    absorb();
    for (std::size_t f = 0; f < frontier.size(); ++f) {
      const std::uint32_t q = frontier[f];
      neighbours.clear();
      grid.radius_search(points, points.col(q), eps_m, neighbours);
      if (neighbours.size() >= static_cast<std::size_t>(min_points)) absorb();
    }
  }
  return label;
}

}  // namespace graspd
