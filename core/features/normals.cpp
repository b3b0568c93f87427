// normals.cpp — PCA normals over k-nearest or radius neighbourhoods.
#include "core/features/normals.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <vector>

#include "core/common/parallel.h"
#include "core/search/knn_index.h"
#include "core/search/radius_grid.h"

namespace graspd {
namespace {

// Least-squares plane normal of the given neighbours, or nullopt when they span no plane.
std::optional<Eigen::Vector3f> plane_normal(const Eigen::Matrix3Xf& points,
                                            const std::vector<std::uint32_t>& neighbours) {
  if (neighbours.size() < 3) return std::nullopt;
  // Double precision: float covariances of millimetre-scale patches lose the small eigenvalue.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const std::uint32_t j : neighbours) mean += points.col(j).cast<double>();
  mean /= static_cast<double>(neighbours.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const std::uint32_t j : neighbours) {
    const Eigen::Vector3d d = points.col(j).cast<double>() - mean;
    cov.noalias() += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
  solver.computeDirect(cov);
  const Eigen::Vector3d eigenvalues = solver.eigenvalues();  // ascending
  // The middle eigenvalue must be clearly above zero: otherwise the points lie on a line.
  if (!(eigenvalues[1] > 1e-12 * std::max(1.0, eigenvalues[2])) || !(eigenvalues[2] > 0.0))
    return std::nullopt;
  const Eigen::Vector3d normal = solver.eigenvectors().col(0).normalized();
  if (!normal.allFinite()) return std::nullopt;
  return normal.cast<float>();
}

}  // namespace

void estimate_normals(PointCloud& cloud, const NormalParams& params, int threads,
                      NormalReport* report) {
  if (cloud.empty()) throw std::invalid_argument("normals: the cloud is empty");
  const bool use_radius = params.radius_m != 0.0f;
  if (use_radius && !(params.radius_m > 0.0f && std::isfinite(params.radius_m)))
    throw std::invalid_argument("normals: the radius must be a positive number of metres");
  if (!use_radius && params.k_neighbours < 3)
    throw std::invalid_argument("normals: k must be at least 3 (got " +
                                std::to_string(params.k_neighbours) + ")");

  NormalOrientation orientation = params.orientation;
  if (orientation == NormalOrientation::automatic)
    orientation =
        cloud.sensor_origin ? NormalOrientation::toward_sensor : NormalOrientation::outward;
  if (orientation == NormalOrientation::toward_sensor && !cloud.sensor_origin)
    throw std::invalid_argument("normals: orientation toward the sensor needs a sensor origin");
  const Eigen::Vector3f centroid = cloud.points.rowwise().mean();
  const Eigen::Vector3f sensor = cloud.sensor_origin.value_or(Eigen::Vector3f::Zero());

  std::optional<RadiusGrid> grid;
  std::optional<KnnIndex> knn;
  if (use_radius)
    grid.emplace(cloud.points, params.radius_m);
  else
    knn.emplace(cloud.points);

  const auto n = static_cast<std::int64_t>(cloud.size());
  cloud.normals.resize(3, n);
  std::size_t degenerate = 0;
#pragma omp parallel num_threads(resolve_thread_count(threads)) reduction(+ : degenerate)
  {
    std::vector<std::uint32_t> neighbours;
    std::vector<float> squared_distances;
#pragma omp for schedule(dynamic, 1024)
    for (std::int64_t i = 0; i < n; ++i) {
      const Eigen::Vector3f p = cloud.points.col(i);
      neighbours.clear();
      if (use_radius)
        grid->radius_search(cloud.points, p, params.radius_m, neighbours);
      else
        knn->knn_search(p, params.k_neighbours, neighbours, squared_distances);
      // The direction the normal must face: toward the sensor, or away from the centroid.
      Eigen::Vector3f facing = orientation == NormalOrientation::toward_sensor
                                   ? Eigen::Vector3f(sensor - p)
                                   : Eigen::Vector3f(p - centroid);
      if (!(facing.squaredNorm() > 0.0f)) facing = Eigen::Vector3f::UnitZ();
      facing.normalize();
      Eigen::Vector3f normal = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
      if (const auto fitted = plane_normal(cloud.points, neighbours)) {
        normal = *fitted;
        if (normal.dot(facing) < 0.0f) normal = -normal;
      } else {
        ++degenerate;
      }
      cloud.normals.col(i) = normal;
    }
  }
  if (report) report->degenerate = degenerate;
}

}  // namespace graspd
