// pcl_baselines.cpp — SHOT, Spin Images and FPFH through PCL: the body of the graspd_pcl
// plug-in module (PCL types stay in this file). Loading PCL's shared libraries costs ~60 ms of
// relocations at every process start (they are linked with BIND_NOW), so graspd loads this
// module only when a baseline is first asked for (baselines.cpp). Each method runs once per
// distinct query point, on the cloud's points with known normals as search surface, with one
// k-d tree built up front and shared read-only by all threads.
#include <pcl/features/fpfh_omp.h>
#include <pcl/features/shot_omp.h>
#include <pcl/features/spin_image.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/common/parallel.h"
#include "core/features/baselines.h"
#include "core/features/pcl_baseline_table.h"

namespace graspd {
namespace {

using Xyz = pcl::PointCloud<pcl::PointXYZ>;
using Normals = pcl::PointCloud<pcl::Normal>;
using SpinHistogram = pcl::Histogram<153>;

constexpr std::size_t kNoColumn = std::numeric_limits<std::size_t>::max();

// The search surface is the cloud's points with a known normal (as in the DCH engine, a point
// whose normal is NaN is nobody's neighbour); queries index it through `column_of`.
struct PclInput {
  Xyz::Ptr points{new Xyz};
  Normals::Ptr normals{new Normals};
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree{new pcl::search::KdTree<pcl::PointXYZ>};
  std::vector<int> unique_points;  // distinct query points with a normal, ascending surface index
  std::vector<std::size_t> column_of;  // query → column in the unique-point results, or kNoColumn
};

PclInput prepare(const PointCloud& cloud, std::span<const DescriptorQuery> queries,
                 const BaselineParams& params, const char* method) {
  const std::string prefix = std::string(method) + ": ";
  if (!(params.radius_m > 0.0) || !std::isfinite(params.radius_m))
    throw std::invalid_argument(prefix + "radius must be a positive number of metres");
  if (cloud.empty()) throw std::invalid_argument(prefix + "the cloud is empty");
  if (!cloud.has_normals())
    throw std::invalid_argument(prefix + "the cloud has no normals (estimate them first)");
  if (const auto first = first_invalid_normal(cloud))
    throw std::invalid_argument(invalid_normals_message(method, cloud, *first));
  for (std::size_t q = 0; q < queries.size(); ++q)
    if (queries[q].point >= cloud.size())
      throw std::invalid_argument(prefix + "query " + std::to_string(q) + " names point " +
                                  std::to_string(queries[q].point) + " of a cloud of " +
                                  std::to_string(cloud.size()));
  PclInput in;
  std::vector<int> surface_index(cloud.size(), -1);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const auto c = static_cast<Eigen::Index>(i);
    if (normal_is_missing(cloud.normals.col(c).data())) continue;
    surface_index[i] = static_cast<int>(in.points->size());
    pcl::PointXYZ point;
    point.getVector3fMap() = cloud.points.col(c);
    pcl::Normal normal;
    normal.getNormalVector3fMap() = cloud.normals.col(c);
    normal.curvature = 0.0f;
    in.points->push_back(point);
    in.normals->push_back(normal);
  }
  for (const auto& q : queries)
    if (surface_index[q.point] >= 0) in.unique_points.push_back(surface_index[q.point]);
  std::sort(in.unique_points.begin(), in.unique_points.end());
  in.unique_points.erase(std::unique(in.unique_points.begin(), in.unique_points.end()),
                         in.unique_points.end());
  for (const auto& q : queries) {
    if (surface_index[q.point] < 0) {
      in.column_of.push_back(kNoColumn);
      continue;
    }
    const auto it =
        std::lower_bound(in.unique_points.begin(), in.unique_points.end(), surface_index[q.point]);
    in.column_of.push_back(static_cast<std::size_t>(it - in.unique_points.begin()));
  }
  if (in.points->empty()) return in;  // every normal unknown: every query is invalid_normal
  in.tree->setInputCloud(in.points);  // built once, shared read-only
  return in;
}

// Copies per-point PCL results (as float arrays of `dim`) into one column per query.
template <class GetValues>
DescriptorSet scatter(const PclInput& in, int dim, GetValues values_of_unique) {
  DescriptorSet out;
  const std::size_t queries = in.column_of.size();
  out.values.resize(dim, static_cast<Eigen::Index>(queries));
  out.status.assign(queries, DescriptorStatus::ok);
  for (std::size_t q = 0; q < queries; ++q) {
    if (in.column_of[q] == kNoColumn) {
      out.values.col(static_cast<Eigen::Index>(q))
          .setConstant(std::numeric_limits<float>::quiet_NaN());
      out.status[q] = DescriptorStatus::invalid_normal;
      continue;
    }
    const float* v = values_of_unique(in.column_of[q]);
    bool finite = true;
    for (int d = 0; d < dim; ++d) finite = finite && std::isfinite(v[d]);
    if (finite)
      out.values.col(static_cast<Eigen::Index>(q)) = Eigen::Map<const Eigen::VectorXf>(v, dim);
    else {
      out.values.col(static_cast<Eigen::Index>(q))
          .setConstant(std::numeric_limits<float>::quiet_NaN());
      out.status[q] = DescriptorStatus::invalid_result;
    }
  }
  return out;
}

pcl::IndicesPtr indices_of(const std::vector<int>& points) {
  return pcl::IndicesPtr(new pcl::Indices(points.begin(), points.end()));
}

}  // namespace

namespace {

// SHOT and FPFH: PCL's OpenMP estimators, configured identically.
template <class Estimator, class Output>
void run_omp_estimator(const PclInput& in, const BaselineParams& params,
                       const ComputeOptions& options, pcl::PointCloud<Output>& out) {
  if (in.unique_points.empty()) return;
  Estimator estimator;
  estimator.setNumberOfThreads(static_cast<unsigned>(resolve_thread_count(options.threads)));
  estimator.setInputCloud(in.points);
  estimator.setInputNormals(in.normals);
  estimator.setIndices(indices_of(in.unique_points));
  estimator.setSearchMethod(in.tree);
  estimator.setRadiusSearch(params.radius_m);
  estimator.compute(out);
}

}  // namespace

namespace {

DescriptorSet compute_shot_pcl(const PointCloud& cloud, std::span<const DescriptorQuery> queries,
                               const BaselineParams& params, const ComputeOptions& options) {
  const PclInput in = prepare(cloud, queries, params, "SHOT");
  pcl::PointCloud<pcl::SHOT352> shots;
  run_omp_estimator<pcl::SHOTEstimationOMP<pcl::PointXYZ, pcl::Normal, pcl::SHOT352>>(
      in, params, options, shots);
  return scatter(in, 352, [&](std::size_t u) { return shots[u].descriptor; });
}

DescriptorSet compute_fpfh_pcl(const PointCloud& cloud, std::span<const DescriptorQuery> queries,
                               const BaselineParams& params, const ComputeOptions& options) {
  const PclInput in = prepare(cloud, queries, params, "FPFH");
  pcl::PointCloud<pcl::FPFHSignature33> fpfh;
  run_omp_estimator<pcl::FPFHEstimationOMP<pcl::PointXYZ, pcl::Normal, pcl::FPFHSignature33>>(
      in, params, options, fpfh);
  return scatter(in, 33, [&](std::size_t u) { return fpfh[u].histogram; });
}

DescriptorSet compute_spin_image_pcl(const PointCloud& cloud,
                                     std::span<const DescriptorQuery> queries,
                                     const BaselineParams& params, const ComputeOptions& options) {
  if (params.spin_image_width != 8)
    throw std::invalid_argument("Spin Images: only image width 8 (153 values) is built in");
  const PclInput in = prepare(cloud, queries, params, "Spin Images");
  // PCL has no parallel spin-image estimator: split the points into one chunk per thread,
  // each with its own estimator sharing the prebuilt tree.
  const int threads = resolve_thread_count(options.threads);
  const auto total = static_cast<std::int64_t>(in.unique_points.size());
  std::vector<pcl::PointCloud<SpinHistogram>> parts(static_cast<std::size_t>(threads));
#pragma omp parallel for num_threads(threads) schedule(static, 1)
  for (int t = 0; t < threads; ++t) {
    const std::int64_t begin = total * t / threads, end = total * (t + 1) / threads;
    if (begin == end) continue;
    pcl::SpinImageEstimation<pcl::PointXYZ, pcl::Normal, SpinHistogram> estimator(
        static_cast<unsigned>(params.spin_image_width), params.spin_support_angle_cos, 0);
    estimator.setInputCloud(in.points);
    estimator.setInputNormals(in.normals);
    estimator.setIndices(indices_of(
        std::vector<int>(in.unique_points.begin() + begin, in.unique_points.begin() + end)));
    estimator.setSearchMethod(in.tree);
    estimator.setRadiusSearch(params.radius_m);
    estimator.compute(parts[static_cast<std::size_t>(t)]);
  }
  std::vector<const float*> rows;
  for (const auto& part : parts)
    for (const auto& h : part.points) rows.push_back(h.histogram);
  return scatter(in, (params.spin_image_width + 1) * (2 * params.spin_image_width + 1),
                 [&](std::size_t u) { return rows[u]; });
}

}  // namespace

const PclBaselineTable kTable{kPclBaselineAbi, compute_shot_pcl, compute_spin_image_pcl,
                              compute_fpfh_pcl};

}  // namespace graspd

// The module's one entry point, looked up by name with dlsym.
extern "C" __attribute__((visibility("default"))) const graspd::PclBaselineTable*
graspd_pcl_baseline_table() {
  return &graspd::kTable;
}
