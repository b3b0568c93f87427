// Convex pieces for collision shapes: convex meshes stay one hull, concave ones are decomposed
// (HACD) into pieces that cover the object, and decompositions are cached on disk.
#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <utility>
#include <vector>

#include <LinearMath/btScalar.h>

#include "core/common/fnv1a.h"
#include "physics/objects/convex_decomposition.h"
#include "physics/objects/object_library.h"
#include "physics/objects/primitives.h"

namespace graspd {
namespace {

const std::string kObjects = GRASPD_DATA_DIR "/objects";

// An L-shaped prism, 0.1 m thick: the L (0,0)-(0.3,0)-(0.3,0.1)-(0.1,0.1)-(0.1,0.3)-(0,0.3),
// volume 0.3·0.1·0.1 + 0.1·0.2·0.1 = 0.005 m³, one closed connected mesh.
TriangleMesh l_shape() {
  const float outline[6][2] = {{0, 0},       {0.3f, 0},    {0.3f, 0.1f},
                               {0.1f, 0.1f}, {0.1f, 0.3f}, {0, 0.3f}};
  TriangleMesh mesh;
  mesh.vertices.resize(3, 12);
  for (int i = 0; i < 6; ++i) {
    mesh.vertices.col(i) << outline[i][0], outline[i][1], 0.0f;
    mesh.vertices.col(i + 6) << outline[i][0], outline[i][1], 0.1f;
  }
  std::vector<std::array<std::uint32_t, 3>> faces;
  // Caps: a fan from the reflex corner (vertex 3), which sees every other vertex.
  for (std::uint32_t i : {4u, 5u, 0u, 1u}) {
    const std::uint32_t j = (i + 1) % 6;
    faces.push_back({3, j, i});          // bottom, facing −z
    faces.push_back({9, i + 6, j + 6});  // top, facing +z
  }
  for (std::uint32_t i = 0; i < 6; ++i) {  // sides
    const std::uint32_t j = (i + 1) % 6;
    faces.push_back({i, j, j + 6});
    faces.push_back({i, j + 6, i + 6});
  }
  mesh.triangles.resize(3, static_cast<Eigen::Index>(faces.size()));
  for (std::size_t t = 0; t < faces.size(); ++t)
    mesh.triangles.col(static_cast<Eigen::Index>(t)) << faces[t][0], faces[t][1], faces[t][2];
  return mesh;
}

TEST(ConvexDecomposition, ConvexShapesStayOneHull) {
  const ConvexDecomposition box = decompose(box_mesh({0.1f, 0.2f, 0.3f}));
  EXPECT_TRUE(box.single_hull);
  ASSERT_EQ(box.hulls.size(), 1u);
  EXPECT_NEAR(box.hull_volume_m3, 0.006, 1e-8);
  const LoadedObject can = load_object("can", kObjects);
  const ConvexDecomposition d = decompose(can.mesh);
  EXPECT_TRUE(d.single_hull) << "fill " << d.mesh_volume_m3 / d.hull_volume_m3;
}

TEST(ConvexDecomposition, ConcaveShapesAreSplit) {
  const ConvexDecomposition d = decompose(l_shape());
  EXPECT_FALSE(d.single_hull);
  EXPECT_GE(d.hulls.size(), 2u);
  double pieces = 0.0;
  for (const auto& hull : d.hulls) pieces += convex_hull_volume(hull);
  // The pieces hug the L much more tightly than its single hull does.
  EXPECT_LT(pieces, 0.8 * d.hull_volume_m3);
  EXPECT_GT(pieces, 0.95 * 0.005);  // the L's own volume
  const MeshMeasurements m = measure(l_shape());
  EXPECT_TRUE(m.closed);
  EXPECT_NEAR(m.volume_m3, 0.005, 1e-9);
}

TEST(ConvexDecomposition, TheDrillAndTheHammerDecomposeAndAreCached) {
  const std::string cache = testing::TempDir() + "/hull_cache_" + std::to_string(getpid());
  std::filesystem::remove_all(cache);
  for (const char* name : {"drill", "hammer"}) {
    SCOPED_TRACE(name);
    const LoadedObject object = load_object(name, kObjects);
    const auto start = std::chrono::steady_clock::now();
    const ConvexDecomposition first = decompose(object.mesh, {}, cache);
    const double computed_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_FALSE(first.single_hull);
    EXPECT_FALSE(first.from_cache);
    EXPECT_GE(first.hulls.size(), 2u);
    // Every mesh vertex lies within a few millimetres of the pieces' bounding boxes.
    Eigen::Vector3f low = first.hulls[0].rowwise().minCoeff(),
                    high = first.hulls[0].rowwise().maxCoeff();
    for (const auto& h : first.hulls) {
      low = low.cwiseMin(h.rowwise().minCoeff());
      high = high.cwiseMax(h.rowwise().maxCoeff());
    }
    EXPECT_LT((low - object.mesh.vertices.rowwise().minCoeff()).cwiseAbs().maxCoeff(), 0.005f);
    EXPECT_LT((high - object.mesh.vertices.rowwise().maxCoeff()).cwiseAbs().maxCoeff(), 0.005f);
    const ConvexDecomposition second = decompose(object.mesh, {}, cache);
    EXPECT_TRUE(second.from_cache);
    ASSERT_EQ(second.hulls.size(), first.hulls.size());
    for (std::size_t i = 0; i < first.hulls.size(); ++i) EXPECT_EQ(second.hulls[i], first.hulls[i]);
    std::printf("  %s: %zu pieces in %.2f s (then from the cache)\n", name, first.hulls.size(),
                computed_s);
  }
  // A damaged cache file is ignored and rewritten.
  for (const auto& entry : std::filesystem::directory_iterator(cache))
    std::ofstream(entry.path(), std::ios::trunc) << "garbage";
  const LoadedObject drill = load_object("drill", kObjects);
  EXPECT_FALSE(decompose(drill.mesh, {}, cache).from_cache);
  EXPECT_TRUE(decompose(drill.mesh, {}, cache).from_cache);
}

// The cache key covers every parameter: changing any one decomposes again, and the pieces are
// the new parameters' (a single hull reduced to 16 vertices is not the cached 128-vertex one).
TEST(ConvexDecomposition, TheCacheKeyCoversEveryParameter) {
  const std::string cache = testing::TempDir() + "/hull_key_" + std::to_string(getpid());
  std::filesystem::remove_all(cache);
  const TriangleMesh can = load_object("can", kObjects).mesh;
  const DecompositionParams defaults;
  ASSERT_FALSE(decompose(can, defaults, cache).from_cache);
  ASSERT_TRUE(decompose(can, defaults, cache).from_cache);
  const std::vector<std::pair<const char*, void (*)(DecompositionParams&)>> changes = {
      {"convex_fill_ratio", [](DecompositionParams& p) { p.convex_fill_ratio = 0.9; }},
      {"concavity", [](DecompositionParams& p) { p.concavity = 50.0; }},
      {"min_clusters", [](DecompositionParams& p) { p.min_clusters = 3; }},
      {"max_vertices_per_hull", [](DecompositionParams& p) { p.max_vertices_per_hull = 32; }},
      {"max_single_hull_vertices", [](DecompositionParams& p) { p.max_single_hull_vertices = 16; }},
      {"compacity_weight", [](DecompositionParams& p) { p.compacity_weight = 0.2; }},
      {"volume_weight", [](DecompositionParams& p) { p.volume_weight = 0.1; }},
  };
  for (const auto& [name, change] : changes) {
    SCOPED_TRACE(name);
    DecompositionParams changed = defaults;
    change(changed);
    const ConvexDecomposition d = decompose(can, changed, cache);
    EXPECT_FALSE(d.from_cache);
    EXPECT_TRUE(d.single_hull);
    EXPECT_TRUE(decompose(can, changed, cache).from_cache);
  }
  DecompositionParams few_vertices;
  few_vertices.max_single_hull_vertices = 16;
  EXPECT_EQ(decompose(can, few_vertices, cache).hulls.at(0).cols(), 16);
  EXPECT_EQ(decompose(can, defaults, cache).hulls.at(0).cols(), 128);
  std::filesystem::remove_all(cache);
}

// The cache trusts kDecompositionRevision (convex_decomposition.cpp) to change with the pieces:
// this records the pieces of the current revision for the drill (HACD) and the can (one reduced
// hull), on the Bullet release Debian bookworm ships, on x86-64. A change to the decomposition that
// moves them fails here, as a reminder to raise the revision (and then to record the new digests).
TEST(ConvexDecomposition, ThePiecesAreTheCurrentRevisions) {
#if !defined(__x86_64__)
  GTEST_SKIP() << "digests recorded on x86-64 (HACD's floating point elsewhere may differ)";
#endif
  if (btGetVersion() != 324) GTEST_SKIP() << "digests recorded with Bullet 3.24";
  const auto digest = [](const ConvexDecomposition& d) {
    std::uint64_t h = kFnv1aOffset;
    for (const Eigen::Matrix3Xf& hull : d.hulls)
      h = fnv1a(hull.data(), sizeof(float) * static_cast<std::size_t>(hull.size()), h);
    return hex_digest(h);
  };
  EXPECT_EQ(digest(decompose(load_object("drill", kObjects).mesh)), "3611db7fccc9a66d")
      << "the drill's pieces changed: raise kDecompositionRevision";
  EXPECT_EQ(digest(decompose(load_object("can", kObjects).mesh)), "df623f25cb432d46")
      << "the can's hull changed: raise kDecompositionRevision";
}

TEST(ConvexDecomposition, BadInput) {
  EXPECT_THROW(decompose(TriangleMesh{}), std::invalid_argument);
  DecompositionParams bad;
  bad.concavity = 0.0;
  EXPECT_THROW(decompose(box_mesh({0.1f, 0.1f, 0.1f}), bad), std::invalid_argument);
}

}  // namespace
}  // namespace graspd
