// resting_poses.cpp — see resting_poses.h. Each drop runs in its own Bullet world; the rests
// are then merged one by one in drop order, which is what makes the result independent of the
// thread count.
#include "physics/simulation/resting_poses.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>

#include "core/common/parallel.h"
#include "core/geometry/angles.h"
#include "physics/objects/object_library.h"
#include "physics/simulation/object_on_support.h"

namespace graspd {
namespace {

constexpr int kYawSteps = 72;              // 5° apart: the yaws two rests are compared at
constexpr std::size_t kShapePoints = 128;  // vertices compared per rest
constexpr double kStillFor_s = 0.1;        // at rest this long counts as settled

enum class DropEnd { rest, never_settled, rolled_off };

struct Drop {
  DropEnd end = DropEnd::never_settled;
  Eigen::Matrix3f rotation = Eigen::Matrix3f::Identity();
};

void check_params(const RestingPoseParams& p) {
  auto fail = [](const std::string& what) {
    throw std::invalid_argument("resting poses: " + what);
  };
  if (p.drops < 1 || p.drops > 10000) fail("drops must be 1…10000");
  if (p.max_poses < 1 || p.max_poses > 100) fail("max_poses must be 1…100");
  if (!(p.drop_clearance_m >= 0.0 && p.drop_clearance_m <= 1.0))
    fail("drop_clearance_m must be 0…1 m");
  if (!(p.max_time_s > 0.0 && p.max_time_s <= 60.0)) fail("max_time_s must be in (0, 60] s");
  if (!(p.rolling_friction >= 0.0 && p.rolling_friction <= 1.0))
    fail("rolling_friction must be 0…1");
  if (!(p.max_travel_m > 0.0)) fail("max_travel_m must be positive");
  if (!(p.merge_distance_m >= 0.0 && p.merge_distance_m < 1.0))
    fail("merge_distance_m must be 0 (automatic) or under 1 m");
}

Drop drop_once(const SimulatedObject& object, const TriangleMesh& mesh, double support_height_m,
               const RestingPoseParams& params, const PhysicsParams& physics, int index) {
  const RigidPose start = resting_pose(mesh, drop_orientation(params.seed, index), 0.0f, 0.0f,
                                       static_cast<float>(support_height_m),
                                       static_cast<float>(params.drop_clearance_m));
  bullet::ObjectOnSupport scene(object, start, support_height_m, physics);
  btRigidBody* body = scene.body;
  body->setRollingFriction(static_cast<btScalar>(params.rolling_friction));
  body->setSpinningFriction(static_cast<btScalar>(params.rolling_friction));
  body->setActivationState(DISABLE_DEACTIVATION);  // "still" is ours to judge, not Bullet's
  const double dt = physics.time_step_s;
  const int steps = static_cast<int>(std::ceil(params.max_time_s / dt));
  const int still_steps = std::max(1, static_cast<int>(std::ceil(kStillFor_s / dt)));
  Drop out;
  for (int s = 0, still = 0; s < steps; ++s) {
    scene.world.step(dt);
    const RigidPose now = scene.pose();
    const Eigen::Vector3f centre = now.translation;
    // Off a 4 m table, or wandering: either way not a pose on the table where it was put.
    if (centre.head<2>().norm() > params.max_travel_m ||
        centre.z() < static_cast<float>(support_height_m) - 0.05f) {
      out.end = DropEnd::rolled_off;
      return out;
    }
    const bool at_rest = body->getLinearVelocity().length() < physics.settle_speed_mps &&
                         body->getAngularVelocity().length() < physics.settle_spin_radps;
    still = at_rest ? still + 1 : 0;
    if (still >= still_steps) {
      out.end = DropEnd::rest;
      out.rotation = now.rotation;
      return out;
    }
  }
  return out;
}

// A rest as its shape on the table: up to kShapePoints vertices rotated into the world, centred
// in x and y, heights above the lowest one; and those heights sorted (a yaw-free summary).
struct RestShape {
  Eigen::Matrix3Xf points;
  std::vector<float> sorted_heights;
};

RestShape rest_shape(const Eigen::Matrix3Xf& vertices, const Eigen::Matrix3f& rotation) {
  RestShape shape;
  shape.points = rotation * vertices;
  const Eigen::Vector3f mean = shape.points.rowwise().mean();
  shape.points.row(0).array() -= mean.x();
  shape.points.row(1).array() -= mean.y();
  shape.points.row(2).array() -= shape.points.row(2).minCoeff();
  for (Eigen::Index i = 0; i < shape.points.cols(); ++i)
    shape.sorted_heights.push_back(shape.points(2, i));
  std::sort(shape.sorted_heights.begin(), shape.sorted_heights.end());
  return shape;
}

// Mean distance from each point of `a` to its nearest in `b`.
double mean_nearest(const Eigen::Matrix3Xf& a, const Eigen::Matrix3Xf& b) {
  double sum = 0.0;
  for (Eigen::Index i = 0; i < a.cols(); ++i)
    sum += std::sqrt((b.colwise() - a.col(i)).colwise().squaredNorm().minCoeff());
  return sum / static_cast<double>(a.cols());
}

bool same_pose(const RestShape& a, const RestShape& b, const Eigen::Vector3f& up_a,
               const Eigen::Vector3f& up_b, double merge_distance_m) {
  // The same face up: the rests differ by a yaw only.
  if (up_a.dot(up_b) > std::cos(2.0 * kRadiansPerDegree)) return true;
  double height_gap = 0.0;
  for (std::size_t i = 0; i < a.sorted_heights.size(); ++i)
    height_gap += std::abs(a.sorted_heights[i] - b.sorted_heights[i]);
  if (height_gap / static_cast<double>(a.sorted_heights.size()) > merge_distance_m) return false;
  // The yaw between two rests is arbitrary: search it coarsely, then refine around the best.
  auto distance_at = [&](double yaw_deg) {
    const Eigen::Matrix3f turn =
        Eigen::AngleAxisf(static_cast<float>(yaw_deg * kRadiansPerDegree), Eigen::Vector3f::UnitZ())
            .toRotationMatrix();
    const Eigen::Matrix3Xf turned = turn * a.points;
    return 0.5 * (mean_nearest(turned, b.points) + mean_nearest(b.points, turned));
  };
  const double coarse_step_deg = 360.0 / kYawSteps;
  double best_yaw = 0.0, best = distance_at(0.0);
  for (int k = 1; k < kYawSteps; ++k)
    if (const double d = distance_at(k * coarse_step_deg); d < best)
      best = d, best_yaw = k * coarse_step_deg;
  for (double step = coarse_step_deg / 4; step > 0.1; step /= 2)
    for (const double yaw : {best_yaw - step, best_yaw + step})
      if (const double d = distance_at(yaw); d < best) best = d, best_yaw = yaw;
  return best < merge_distance_m;
}

Eigen::Matrix3Xf shape_vertices(const TriangleMesh& mesh) {
  const Eigen::Index n = mesh.vertices.cols();
  const Eigen::Index stride =
      std::max<Eigen::Index>(1, (n + static_cast<Eigen::Index>(kShapePoints) - 1) /
                                    static_cast<Eigen::Index>(kShapePoints));
  Eigen::Matrix3Xf out(3, (n + stride - 1) / stride);
  for (Eigen::Index i = 0, j = 0; i < n; i += stride, ++j) out.col(j) = mesh.vertices.col(i);
  return out;
}

}  // namespace

Eigen::Matrix3f drop_orientation(std::uint64_t seed, int index) {
  std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(index));
  // Doubles in [0, 1) from 53 random bits: the same on every platform, unlike <random>'s
  // distributions.
  auto unit = [&rng] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  const double u1 = unit(), u2 = unit(), u3 = unit();
  const double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
  const double turn = 360.0 * kRadiansPerDegree;
  const Eigen::Quaterniond q(b * std::cos(turn * u3), a * std::sin(turn * u2),
                             a * std::cos(turn * u2), b * std::sin(turn * u3));
  return q.normalized().toRotationMatrix().cast<float>();
}

RestingPoseSurvey find_resting_poses(const SimulatedObject& object, const TriangleMesh& mesh,
                                     double support_height_m, const RestingPoseParams& params,
                                     const PhysicsParams& physics, int threads) {
  check_params(params);
  if (mesh.vertices.cols() == 0) throw std::invalid_argument("resting poses: the mesh is empty");
  std::vector<Drop> drops(static_cast<std::size_t>(params.drops));
#pragma omp parallel for num_threads(resolve_thread_count(threads)) schedule(dynamic, 1)
  for (int i = 0; i < params.drops; ++i)
    drops[static_cast<std::size_t>(i)] =
        drop_once(object, mesh, support_height_m, params, physics, i);

  RestingPoseSurvey survey;
  survey.drops = params.drops;
  const AxisAlignedBox bounds = measure(mesh).bounds;
  survey.merge_distance_m = params.merge_distance_m > 0.0
                                ? params.merge_distance_m
                                : std::max(0.002, 0.02 * bounds.size().norm());
  const Eigen::Matrix3Xf vertices = shape_vertices(mesh);
  std::vector<RestingPose> found;
  std::vector<RestShape> shapes;
  for (int i = 0; i < params.drops; ++i) {
    const Drop& drop = drops[static_cast<std::size_t>(i)];
    if (drop.end == DropEnd::never_settled) ++survey.never_settled;
    if (drop.end == DropEnd::rolled_off) ++survey.rolled_off;
    if (drop.end != DropEnd::rest) continue;
    ++survey.settled;
    const Eigen::Vector3f up = drop.rotation.transpose() * Eigen::Vector3f::UnitZ();
    RestShape shape = rest_shape(vertices, drop.rotation);
    std::size_t match = 0;
    while (match < found.size() &&
           !same_pose(shapes[match], shape, found[match].up_model, up, survey.merge_distance_m))
      ++match;
    if (match == found.size()) {
      found.push_back({drop.rotation, up, 0, 0.0, i});
      shapes.push_back(std::move(shape));
    }
    ++found[match].count;
  }
  survey.distinct = static_cast<int>(found.size());
  std::stable_sort(found.begin(), found.end(), [](const RestingPose& a, const RestingPose& b) {
    return a.count > b.count;  // stable: ties stay in the order they were found
  });
  if (found.size() > static_cast<std::size_t>(params.max_poses))
    found.resize(static_cast<std::size_t>(params.max_poses));
  for (RestingPose& pose : found) pose.frequency = static_cast<double>(pose.count) / params.drops;
  survey.poses = std::move(found);
  return survey;
}

}  // namespace graspd
