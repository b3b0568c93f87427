// hull_shape.h — a convex hull piece whose support mapping is vectorised (private to
// physics/simulation).
//
// Contact queries (GJK, EPA, ray casts) ask a convex shape for its support vertex, the vertex
// farthest along a direction, several times per pair and step. Debian's Bullet finds it with a
// scalar loop over the vertices (its SIMD path is compiled for Windows and Apple only): about a
// tenth of a drill attempt's time (perf record on bench_grasps). HullShape scans the vertices
// from a structure-of-arrays copy, eight at a time (two four-wide SSE2 accumulators, or one
// eight-wide AVX2 where the processor has it), and returns the vertex the scalar loop returns: the
// same dot products (x·dx + y·dy) + z·dz in single precision, and the first of equal maxima.
// Dynamics are therefore unchanged, bit for bit, on any processor. The one difference: Bullet's
// generic (virtual) path with the margin scans along the raw direction, its hull path along the
// normalised one; HullShape always takes the hull path, the one contact generation uses (ray casts,
// which took the other, may differ in the last bit).
//
// The points are fixed at construction (do not call addPoint afterwards). Metres, the piece's
// own frame. Immutable once built: safe to query from several threads.
#pragma once

#include <btBulletCollisionCommon.h>

#include <Eigen/Core>
#include <vector>

namespace graspd::bullet {

ATTRIBUTE_ALIGNED16(class) HullShape final : public btConvexHullShape {
 public:
  BT_DECLARE_ALIGNED_ALLOCATOR();
  // `points` 3 × n, n ≥ 1, in the piece's frame.
  explicit HullShape(const Eigen::Matrix3Xf& points);

  // The vectorised scans; each returns what the other returns (tests compare all that run).
  enum class Scan { sse2, avx2 };
  // The scans this processor can run, narrowest first; every shape uses the last.
  static std::vector<Scan> available_scans();
  // The index of the vertex farthest along `direction` (unscaled points, scaled direction),
  // found by `scan`, which must be available: what btVector3::maxDot returns for the same
  // inputs, −1 when no dot product exceeds −∞ (a NaN direction).
  [[nodiscard]] int farthest_vertex(const btVector3& direction, Scan scan) const;

  void setLocalScaling(const btVector3& scaling) override;
  btVector3 localGetSupportingVertexWithoutMargin(const btVector3& direction) const override;
  btVector3 localGetSupportingVertex(const btVector3& direction) const override;
  const char* getName() const override {
    return "graspd HullShape";
  }

 private:
  using ScanFunction = int (*)(const float* xs, const float* ys, const float* zs, std::size_t count,
                               const btVector3& direction);
  static ScanFunction scan_function(Scan scan);

  ScanFunction scan_;         // the widest available, chosen once per process
  bool unit_scaling_ = true;  // the local scaling is (1, 1, 1)
  // x, y, z of every vertex, padded to a multiple of 8 with copies of vertex 0 (which can
  // never win: vertex 0 comes first).
  std::vector<float> xs_, ys_, zs_;
};

}  // namespace graspd::bullet
