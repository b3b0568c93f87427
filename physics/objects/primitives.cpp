// primitives.cpp — box, cylinder and icosphere meshes.
#include "physics/objects/primitives.h"

#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace graspd {
namespace {

void require_positive(float value, const char* what) {
  if (!(value > 0.0f) || !std::isfinite(value))
    throw std::invalid_argument(std::string("primitive: ") + what +
                                " must be a positive number of metres, got " +
                                std::to_string(value));
}

TriangleMesh from_lists(const std::vector<Eigen::Vector3f>& vertices,
                        const std::vector<std::array<std::uint32_t, 3>>& faces) {
  TriangleMesh mesh;
  mesh.vertices.resize(3, static_cast<Eigen::Index>(vertices.size()));
  for (std::size_t i = 0; i < vertices.size(); ++i)
    mesh.vertices.col(static_cast<Eigen::Index>(i)) = vertices[i];
  mesh.triangles.resize(3, static_cast<Eigen::Index>(faces.size()));
  for (std::size_t t = 0; t < faces.size(); ++t)
    mesh.triangles.col(static_cast<Eigen::Index>(t)) << faces[t][0], faces[t][1], faces[t][2];
  return mesh;
}

}  // namespace

TriangleMesh box_mesh(const Eigen::Vector3f& size_m) {
  for (int a = 0; a < 3; ++a) require_positive(size_m[a], "box size");
  const Eigen::Vector3f h = size_m / 2.0f;
  std::vector<Eigen::Vector3f> v;
  for (int i = 0; i < 8; ++i)
    v.emplace_back((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z());
  // Two triangles per face, wound counter-clockwise seen from outside.
  const std::vector<std::array<std::uint32_t, 3>> f{
      {0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6},   // −z, +z
      {0, 1, 5}, {0, 5, 4}, {2, 6, 7}, {2, 7, 3},   // −y, +y
      {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};  // −x, +x
  return from_lists(v, f);
}

TriangleMesh cylinder_mesh(float radius_m, float length_m, int segments) {
  require_positive(radius_m, "cylinder radius");
  require_positive(length_m, "cylinder length");
  if (segments < 3) throw std::invalid_argument("primitive: a cylinder needs at least 3 segments");
  std::vector<Eigen::Vector3f> v;
  const float h = length_m / 2.0f;
  const auto s = static_cast<std::uint32_t>(segments);
  for (std::uint32_t i = 0; i < s; ++i) {
    const double t = 2.0 * M_PI * i / s;
    const float x = radius_m * static_cast<float>(std::cos(t));
    const float y = radius_m * static_cast<float>(std::sin(t));
    v.emplace_back(x, y, -h);
    v.emplace_back(x, y, h);
  }
  const auto bottom = static_cast<std::uint32_t>(v.size());
  v.emplace_back(0.0f, 0.0f, -h);
  v.emplace_back(0.0f, 0.0f, h);
  std::vector<std::array<std::uint32_t, 3>> f;
  for (std::uint32_t i = 0; i < s; ++i) {
    const std::uint32_t j = (i + 1) % s;
    f.push_back({2 * i, 2 * j, 2 * j + 1});  // side
    f.push_back({2 * i, 2 * j + 1, 2 * i + 1});
    f.push_back({bottom, 2 * j, 2 * i});              // bottom cap, seen from −z
    f.push_back({bottom + 1, 2 * i + 1, 2 * j + 1});  // top cap
  }
  return from_lists(v, f);
}

TriangleMesh sphere_mesh(float radius_m, int subdivisions) {
  require_positive(radius_m, "sphere radius");
  if (subdivisions < 0 || subdivisions > 6)
    throw std::invalid_argument("primitive: sphere subdivisions must be 0 to 6");
  const float g = (1.0f + std::sqrt(5.0f)) / 2.0f;
  std::vector<Eigen::Vector3f> v{{-1, g, 0}, {1, g, 0}, {-1, -g, 0}, {1, -g, 0},
                                 {0, -1, g}, {0, 1, g}, {0, -1, -g}, {0, 1, -g},
                                 {g, 0, -1}, {g, 0, 1}, {-g, 0, -1}, {-g, 0, 1}};
  for (auto& p : v) p.normalize();
  std::vector<std::array<std::uint32_t, 3>> f{
      {0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
      {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
      {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int level = 0; level < subdivisions; ++level) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> midpoint;
    auto middle = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::minmax(a, b);
      const auto it = midpoint.find(key);
      if (it != midpoint.end()) return it->second;
      v.push_back((v[a] + v[b]).normalized());
      return midpoint[key] = static_cast<std::uint32_t>(v.size() - 1);
    };
    std::vector<std::array<std::uint32_t, 3>> finer;
    for (const auto& t : f) {
      const std::uint32_t ab = middle(t[0], t[1]), bc = middle(t[1], t[2]), ca = middle(t[2], t[0]);
      finer.push_back({t[0], ab, ca});
      finer.push_back({t[1], bc, ab});
      finer.push_back({t[2], ca, bc});
      finer.push_back({ab, bc, ca});
    }
    f = std::move(finer);
  }
  for (auto& p : v) p *= radius_m;
  return from_lists(v, f);
}

}  // namespace graspd
