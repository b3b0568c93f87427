// dch.cpp — the DCH engine: validation, grouping the queries by grid cell, and the parallel
// loop over cells (the inner loops are in dch_kernel.cpp).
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
#include <stdexcept>
#include <string>

#include "core/common/huge_pages.h"
#include "core/common/parallel.h"
#include "core/features/dch_kernel.h"
#include "core/search/radius_grid.h"

namespace graspd {
namespace {

using namespace dch_kernel;
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

void validate_cloud(const PointCloud& cloud, const DchParams& params) {
  validate(params);
  if (cloud.empty()) throw std::invalid_argument("DCH: the cloud is empty");
  if (!cloud.has_normals())
    throw std::invalid_argument("DCH: the cloud has no normals (estimate them first)");
  if (const auto first = first_invalid_normal(cloud))
    throw std::invalid_argument(invalid_normals_message("DCH", cloud, *first));
}

void validate_queries(const PointCloud& cloud, std::span<const DescriptorQuery> queries,
                      const DchParams& params) {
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

// The tangent frame the point's descriptor is measured in (before any roll), from the point's
// normal and, for the LRF, its neighbours.
DescriptorStatus point_frame(const Eigen::Vector3f& n, const Neighbourhood& nb, float radius,
                             const FrameParams& frame, TangentFrame& base) {
  switch (frame.kind) {
    case FrameKind::global:
      return tangent_frame(n, frame.global_axis, base);
    case FrameKind::lrf: {
      Eigen::Vector3f axis;
      const DescriptorStatus status =
          lrf_axis(std::span(nb.dx.data(), nb.size), std::span(nb.dy.data(), nb.size),
                   std::span(nb.dz.data(), nb.size), radius, frame, axis);
      return status == DescriptorStatus::ok ? tangent_frame(n, axis, base) : status;
    }
    case FrameKind::effector:
      base = arbitrary_tangent_frame(n);
      return DescriptorStatus::ok;
  }
  return DescriptorStatus::degenerate_frame;
}

}  // namespace

DchEngine::DchEngine(const PointCloud& cloud, const DchParams& params)
    : cloud_(cloud),
      params_((validate_cloud(cloud, params), params)),
      grid_(std::make_unique<RadiusGrid>(cloud.points, static_cast<float>(params.radius_m))) {}

DchEngine::~DchEngine() = default;

namespace {

// Queries grouped by the grid cell of their point (a stable counting sort, so a point's
// queries stay in their given order): each group shares one gathered block of cells. Group c
// is order[group_begin[c] .. group_begin[c + 1]).
void group_by_cell(const RadiusGrid& grid, std::span<const DescriptorQuery> queries,
                   std::vector<std::size_t>& group_begin, std::vector<std::uint32_t>& order) {
  const std::size_t cell_count = grid.cells().size();
  group_begin.assign(cell_count + 1, 0);
  for (const auto& q : queries) ++group_begin[grid.cell_of_point(q.point) + 1];
  for (std::size_t c = 0; c < cell_count; ++c) group_begin[c + 1] += group_begin[c];
  order.resize(queries.size());
  std::vector<std::size_t> next(group_begin.begin(), group_begin.end() - 1);
  for (std::uint32_t q = 0; q < queries.size(); ++q)
    order[next[grid.cell_of_point(queries[q].point)]++] = q;
}

}  // namespace

void DchEngine::compute(std::span<const DescriptorQuery> queries, DescriptorSet& result,
                        const ComputeOptions& options) const {
  validate_queries(cloud_, queries, params_);
  const PointCloud& cloud = cloud_;
  const DchParams& params = params_;
  const RadiusGrid& grid = *grid_;
  const int dim = dch_length(params);
  // Left uninitialised: every column is written exactly once below, by the thread that computes
  // it, so the 4·dim·n bytes are first touched in parallel rather than zero-filled serially.
  if (result.values.rows() != dim ||
      result.values.cols() != static_cast<Eigen::Index>(queries.size())) {
    result.values.resize(dim, static_cast<Eigen::Index>(queries.size()));
    advise_huge_pages(result.values.data(),
                      sizeof(float) * static_cast<std::size_t>(result.values.size()));
  }
  result.status.assign(queries.size(), DescriptorStatus::ok);
  if (queries.empty()) return;

  const auto radius = static_cast<float>(params.radius_m);
  const float radius_sq = radius * radius;

  std::vector<std::size_t> group_begin;
  std::vector<std::uint32_t> order;
  group_by_cell(grid, queries, group_begin, order);
  const auto groups = static_cast<std::int64_t>(grid.cells().size());

  std::atomic<std::size_t> done{0};
#pragma omp parallel num_threads(resolve_thread_count(options.threads))
  {
    Block block;
    Neighbourhood nb;
#pragma omp for schedule(dynamic, 4)
    for (std::int64_t g = 0; g < groups; ++g) {
      const std::size_t first = group_begin[static_cast<std::size_t>(g)];
      const std::size_t last = group_begin[static_cast<std::size_t>(g) + 1];
      if (first == last) continue;
      gather_block(grid, cloud, static_cast<std::uint32_t>(g), block);
      for (std::size_t k = first; k < last;) {
        const std::uint32_t point = queries[order[k]].point;
        std::size_t point_end = k;
        while (point_end < last && queries[order[point_end]].point == point) ++point_end;

        const Eigen::Vector3f p = cloud.points.col(point);
        const Eigen::Vector3f n = cloud.normals.col(point);
        TangentFrame base{};
        DescriptorStatus point_status = DescriptorStatus::ok;
        if (normal_is_missing(n.data())) {
          point_status = DescriptorStatus::invalid_normal;
        } else {
          collect_neighbours(block, p, radius_sq, nb);
          point_status = point_frame(n, nb, radius, params.frame, base);
        }
        if (point_status == DescriptorStatus::ok) {
          project_neighbours(n, base, nb);
          prepare_statistic(nb, params);
        }
        for (; k < point_end; ++k) {
          const std::uint32_t q = order[k];
          float* column = result.values.col(q).data();
          if (point_status != DescriptorStatus::ok) {
            result.status[q] = point_status;
            std::fill(column, column + dim, kNaN);
            continue;
          }
          double offset = queries[q].angle_rad;
          if (params.frame.kind == FrameKind::effector) {
            TangentFrame effector{};
            if (tangent_frame(n, queries[q].effector_axis, effector) != DescriptorStatus::ok) {
              result.status[q] = DescriptorStatus::degenerate_frame;
              std::fill(column, column + dim, kNaN);
              continue;
            }
            offset +=
                std::atan2(double(effector.e1.dot(base.e2)), double(effector.e1.dot(base.e1)));
          }
          fill_descriptor(nb, params, offset, column);
        }
      }
      const std::size_t now = done.fetch_add(last - first) + (last - first);
      if (options.progress && omp_get_thread_num() == 0) options.progress(now, queries.size());
    }
  }
  if (options.progress) options.progress(queries.size(), queries.size());
}

DescriptorSet compute_dch(const PointCloud& cloud, std::span<const DescriptorQuery> queries,
                          const DchParams& params, const ComputeOptions& options) {
  DescriptorSet result;
  DchEngine(cloud, params).compute(queries, result, options);
  return result;
}

}  // namespace graspd
