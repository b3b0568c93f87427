// convex_decomposition.h — the convex pieces a dynamic object's collision shape is built from
// (Bullet's author recommends a compound of convex hulls over GImpact).
//
// A mesh whose volume fills its convex hull (ratio ≥ convex_fill_ratio, closed meshes only) is
// one hull; anything else goes through HACD (Bullet extras), whose hulls are kept. HACD is slow,
// so results are cached on disk under a key that hashes the mesh, every parameter, the Bullet
// release graspd is built against and the decomposition code's revision: an object is
// decomposed once per cache directory, and a cache kept across rebuilds does not serve the
// pieces of other decomposition code or another Bullet release. Pieces are in the
// mesh's frame, metres. Thread-safe; concurrent writers of one key each write a complete file
// atomically (a fresh temporary file, then a rename), and no link inside the cache directory is
// followed (core/common/ confined_dir.h).
#pragma once

#include <string>
#include <vector>

#include "physics/objects/triangle_mesh.h"

namespace graspd {

struct DecompositionParams {
  double convex_fill_ratio = 0.97;  // volume / hull volume at or above this: one hull
  // HACD's concavity threshold, in its internal normalised units; larger means fewer, looser
  // pieces. 100 (Bullet's demo value) gives the Gazebo drill 10 pieces and the hammer 13.
  double concavity = 100.0;
  int min_clusters = 2;
  int max_vertices_per_hull = 64;  // HACD pieces
  // A single hull keeps at most this many of its vertices (farthest-point sampling): a can's
  // 2,562 hull vertices make every contact query slow, 128 of them deviate by under a mm.
  int max_single_hull_vertices = 128;
  double compacity_weight = 0.1;
  double volume_weight = 0.0;
};

struct ConvexDecomposition {
  std::vector<Eigen::Matrix3Xf> hulls;  // vertices of each convex piece
  bool single_hull = false;             // the mesh was convex enough for one hull
  bool from_cache = false;
  bool supplied = false;        // the pieces came with the object (a URDF's convex parts)
  double mesh_volume_m3 = 0.0;  // 0 for open meshes
  double hull_volume_m3 = 0.0;  // of the whole mesh's convex hull
  // The volume of each piece's hull (they spread the object's mass), measured once by
  // measure_pieces: every attempt builds a world from them. Empty: not measured yet.
  std::vector<double> piece_volumes_m3;
};

// Fills `d.piece_volumes_m3` from its hulls (decompose and supplied_pieces already do).
void measure_pieces(ConvexDecomposition& d);

// Volume of the convex hull of `points` (3 × n, metres).
double convex_hull_volume(const Eigen::Matrix3Xf& points);

// The vertices of the convex hull of `points`, reduced to at most `max_vertices` by
// farthest-point sampling (deterministic: it starts from the vertex with the largest x).
Eigen::Matrix3Xf reduced_hull_vertices(const Eigen::Matrix3Xf& points, int max_vertices);

// The pieces an object file supplies (urdf_model.h), each the convex hull of its points,
// reduced like a single hull: nothing is decomposed. Throws std::invalid_argument when there
// are none or one has no volume.
ConvexDecomposition supplied_pieces(const std::vector<Eigen::Matrix3Xf>& parts,
                                    const DecompositionParams& params = {});

// `cache_dir` empty: no caching. Throws std::invalid_argument on bad parameters and
// std::runtime_error when HACD produces no piece.
ConvexDecomposition decompose(const TriangleMesh& mesh, const DecompositionParams& params = {},
                              const std::string& cache_dir = "");

}  // namespace graspd
