// hull_shape.cpp — the four-wide support-vertex scan (SSE2, part of every x86-64 processor).
//
// Built with -ffp-contract=off (physics/CMakeLists.txt): a fused multiply-add would round the
// dot products differently from Bullet's loop and pick another vertex on near-ties.
#include "physics/simulation/hull_shape.h"

#include <emmintrin.h>

#include <stdexcept>

namespace graspd::bullet {

HullShape::HullShape(const Eigen::Matrix3Xf& points) {
  if (points.cols() < 1) throw std::invalid_argument("HullShape: no points");
  m_shapeType = CUSTOM_POLYHEDRAL_SHAPE_TYPE;  // so Bullet calls the overrides below
  for (Eigen::Index k = 0; k < points.cols(); ++k)
    addPoint(btVector3(points(0, k), points(1, k), points(2, k)), false);
  recalcLocalAabb();
  const std::size_t n = static_cast<std::size_t>(points.cols());
  const std::size_t padded = (n + 7) / 8 * 8;
  xs_.resize(padded);
  ys_.resize(padded);
  zs_.resize(padded);
  for (std::size_t i = 0; i < padded; ++i) {
    const auto k = static_cast<Eigen::Index>(i < n ? i : 0);
    xs_[i] = points(0, k);
    ys_[i] = points(1, k);
    zs_[i] = points(2, k);
  }
}

int HullShape::farthest_vertex(const btVector3& direction) const {
  const __m128 dx = _mm_set1_ps(direction.x());
  const __m128 dy = _mm_set1_ps(direction.y());
  const __m128 dz = _mm_set1_ps(direction.z());
  auto dots = [&](std::size_t i) {
    return _mm_add_ps(
        _mm_add_ps(_mm_mul_ps(_mm_loadu_ps(&xs_[i]), dx), _mm_mul_ps(_mm_loadu_ps(&ys_[i]), dy)),
        _mm_mul_ps(_mm_loadu_ps(&zs_[i]), dz));
  };
  // Two independent accumulators (vertices 8j…8j+3 and 8j+4…8j+7), so the loop is not one
  // long dependency chain. Each lane keeps its first maximum: it moves only on a strictly
  // greater dot product, as Bullet's loop does.
  __m128 best_a = _mm_set1_ps(-SIMD_INFINITY), best_b = best_a;
  __m128i at_a = _mm_set1_epi32(-1), at_b = at_a;
  __m128i index_a = _mm_setr_epi32(0, 1, 2, 3), index_b = _mm_setr_epi32(4, 5, 6, 7);
  const __m128i eight = _mm_set1_epi32(8);
  auto keep = [](__m128 dot, __m128& best, __m128i& at, __m128i index) {
    const __m128i greater = _mm_castps_si128(_mm_cmpgt_ps(dot, best));
    at = _mm_or_si128(_mm_and_si128(greater, index), _mm_andnot_si128(greater, at));
    best = _mm_max_ps(dot, best);  // dot where greater, else best: the same value either way
  };
  for (std::size_t i = 0; i < xs_.size(); i += 8) {
    keep(dots(i), best_a, at_a, index_a);
    keep(dots(i + 4), best_b, at_b, index_b);
    index_a = _mm_add_epi32(index_a, eight);
    index_b = _mm_add_epi32(index_b, eight);
  }
  alignas(16) float value[8];
  alignas(16) int at[8];
  _mm_store_ps(value, best_a);
  _mm_store_ps(value + 4, best_b);
  _mm_store_si128(reinterpret_cast<__m128i*>(at), at_a);
  _mm_store_si128(reinterpret_cast<__m128i*>(at + 4), at_b);
  // Across lanes: the largest value, and of equal values the earliest vertex.
  int lane = 0;
  for (int l = 1; l < 8; ++l)
    if (value[l] > value[lane] || (value[l] == value[lane] && at[l] >= 0 && at[l] < at[lane]))
      lane = l;
  return at[lane];
}

btVector3 HullShape::localGetSupportingVertexWithoutMargin(const btVector3& direction) const {
  const int k = farthest_vertex(direction * m_localScaling);
  return k < 0 ? btVector3(0, 0, 0) : getUnscaledPoints()[k] * m_localScaling;
}

// Bullet's hull path (btConvexShape::localGetSupportVertexNonVirtual): the direction is
// normalised before the scan, not only for the margin.
btVector3 HullShape::localGetSupportingVertex(const btVector3& direction) const {
  btVector3 unit = direction;
  if (unit.length2() < SIMD_EPSILON * SIMD_EPSILON) unit.setValue(-1, -1, -1);
  unit.normalize();
  return localGetSupportingVertexWithoutMargin(unit) + getMargin() * unit;
}

}  // namespace graspd::bullet
