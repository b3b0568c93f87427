// dch.cpp — the DCH engine: neighbourhood gathering, band membership and statistics.
//
// Speed comes from the layout, not from approximations: queries are grouped by the grid cell
// of their point; for each cell the 3 × 3 × 3 block of neighbouring cells is copied once into
// structure-of-arrays buffers and reused for every query point in the cell; per point the
// band-independent quantities (tangent coordinates, normal projections, the unsigned angle) are
// computed once and reused for every band and every roll angle of that point.
#include "core/features/dch.h"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

#include "core/common/parallel.h"
#include "core/search/radius_grid.h"

namespace graspd {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kPi = 3.14159265358979323846f;
constexpr float kSignEpsilon = 1e-7f;  // |d_j·n_q| at or below this gives θ = 0 (or π)

// Positions and normals of the points of one block of grid cells, structure of arrays.
struct Block {
  std::vector<float> x, y, z, nx, ny, nz;
  void clear() {
    for (auto* v : {&x, &y, &z, &nx, &ny, &nz}) v->clear();
  }
};

// The neighbours of one target point, expressed in the target's base tangent frame.
struct Neighbourhood {
  std::vector<float> dx, dy, dz;    // q − p, cloud frame (for the LRF)
  std::vector<float> qnx, qny, qnz; // n_q
  std::vector<float> u, v;          // tangent coordinates of q − p along base e1, e2
  std::vector<float> a, b;          // n_q·e1, n_q·e2
  std::vector<float> cos_angle;     // n·n_q
  std::vector<float> angle;         // atan2(|n × n_q|, n·n_q) ∈ [0, π]
  std::vector<double> bin_sums;     // per-band accumulators, reused across descriptors
  std::vector<std::uint32_t> bin_counts;
  [[nodiscard]] std::size_t size() const { return dx.size(); }
};

void gather_block(const RadiusGrid& grid, const PointCloud& cloud, std::uint32_t cell,
                  Block& block) {
  block.clear();
  std::array<std::uint32_t, 27> cells{};
  const int count = grid.neighbour_cells(cell, cells);
  const auto& order = grid.point_order();
  for (int c = 0; c < count; ++c) {
    const auto& range = grid.cells()[cells[static_cast<std::size_t>(c)]];
    for (std::uint32_t k = range.begin; k < range.end; ++k) {
      const auto i = static_cast<Eigen::Index>(order[k]);
      block.x.push_back(cloud.points(0, i));
      block.y.push_back(cloud.points(1, i));
      block.z.push_back(cloud.points(2, i));
      block.nx.push_back(cloud.normals(0, i));
      block.ny.push_back(cloud.normals(1, i));
      block.nz.push_back(cloud.normals(2, i));
    }
  }
}

void collect_neighbours(const Block& block, const Eigen::Vector3f& p, float radius_sq,
                        Neighbourhood& nb) {
  for (auto* v : {&nb.dx, &nb.dy, &nb.dz, &nb.qnx, &nb.qny, &nb.qnz}) v->clear();
  const std::size_t m = block.x.size();
  for (std::size_t k = 0; k < m; ++k) {
    const float dx = block.x[k] - p.x(), dy = block.y[k] - p.y(), dz = block.z[k] - p.z();
    if (dx * dx + dy * dy + dz * dz < radius_sq) {
      nb.dx.push_back(dx);
      nb.dy.push_back(dy);
      nb.dz.push_back(dz);
      nb.qnx.push_back(block.nx[k]);
      nb.qny.push_back(block.ny[k]);
      nb.qnz.push_back(block.nz[k]);
    }
  }
}

void project_neighbours(const Eigen::Vector3f& n, const TangentFrame& base, Neighbourhood& nb) {
  const std::size_t m = nb.size();
  for (auto* v : {&nb.u, &nb.v, &nb.a, &nb.b, &nb.cos_angle, &nb.angle}) v->resize(m);
  const Eigen::Vector3f& e1 = base.e1;
  const Eigen::Vector3f& e2 = base.e2;
  for (std::size_t k = 0; k < m; ++k) {
    const float dx = nb.dx[k], dy = nb.dy[k], dz = nb.dz[k];
    const float qx = nb.qnx[k], qy = nb.qny[k], qz = nb.qnz[k];
    nb.u[k] = e1.x() * dx + e1.y() * dy + e1.z() * dz;
    nb.v[k] = e2.x() * dx + e2.y() * dy + e2.z() * dz;
    nb.a[k] = e1.x() * qx + e1.y() * qy + e1.z() * qz;
    nb.b[k] = e2.x() * qx + e2.y() * qy + e2.z() * qz;
    const float c = n.x() * qx + n.y() * qy + n.z() * qz;
    const float cx = n.y() * qz - n.z() * qy;
    const float cy = n.z() * qx - n.x() * qz;
    const float cz = n.x() * qy - n.y() * qx;
    nb.cos_angle[k] = c;
    nb.angle[k] = std::atan2(std::sqrt(cx * cx + cy * cy + cz * cz), c);
  }
}

// Signed angle of neighbour k for a band whose outward direction has normal projection `dn`.
inline float signed_angle(const Neighbourhood& nb, std::size_t k, float dn) {
  if (std::fabs(dn) <= kSignEpsilon) return nb.cos_angle[k] < 0.0f ? kPi : 0.0f;
  return dn > 0.0f ? nb.angle[k] : -nb.angle[k];
}

// Writes one descriptor; band j points along angle `offset_rad + j·Δ` in the base frame.
void fill_descriptor(Neighbourhood& nb, const DchParams& params, double offset_rad, float* out) {
  const bool half_line = params.band_shape == BandShape::half_line;
  const double delta = (half_line ? 2.0 * M_PI : M_PI) / params.band_count;
  const auto half_width = static_cast<float>(params.band_half_width_m);
  const std::size_t m = nb.size();
  const bool histogram = params.statistic == DchStatistic::histogram;
  const int per_band = histogram ? dch_bin_count(params) : params.distance_bins;
  const double slice_m = params.radius_m / params.distance_bins;

  std::vector<double>& sums = nb.bin_sums;
  std::vector<std::uint32_t>& counts = nb.bin_counts;
  sums.resize(static_cast<std::size_t>(per_band));
  counts.resize(static_cast<std::size_t>(per_band));
  for (int j = 0; j < params.band_count; ++j) {
    const double phi = offset_rad + j * delta;
    const auto cj = static_cast<float>(std::cos(phi));
    const auto sj = static_cast<float>(std::sin(phi));
    std::fill(counts.begin(), counts.end(), 0u);
    std::fill(sums.begin(), sums.end(), 0.0);
    std::uint32_t members = 0;
    for (std::size_t k = 0; k < m; ++k) {
      const float perpendicular = cj * nb.v[k] - sj * nb.u[k];
      if (std::fabs(perpendicular) > half_width) continue;
      const float forward = cj * nb.u[k] + sj * nb.v[k];
      if (half_line && forward < 0.0f) continue;
      float dn = cj * nb.a[k] + sj * nb.b[k];
      if (forward < 0.0f) dn = -dn;  // full-line band: outward is the half q lies on
      const float theta = signed_angle(nb, k, dn);
      int bin;
      if (histogram) {
        const double t = (double(theta) - params.angle_min_rad) / params.bin_width_rad;
        bin = params.truncate_toward_zero ? static_cast<int>(t) : static_cast<int>(std::floor(t));
      } else {
        bin = static_cast<int>(double(std::fabs(forward)) / slice_m);
      }
      if (bin < 0 || bin >= per_band) continue;
      ++counts[static_cast<std::size_t>(bin)];
      sums[static_cast<std::size_t>(bin)] += theta;
      ++members;
    }
    float* band = out + static_cast<std::ptrdiff_t>(j) * per_band;
    for (int b = 0; b < per_band; ++b) {
      const auto idx = static_cast<std::size_t>(b);
      if (histogram)
        band[b] = params.normalize_bands && members > 0
                      ? static_cast<float>(double(counts[idx]) / double(members))
                      : static_cast<float>(counts[idx]);
      else
        band[b] = counts[idx] > 0 ? static_cast<float>(sums[idx] / counts[idx])
                                  : params.empty_bin_value;
    }
  }
}

void validate_inputs(const PointCloud& cloud, std::span<const DescriptorQuery> queries,
                     const DchParams& params) {
  validate(params);
  if (cloud.empty()) throw std::invalid_argument("DCH: the cloud is empty");
  if (!cloud.has_normals())
    throw std::invalid_argument("DCH: the cloud has no normals (estimate them first)");
  if (const std::size_t bad = count_invalid_normals(cloud); bad > 0)
    throw std::invalid_argument("DCH: " + std::to_string(bad) +
                                " points have NaN, infinite or non-unit normals");
  for (std::size_t q = 0; q < queries.size(); ++q) {
    const DescriptorQuery& query = queries[q];
    if (query.point >= cloud.size())
      throw std::invalid_argument("DCH: query " + std::to_string(q) + " names point " +
                                  std::to_string(query.point) + " of a cloud of " +
                                  std::to_string(cloud.size()));
    if (!std::isfinite(query.angle_rad))
      throw std::invalid_argument("DCH: query " + std::to_string(q) + " has a non-finite angle");
    if (params.frame.kind == FrameKind::effector &&
        (!query.effector_axis.allFinite() || !(query.effector_axis.norm() > 0.0f)))
      throw std::invalid_argument("DCH: query " + std::to_string(q) +
                                  " needs a finite, non-zero effector axis for the effector frame");
  }
}

}  // namespace

DescriptorSet compute_dch(const PointCloud& cloud, std::span<const DescriptorQuery> queries,
                          const DchParams& params, const ComputeOptions& options) {
  validate_inputs(cloud, queries, params);
  const int dim = dch_length(params);
  DescriptorSet result;
  result.values.setConstant(dim, static_cast<Eigen::Index>(queries.size()), kNaN);
  result.status.assign(queries.size(), DescriptorStatus::ok);
  if (queries.empty()) return result;

  const auto radius = static_cast<float>(params.radius_m);
  const float radius_sq = radius * radius;
  const RadiusGrid grid(cloud.points, radius);

  // Queries ordered by (cell, point, position): a cell's queries form one contiguous group.
  std::vector<std::uint32_t> order(queries.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t l, std::uint32_t r) {
    const auto cl = grid.cell_of_point(queries[l].point), cr = grid.cell_of_point(queries[r].point);
    if (cl != cr) return cl < cr;
    if (queries[l].point != queries[r].point) return queries[l].point < queries[r].point;
    return l < r;
  });
  std::vector<std::size_t> group_begin;
  for (std::size_t k = 0; k < order.size(); ++k)
    if (k == 0 || grid.cell_of_point(queries[order[k]].point) !=
                      grid.cell_of_point(queries[order[k - 1]].point))
      group_begin.push_back(k);
  group_begin.push_back(order.size());
  const auto groups = static_cast<std::int64_t>(group_begin.size() - 1);

  std::atomic<std::size_t> done{0};
#pragma omp parallel num_threads(resolve_thread_count(options.threads))
  {
    Block block;
    Neighbourhood nb;
#pragma omp for schedule(dynamic, 4)
    for (std::int64_t g = 0; g < groups; ++g) {
      const std::size_t first = group_begin[static_cast<std::size_t>(g)];
      const std::size_t last = group_begin[static_cast<std::size_t>(g) + 1];
      gather_block(grid, cloud, grid.cell_of_point(queries[order[first]].point), block);
      for (std::size_t k = first; k < last;) {
        const std::uint32_t point = queries[order[k]].point;
        std::size_t point_end = k;
        while (point_end < last && queries[order[point_end]].point == point) ++point_end;

        const Eigen::Vector3f p = cloud.points.col(point);
        const Eigen::Vector3f n = cloud.normals.col(point);
        collect_neighbours(block, p, radius_sq, nb);
        TangentFrame base{};
        DescriptorStatus point_status = DescriptorStatus::ok;
        switch (params.frame.kind) {
          case FrameKind::global:
            point_status = tangent_frame(n, params.frame.global_axis, base);
            break;
          case FrameKind::lrf: {
            Eigen::Vector3f axis;
            point_status = lrf_axis(nb.dx, nb.dy, nb.dz, radius, params.frame, axis);
            if (point_status == DescriptorStatus::ok) point_status = tangent_frame(n, axis, base);
            break;
          }
          case FrameKind::effector:
            base = arbitrary_tangent_frame(n);
            break;
        }
        if (point_status == DescriptorStatus::ok) project_neighbours(n, base, nb);
        for (; k < point_end; ++k) {
          const std::uint32_t q = order[k];
          if (point_status != DescriptorStatus::ok) {
            result.status[q] = point_status;
            continue;
          }
          double offset = queries[q].angle_rad;
          if (params.frame.kind == FrameKind::effector) {
            TangentFrame effector{};
            if (tangent_frame(n, queries[q].effector_axis, effector) != DescriptorStatus::ok) {
              result.status[q] = DescriptorStatus::degenerate_frame;
              continue;
            }
            offset += std::atan2(double(effector.e1.dot(base.e2)), double(effector.e1.dot(base.e1)));
          }
          fill_descriptor(nb, params, offset, result.values.col(q).data());
        }
      }
      const std::size_t now = done.fetch_add(last - first) + (last - first);
      if (options.progress && omp_get_thread_num() == 0) options.progress(now, queries.size());
    }
  }
  if (options.progress) options.progress(queries.size(), queries.size());
  return result;
}

}  // namespace graspd
