// mesh_cleaning.cpp — weld, deduplicate, drop degenerate faces and slivers, compact.
#include "physics/objects/mesh_cleaning.h"
#include "physics/objects/union_find.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>
#include <set>
#include <stdexcept>
#include <vector>

namespace graspd {
namespace {

using Face = std::array<std::uint32_t, 3>;

// 1. Weld: vertices whose positions round to the same tolerance cell become one.
std::vector<std::uint32_t> weld_vertices(const TriangleMesh& mesh, float tolerance_m,
                                         MeshCleaningReport& r) {
  const auto n = static_cast<std::uint32_t>(mesh.vertices.cols());
  std::map<std::array<long long, 3>, std::uint32_t> cell_to_vertex;
  std::vector<std::uint32_t> welded(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    std::array<long long, 3> key{};
    for (int a = 0; a < 3; ++a)
      key[static_cast<std::size_t>(a)] =
          std::llround(double(mesh.vertices(a, i)) / double(tolerance_m));
    const auto [it, inserted] = cell_to_vertex.emplace(key, i);
    welded[i] = it->second;
    if (!inserted) ++r.welded_vertices;
  }
  return welded;
}

// 2. Faces: drop degenerate ones and repeats of the same vertex set (either winding).
std::vector<Face> valid_faces(const TriangleMesh& mesh, const std::vector<std::uint32_t>& welded,
                              double min_area_m2, MeshCleaningReport& r) {
  std::vector<Face> faces;
  std::set<Face> seen;
  for (Eigen::Index t = 0; t < mesh.triangles.cols(); ++t) {
    Face f{welded[mesh.triangles(0, t)], welded[mesh.triangles(1, t)],
           welded[mesh.triangles(2, t)]};
    const Eigen::Vector3d a = mesh.vertices.col(f[0]).cast<double>();
    const Eigen::Vector3d b = mesh.vertices.col(f[1]).cast<double>();
    const Eigen::Vector3d c = mesh.vertices.col(f[2]).cast<double>();
    if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2] ||
        0.5 * (b - a).cross(c - a).norm() <= min_area_m2) {
      ++r.degenerate_faces;
      continue;
    }
    Face sorted = f;
    std::sort(sorted.begin(), sorted.end());
    if (!seen.insert(sorted).second) {
      ++r.duplicate_faces;
      continue;
    }
    faces.push_back(f);
  }
  return faces;
}

// 3. Components (joined in `sets`): the roots of those whose bounding box is below the extent.
std::set<std::uint32_t> small_components(const TriangleMesh& mesh, const std::vector<Face>& faces,
                                         UnionFind& sets, float min_extent_m,
                                         MeshCleaningReport& r) {
  for (const auto& f : faces) {
    sets.unite(f[0], f[1]);
    sets.unite(f[1], f[2]);
  }
  std::map<std::uint32_t, AxisAlignedBox> component_box;
  std::map<std::uint32_t, std::size_t> component_faces;
  for (const auto& f : faces) {
    const std::uint32_t root = sets.find(f[0]);
    ++component_faces[root];
    for (const std::uint32_t v : f) {
      const Eigen::Vector3f p = mesh.vertices.col(v);
      auto [it, inserted] = component_box.emplace(root, AxisAlignedBox{p, p});
      if (!inserted) {
        it->second.min = it->second.min.cwiseMin(p);
        it->second.max = it->second.max.cwiseMax(p);
      }
    }
  }
  std::set<std::uint32_t> dropped;
  for (const auto& [root, box] : component_box)
    if (box.size().norm() < min_extent_m) {
      dropped.insert(root);
      ++r.dropped_components;
      r.dropped_component_faces += component_faces[root];
    }
  return dropped;
}

// 4. Compact: keep the surviving faces and the vertices they use, in first-use order.
TriangleMesh compacted(const TriangleMesh& mesh, const std::vector<Face>& faces, UnionFind& sets,
                       const std::set<std::uint32_t>& dropped) {
  std::vector<std::int64_t> new_index(static_cast<std::size_t>(mesh.vertices.cols()), -1);
  std::vector<std::uint32_t> kept_vertices;
  std::vector<Face> kept_faces;
  for (const auto& f : faces) {
    if (dropped.count(sets.find(f[0]))) continue;
    Face g{};
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = f[static_cast<std::size_t>(k)];
      if (new_index[v] < 0) {
        new_index[v] = static_cast<std::int64_t>(kept_vertices.size());
        kept_vertices.push_back(v);
      }
      g[static_cast<std::size_t>(k)] = static_cast<std::uint32_t>(new_index[v]);
    }
    kept_faces.push_back(g);
  }
  if (kept_faces.empty()) throw std::runtime_error("mesh cleaning: no valid triangle is left");
  TriangleMesh out;
  out.vertices.resize(3, static_cast<Eigen::Index>(kept_vertices.size()));
  for (std::size_t i = 0; i < kept_vertices.size(); ++i)
    out.vertices.col(static_cast<Eigen::Index>(i)) = mesh.vertices.col(kept_vertices[i]);
  out.triangles.resize(3, static_cast<Eigen::Index>(kept_faces.size()));
  for (std::size_t t = 0; t < kept_faces.size(); ++t)
    out.triangles.col(static_cast<Eigen::Index>(t)) << kept_faces[t][0], kept_faces[t][1],
        kept_faces[t][2];
  return out;
}

}  // namespace

TriangleMesh clean_mesh(const TriangleMesh& mesh, const MeshCleaningParams& params,
                        MeshCleaningReport* report) {
  if (!(params.weld_tolerance_m > 0.0f) || !(params.min_triangle_area_m2 >= 0.0) ||
      !(params.min_component_extent_m >= 0.0f))
    throw std::invalid_argument("mesh cleaning: tolerances must be positive");
  MeshCleaningReport r;
  const std::vector<std::uint32_t> welded = weld_vertices(mesh, params.weld_tolerance_m, r);
  const std::vector<Face> faces = valid_faces(mesh, welded, params.min_triangle_area_m2, r);
  UnionFind sets(static_cast<std::uint32_t>(mesh.vertices.cols()));
  const std::set<std::uint32_t> dropped =
      small_components(mesh, faces, sets, params.min_component_extent_m, r);
  TriangleMesh out = compacted(mesh, faces, sets, dropped);
  if (report) *report = r;
  return out;
}

}  // namespace graspd
