// depth_camera.cpp — pinhole ray casting against Bullet triangle-mesh BVHs, plus the noise model.
//
// Rays go through btCollisionWorld::rayTestSingle per mesh rather than through a world's
// broadphase: Debian's Bullet is built without BT_THREADSAFE and its broadphase ray test
// shares a traversal stack, while the BVH traversal below it is stateless.
#include "physics/sensing/depth_camera.h"

#include <Eigen/Geometry>

#include <btBulletCollisionCommon.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/common/parallel.h"
#include "core/geometry/angles.h"

namespace graspd {
namespace {

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

// Standard normal variate for a pixel: Box–Muller on two counter-based uniforms.
double pixel_gaussian(std::uint64_t seed, std::uint64_t pixel) {
  const std::uint64_t a = splitmix64(seed ^ splitmix64(2 * pixel));
  const std::uint64_t b = splitmix64(seed ^ splitmix64(2 * pixel + 1));
  const double u1 = (static_cast<double>(a >> 11) + 1.0) / 9007199254740993.0;  // (0, 1]
  const double u2 = static_cast<double>(b >> 11) / 9007199254740992.0;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

btVector3 bt(const Eigen::Vector3f& v) {
  return {v.x(), v.y(), v.z()};
}

}  // namespace

struct DepthCamera::Impl {
  struct Body {
    std::unique_ptr<btTriangleIndexVertexArray> triangles;
    std::vector<int> indices;
    std::vector<btScalar> vertices;
    std::unique_ptr<btBvhTriangleMeshShape> shape;
    std::unique_ptr<btCollisionObject> object;
  };
  std::vector<Body> bodies;
};

void validate(const DepthCameraParams& p) {
  auto fail = [](const std::string& what) { throw std::invalid_argument("depth camera: " + what); };
  if (p.width < 1 || p.height < 1 || p.width > 8192 || p.height > 8192)
    fail("image size must be 1…8192 pixels per side");
  if (!(p.horizontal_fov_deg > 0.0 && p.horizontal_fov_deg < 179.0) ||
      !(p.vertical_fov_deg > 0.0 && p.vertical_fov_deg < 179.0))
    fail("fields of view must lie in (0°, 179°)");
  if (!(p.min_range_m >= 0.0) || !(p.max_range_m > p.min_range_m) || !std::isfinite(p.max_range_m))
    fail("ranges must satisfy 0 <= min < max < infinity");
  const DepthNoise& n = p.noise;
  if (!(n.axial_sigma_a_m >= 0.0) || !(n.axial_sigma_b_per_m >= 0.0) ||
      !(n.quantisation_at_1m_m >= 0.0) ||
      !(n.grazing_dropout_deg > 0.0 && n.grazing_dropout_deg <= 90.0))
    fail("noise parameters must be non-negative and the dropout angle in (0°, 90°]");
}

DepthCamera::DepthCamera(const std::vector<PlacedMesh>& scene) : impl_(std::make_unique<Impl>()) {
  if (scene.empty()) throw std::invalid_argument("depth camera: the scene is empty");
  for (const PlacedMesh& placed : scene) {
    if (placed.mesh.triangle_count() == 0 || !placed.mesh.vertices.allFinite())
      throw std::invalid_argument("depth camera: a scene mesh has no (finite) triangles");
    Impl::Body body;
    const Eigen::Matrix3Xf world =
        transformed(placed.mesh, placed.pose.rotation, placed.pose.translation).vertices;
    body.vertices.assign(world.data(), world.data() + world.size());
    body.indices.reserve(placed.mesh.triangle_count() * 3);
    for (Eigen::Index t = 0; t < placed.mesh.triangles.cols(); ++t)
      for (int k = 0; k < 3; ++k)
        body.indices.push_back(static_cast<int>(placed.mesh.triangles(k, t)));
    btIndexedMesh indexed;
    indexed.m_numTriangles = static_cast<int>(placed.mesh.triangle_count());
    indexed.m_triangleIndexBase = reinterpret_cast<const unsigned char*>(body.indices.data());
    indexed.m_triangleIndexStride = 3 * sizeof(int);
    indexed.m_numVertices = static_cast<int>(world.cols());
    indexed.m_vertexBase = reinterpret_cast<const unsigned char*>(body.vertices.data());
    indexed.m_vertexStride = 3 * sizeof(btScalar);
    indexed.m_indexType = PHY_INTEGER;
    indexed.m_vertexType = PHY_FLOAT;
    body.triangles = std::make_unique<btTriangleIndexVertexArray>();
    body.triangles->addIndexedMesh(indexed, PHY_INTEGER);
    body.shape = std::make_unique<btBvhTriangleMeshShape>(body.triangles.get(), true);
    body.object = std::make_unique<btCollisionObject>();
    body.object->setCollisionShape(body.shape.get());
    impl_->bodies.push_back(std::move(body));
  }
}

DepthCamera::~DepthCamera() = default;

PointCloud DepthCamera::capture(const CameraPose& pose, const DepthCameraParams& params,
                                int threads, std::vector<std::uint32_t>* mesh_of_point) const {
  validate(params);
  const Eigen::Vector3f forward_raw = pose.look_at - pose.position;
  if (!pose.position.allFinite() || !pose.look_at.allFinite() || !(forward_raw.norm() > 1e-6f))
    throw std::invalid_argument("depth camera: look_at must differ from the position");
  const Eigen::Vector3f forward = forward_raw.normalized();
  const Eigen::Vector3f right_raw = forward.cross(pose.up);
  if (!(right_raw.norm() > 1e-6f))
    throw std::invalid_argument("depth camera: the up vector is parallel to the view direction");
  const Eigen::Vector3f right = right_raw.normalized();
  const Eigen::Vector3f down = forward.cross(right);  // optical frame: x right, y down, z forward

  const int w = params.width, h = params.height;
  const double fx = 0.5 * w / std::tan(0.5 * params.horizontal_fov_deg * kRadiansPerDegree);
  const double fy = 0.5 * h / std::tan(0.5 * params.vertical_fov_deg * kRadiansPerDegree);
  const std::int64_t pixels = std::int64_t{w} * h;
  Eigen::Matrix3Xf hits(3, pixels);
  std::vector<std::uint8_t> hit(static_cast<std::size_t>(pixels), 0);
  std::vector<std::uint32_t> hit_mesh(mesh_of_point ? static_cast<std::size_t>(pixels) : 0);
  const DepthNoise& noise = params.noise;
  const double cos_dropout = std::cos(noise.grazing_dropout_deg * kRadiansPerDegree);
  const btTransform identity = btTransform::getIdentity();

#pragma omp parallel for num_threads(resolve_thread_count(threads)) schedule(dynamic, 1024)
  for (std::int64_t pixel = 0; pixel < pixels; ++pixel) {
    const auto u = static_cast<int>(pixel % w), v = static_cast<int>(pixel / w);
    const Eigen::Vector3f ray = (forward + static_cast<float>((u + 0.5 - 0.5 * w) / fx) * right +
                                 static_cast<float>((v + 0.5 - 0.5 * h) / fy) * down);
    // The ray's parameter equals depth along the optical axis, since forward·ray = 1.
    const btVector3 from = bt(pose.position + static_cast<float>(params.min_range_m) * ray);
    const btVector3 to = bt(pose.position + static_cast<float>(params.max_range_m) * ray);
    btCollisionWorld::ClosestRayResultCallback closest(from, to);
    std::uint32_t nearest_mesh = 0;
    for (std::size_t b = 0; b < impl_->bodies.size(); ++b) {
      const auto& body = impl_->bodies[b];
      const btScalar before = closest.m_closestHitFraction;
      btTransform from_t(btQuaternion::getIdentity(), from), to_t(btQuaternion::getIdentity(), to);
      btCollisionWorld::rayTestSingle(from_t, to_t, body.object.get(), body.shape.get(), identity,
                                      closest);
      if (closest.m_closestHitFraction < before) nearest_mesh = static_cast<std::uint32_t>(b);
    }
    if (!closest.hasHit()) continue;
    double depth = params.min_range_m +
                   closest.m_closestHitFraction * (params.max_range_m - params.min_range_m);
    if (noise.enabled) {
      const Eigen::Vector3f normal(closest.m_hitNormalWorld.x(), closest.m_hitNormalWorld.y(),
                                   closest.m_hitNormalWorld.z());
      const float facing = std::fabs(normal.normalized().dot(ray.normalized()));
      if (facing < cos_dropout) continue;  // grazing: the sensor sees no return
      const double sigma =
          noise.axial_sigma_a_m + noise.axial_sigma_b_per_m * (depth - 0.4) * (depth - 0.4);
      depth += sigma * pixel_gaussian(noise.seed, static_cast<std::uint64_t>(pixel));
      if (noise.quantisation_at_1m_m > 0.0) {
        const double step = noise.quantisation_at_1m_m * depth * depth;
        depth = step * std::round(depth / step);
      }
      if (depth < params.min_range_m || depth > params.max_range_m) continue;
    }
    hits.col(pixel) = pose.position + static_cast<float>(depth) * ray;
    hit[static_cast<std::size_t>(pixel)] = 1;
    if (mesh_of_point) hit_mesh[static_cast<std::size_t>(pixel)] = nearest_mesh;
  }

  PointCloud cloud;
  std::size_t count = 0;
  for (const auto h_ : hit) count += h_;
  cloud.points.resize(3, static_cast<Eigen::Index>(count));
  cloud.source_index.reserve(count);
  if (mesh_of_point) {
    mesh_of_point->clear();
    mesh_of_point->reserve(count);
  }
  Eigen::Index k = 0;
  for (std::int64_t pixel = 0; pixel < pixels; ++pixel)
    if (hit[static_cast<std::size_t>(pixel)]) {
      cloud.points.col(k++) = hits.col(pixel);
      cloud.source_index.push_back(static_cast<std::uint32_t>(pixel));
      if (mesh_of_point) mesh_of_point->push_back(hit_mesh[static_cast<std::size_t>(pixel)]);
    }
  cloud.sensor_origin = pose.position;
  return cloud;
}

}  // namespace graspd
