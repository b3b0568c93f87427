// convex_decomposition.cpp — convexity test with Bullet's hull computer, HACD, and the cache.
#include "physics/objects/convex_decomposition.h"

#include <HACD/hacdHACD.h>
#include <LinearMath/btConvexHullComputer.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "core/common/confined_dir.h"
#include "core/common/fnv1a.h"

namespace graspd {
namespace {

namespace fs = std::filesystem;

// The revision of what decompose computes from a mesh and its parameters: raise it whenever a
// change to the code it runs (this file's HACD set-up and vertex reduction, measure() in
// triangle_mesh.cpp for the fill test) changes its pieces, so that a cache folder kept across
// rebuilds (a server's DATA_DIR/cache) does not hand out the pieces of the code before.
constexpr std::uint32_t kDecompositionRevision = 2;

// Every input of the pieces: the mesh, every parameter, this code's revision and the Bullet
// release graspd is built against (HACD and the hull computer are Bullet's; btGetVersion is
// that release, fixed at compile time, so a patch update of the same release is not seen).
std::string cache_key(const TriangleMesh& mesh, const DecompositionParams& p) {
  std::uint64_t h = kFnv1aOffset;
  const std::int32_t versions[] = {static_cast<std::int32_t>(kDecompositionRevision),
                                   btGetVersion()};
  h = fnv1a(versions, sizeof versions, h);
  h = fnv1a(mesh.vertices.data(), sizeof(float) * static_cast<std::size_t>(mesh.vertices.size()),
            h);
  h = fnv1a(mesh.triangles.data(),
            sizeof(std::uint32_t) * static_cast<std::size_t>(mesh.triangles.size()), h);
  const double numbers[] = {p.convex_fill_ratio,
                            p.concavity,
                            double(p.min_clusters),
                            double(p.max_vertices_per_hull),
                            double(p.max_single_hull_vertices),
                            p.compacity_weight,
                            p.volume_weight};
  h = fnv1a(numbers, sizeof numbers, h);
  return hex_digest(h);
}

constexpr char kMagic[8] = {'g', 'r', 's', 'p', 'h', 'u', 'l', '1'};

// The largest cache file read (the drill's ten pieces take 12 KB).
constexpr std::size_t kMaxCacheBytes = 64u << 20;

// The cache file's bytes, read without following a link (confined_dir.h): a link planted in
// the cache folder cannot make it read another file. Empty when there is none or it is unusable.
std::string cache_bytes(const fs::path& folder, const std::string& name) {
  try {
    return ConfinedDir::open_root(folder, folder.string()).read_file(name, kMaxCacheBytes);
  } catch (const ConfinedFileError&) {
    return "";
  }
}

bool read_cache(const fs::path& folder, const std::string& name, ConvexDecomposition& out) {
  std::istringstream in(cache_bytes(folder, name));
  char magic[8];
  std::uint32_t count = 0;
  std::uint8_t single = 0;
  double volumes[2];
  in.read(magic, 8);
  in.read(reinterpret_cast<char*>(&single), 1);
  in.read(reinterpret_cast<char*>(volumes), sizeof volumes);
  in.read(reinterpret_cast<char*>(&count), 4);
  if (!in || std::memcmp(magic, kMagic, 8) != 0 || count == 0 || count > 100000) return false;
  ConvexDecomposition d;
  for (std::uint32_t i = 0; i < count; ++i) {
    std::uint32_t points = 0;
    in.read(reinterpret_cast<char*>(&points), 4);
    if (!in || points == 0 || points > 1000000) return false;
    Eigen::Matrix3Xf hull(3, points);
    in.read(reinterpret_cast<char*>(hull.data()),
            static_cast<std::streamsize>(sizeof(float) * 3 * points));
    if (!in || !hull.allFinite()) return false;
    d.hulls.push_back(std::move(hull));
  }
  d.single_hull = single != 0;
  d.mesh_volume_m3 = volumes[0];
  d.hull_volume_m3 = volumes[1];
  d.from_cache = true;
  out = std::move(d);
  return true;
}

// Through a fresh O_EXCL temporary file renamed into place (confined_dir.h): concurrent
// writers of one key (threads, processes, cluster shards sharing the folder) each write a
// whole file, and nothing planted at a temporary name is opened.
void write_cache(const fs::path& folder, const std::string& name, const ConvexDecomposition& d) {
  try {
    std::error_code ec;
    fs::create_directories(folder, ec);
    ConfinedDir::open_root(folder, folder.string()).write_file(name, [&](std::ostream& out) {
      const std::uint8_t single = d.single_hull ? 1 : 0;
      const double volumes[2] = {d.mesh_volume_m3, d.hull_volume_m3};
      const auto count = static_cast<std::uint32_t>(d.hulls.size());
      out.write(kMagic, 8);
      out.write(reinterpret_cast<const char*>(&single), 1);
      out.write(reinterpret_cast<const char*>(volumes), sizeof volumes);
      out.write(reinterpret_cast<const char*>(&count), 4);
      for (const auto& hull : d.hulls) {
        const auto points = static_cast<std::uint32_t>(hull.cols());
        out.write(reinterpret_cast<const char*>(&points), 4);
        out.write(reinterpret_cast<const char*>(hull.data()),
                  static_cast<std::streamsize>(sizeof(float) * 3 * points));
      }
    });
  } catch (const ConfinedFileError&) {
    // A cache that cannot be written is only a missed speed-up.
  }
}

ConvexDecomposition run_hacd(const TriangleMesh& mesh, const DecompositionParams& p) {
  std::vector<HACD::Vec3<HACD::Real>> points;
  std::vector<HACD::Vec3<long>> triangles;
  for (Eigen::Index i = 0; i < mesh.vertices.cols(); ++i)
    points.emplace_back(mesh.vertices(0, i), mesh.vertices(1, i), mesh.vertices(2, i));
  for (Eigen::Index t = 0; t < mesh.triangles.cols(); ++t)
    triangles.emplace_back(mesh.triangles(0, t), mesh.triangles(1, t), mesh.triangles(2, t));
  HACD::HACD hacd;
  hacd.SetPoints(points.data());
  hacd.SetNPoints(points.size());
  hacd.SetTriangles(triangles.data());
  hacd.SetNTriangles(triangles.size());
  hacd.SetCompacityWeight(p.compacity_weight);
  hacd.SetVolumeWeight(p.volume_weight);
  hacd.SetNClusters(static_cast<std::size_t>(p.min_clusters));
  hacd.SetNVerticesPerCH(static_cast<std::size_t>(p.max_vertices_per_hull));
  hacd.SetConcavity(p.concavity);
  // Sample points on faces too: with vertices alone, large flat faces (an L-shaped prism)
  // hide their concavity and everything merges into one hull.
  hacd.SetAddExtraDistPoints(true);
  hacd.SetAddNeighboursDistPoints(false);
  hacd.SetAddFacesPoints(true);
  if (!hacd.Compute()) throw std::runtime_error("convex decomposition: HACD failed on the mesh");
  ConvexDecomposition out;
  for (std::size_t c = 0; c < hacd.GetNClusters(); ++c) {
    const std::size_t n = hacd.GetNPointsCH(c);
    std::vector<HACD::Vec3<HACD::Real>> hull_points(n);
    std::vector<HACD::Vec3<long>> hull_triangles(hacd.GetNTrianglesCH(c));
    hacd.GetCH(c, hull_points.data(), hull_triangles.data());
    if (n < 4) continue;  // flat pieces carry no volume
    Eigen::Matrix3Xf hull(3, static_cast<Eigen::Index>(n));
    for (std::size_t i = 0; i < n; ++i)
      hull.col(static_cast<Eigen::Index>(i)) << static_cast<float>(hull_points[i].X()),
          static_cast<float>(hull_points[i].Y()), static_cast<float>(hull_points[i].Z());
    out.hulls.push_back(std::move(hull));
  }
  if (out.hulls.empty()) throw std::runtime_error("convex decomposition: HACD produced no piece");
  return out;
}

}  // namespace

double convex_hull_volume(const Eigen::Matrix3Xf& points) {
  if (points.cols() < 4) return 0.0;
  btConvexHullComputer hull;
  hull.compute(points.data(), 3 * static_cast<int>(sizeof(float)), static_cast<int>(points.cols()),
               0, 0);
  double volume = 0.0;
  const btVector3 origin = hull.vertices.size() > 0 ? hull.vertices[0] : btVector3(0, 0, 0);
  for (int f = 0; f < hull.faces.size(); ++f) {
    const btConvexHullComputer::Edge* first = &hull.edges[hull.faces[f]];
    const btVector3 a = hull.vertices[first->getSourceVertex()];
    // Fan-triangulate the face; each triangle with the origin vertex spans a tetrahedron.
    for (const btConvexHullComputer::Edge* e = first->getNextEdgeOfFace();
         e->getTargetVertex() != first->getSourceVertex(); e = e->getNextEdgeOfFace()) {
      const btVector3 b = hull.vertices[e->getSourceVertex()];
      const btVector3 c = hull.vertices[e->getTargetVertex()];
      volume += double((a - origin).dot((b - origin).cross(c - origin))) / 6.0;
    }
  }
  return std::fabs(volume);
}

Eigen::Matrix3Xf reduced_hull_vertices(const Eigen::Matrix3Xf& points, int max_vertices) {
  btConvexHullComputer hull;
  hull.compute(points.data(), 3 * static_cast<int>(sizeof(float)), static_cast<int>(points.cols()),
               0, 0);
  const int n = hull.vertices.size();
  Eigen::Matrix3Xf vertices(3, n);
  for (int i = 0; i < n; ++i)
    vertices.col(i) << static_cast<float>(hull.vertices[i].x()),
        static_cast<float>(hull.vertices[i].y()), static_cast<float>(hull.vertices[i].z());
  if (n <= max_vertices || max_vertices < 4) return vertices;
  std::vector<Eigen::Index> chosen;
  Eigen::Index first = 0;
  vertices.row(0).maxCoeff(&first);
  chosen.push_back(first);
  Eigen::VectorXf distance = (vertices.colwise() - vertices.col(first)).colwise().squaredNorm();
  while (static_cast<int>(chosen.size()) < max_vertices) {
    Eigen::Index next = 0;
    distance.maxCoeff(&next);
    chosen.push_back(next);
    distance = distance.cwiseMin(
        (vertices.colwise() - vertices.col(next)).colwise().squaredNorm().transpose());
  }
  std::sort(chosen.begin(), chosen.end());
  return vertices(Eigen::all, chosen);
}

void measure_pieces(ConvexDecomposition& d) {
  d.piece_volumes_m3.clear();
  for (const Eigen::Matrix3Xf& hull : d.hulls)
    d.piece_volumes_m3.push_back(convex_hull_volume(hull));
}

ConvexDecomposition supplied_pieces(const std::vector<Eigen::Matrix3Xf>& parts,
                                    const DecompositionParams& params) {
  if (parts.empty()) throw std::invalid_argument("convex pieces: none were supplied");
  ConvexDecomposition out;
  out.supplied = true;
  out.single_hull = parts.size() == 1;
  Eigen::Index total = 0;
  for (const Eigen::Matrix3Xf& part : parts) {
    if (!(part.cols() >= 4 && convex_hull_volume(part) > 0.0))
      throw std::invalid_argument("convex pieces: piece " + std::to_string(out.hulls.size()) +
                                  " has no volume");
    out.hulls.push_back(reduced_hull_vertices(part, params.max_single_hull_vertices));
    total += part.cols();
  }
  Eigen::Matrix3Xf all(3, total);
  Eigen::Index column = 0;
  for (const Eigen::Matrix3Xf& part : parts) {
    all.middleCols(column, part.cols()) = part;
    column += part.cols();
  }
  out.hull_volume_m3 = convex_hull_volume(all);
  measure_pieces(out);
  return out;
}

ConvexDecomposition decompose(const TriangleMesh& mesh, const DecompositionParams& params,
                              const std::string& cache_dir) {
  if (!(params.convex_fill_ratio > 0.0 && params.convex_fill_ratio <= 1.0) ||
      !(params.concavity > 0.0) || params.min_clusters < 1 || params.max_vertices_per_hull < 4)
    throw std::invalid_argument("convex decomposition: parameters out of range");
  if (mesh.triangle_count() == 0) throw std::invalid_argument("convex decomposition: empty mesh");
  const std::string file = cache_key(mesh, params) + ".hulls";
  if (!cache_dir.empty()) {
    ConvexDecomposition cached;
    if (read_cache(cache_dir, file, cached)) {
      measure_pieces(cached);
      return cached;
    }
  }
  const MeshMeasurements m = measure(mesh);
  const double hull_volume = convex_hull_volume(mesh.vertices);
  if (!(hull_volume > 0.0))
    throw std::invalid_argument("convex decomposition: the mesh has no volume");
  ConvexDecomposition out;
  if (m.closed && std::fabs(m.volume_m3) >= params.convex_fill_ratio * hull_volume) {
    out.hulls.push_back(reduced_hull_vertices(mesh.vertices, params.max_single_hull_vertices));
    out.single_hull = true;
  } else {
    out = run_hacd(mesh, params);
  }
  out.mesh_volume_m3 = m.closed ? std::fabs(m.volume_m3) : 0.0;
  out.hull_volume_m3 = hull_volume;
  if (!cache_dir.empty()) write_cache(cache_dir, file, out);
  measure_pieces(out);
  return out;
}

}  // namespace graspd
