// triangle_mesh.cpp — bounds, topology (components, open and non-manifold edges) and the
// enclosed volume of a triangle mesh.
#include "physics/objects/triangle_mesh.h"
#include "physics/objects/union_find.h"

#include <Eigen/Geometry>

#include <numeric>
#include <unordered_map>
#include <vector>

namespace graspd {
MeshMeasurements measure(const TriangleMesh& mesh) {
  MeshMeasurements m;
  if (mesh.vertices.cols() == 0) return m;
  m.bounds = {mesh.vertices.rowwise().minCoeff(), mesh.vertices.rowwise().maxCoeff()};
  const auto n = static_cast<std::uint32_t>(mesh.vertices.cols());
  UnionFind sets(n);
  std::unordered_map<std::uint64_t, int> edge_uses;
  edge_uses.reserve(mesh.triangle_count() * 3);
  double volume = 0.0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  std::vector<bool> used(n, false);
  for (Eigen::Index t = 0; t < mesh.triangles.cols(); ++t) {
    const auto tri = mesh.triangles.col(t);
    for (int e = 0; e < 3; ++e) {
      const std::uint32_t a = tri[e], b = tri[(e + 1) % 3];
      const std::uint64_t key = (std::uint64_t{std::min(a, b)} << 32) | std::max(a, b);
      ++edge_uses[key];
      sets.unite(a, b);
      used[a] = true;
    }
    const Eigen::Vector3d v0 = mesh.vertices.col(tri[0]).cast<double>();
    const Eigen::Vector3d v1 = mesh.vertices.col(tri[1]).cast<double>();
    const Eigen::Vector3d v2 = mesh.vertices.col(tri[2]).cast<double>();
    const double signed_volume = v0.dot(v1.cross(v2)) / 6.0;
    volume += signed_volume;
    moment += signed_volume * (v0 + v1 + v2) / 4.0;
  }
  for (std::uint32_t i = 0; i < n; ++i)
    if (used[i] && sets.find(i) == i) ++m.components;
  for (const auto& [edge, uses] : edge_uses) {
    if (uses == 1) ++m.boundary_edges;
    if (uses > 2) ++m.non_manifold_edges;
  }
  m.closed = mesh.triangle_count() > 0 && m.boundary_edges == 0 && m.non_manifold_edges == 0;
  m.volume_m3 = volume;
  if (volume != 0.0) m.centroid = moment / volume;
  return m;
}

TriangleMesh transformed(const TriangleMesh& mesh, const Eigen::Matrix3f& rotation,
                         const Eigen::Vector3f& translation, float scale) {
  TriangleMesh out = mesh;
  out.vertices = ((scale * rotation) * mesh.vertices).colwise() + translation;
  return out;
}

TriangleMesh concatenated(const std::vector<TriangleMesh>& parts) {
  TriangleMesh merged;
  Eigen::Index vertices = 0, triangles = 0;
  for (const auto& p : parts) vertices += p.vertices.cols(), triangles += p.triangles.cols();
  merged.vertices.resize(3, vertices);
  merged.triangles.resize(3, triangles);
  Eigen::Index v = 0, t = 0;
  for (const auto& p : parts) {
    merged.vertices.middleCols(v, p.vertices.cols()) = p.vertices;
    merged.triangles.middleCols(t, p.triangles.cols()) =
        p.triangles.array() + static_cast<std::uint32_t>(v);
    v += p.vertices.cols();
    t += p.triangles.cols();
  }
  return merged;
}

}  // namespace graspd
