// hull_shape.cpp — the vectorised support-vertex scans: SSE2 (part of every x86-64 processor)
// and AVX2, the wider chosen once where the processor runs it. (An AVX-512 scan was slower on
// the drill's pieces, 15–64 vertices: padded to 16 it scans more, and its 16 lanes take longer
// to reduce; on bench_grasps --object drill it was 4% slower than this AVX2 scan.)
//
// Built with -ffp-contract=off (physics/CMakeLists.txt): a fused multiply-add would round the
// dot products differently from Bullet's loop and pick another vertex on near-ties. Every scan
// computes each vertex's (x·dx + y·dy) + z·dz with the same separate IEEE operations, keeps per
// lane the first strictly greater value, and reduces the lanes to the largest value and, of
// equal ones, the smallest index: the global first maximum, whatever the lane count.
#include "physics/simulation/hull_shape.h"

#include <immintrin.h>

#include <cstdint>
#include <stdexcept>

namespace graspd::bullet {
namespace {

constexpr std::size_t kPadding = 8;  // the vertices each loop iteration scans

// Lanes a and b merged: b's value where it is larger, or equal with a smaller index (indices
// compared unsigned, so a lane that never took a vertex, index −1 and value −∞, loses to any).
inline void merge_lanes(__m128& value, __m128i& at, __m128 other_value, __m128i other_at) {
  const __m128i sign = _mm_set1_epi32(INT32_MIN);
  const __m128i smaller_index =
      _mm_cmplt_epi32(_mm_xor_si128(other_at, sign), _mm_xor_si128(at, sign));
  const __m128i take = _mm_or_si128(
      _mm_castps_si128(_mm_cmpgt_ps(other_value, value)),
      _mm_and_si128(_mm_castps_si128(_mm_cmpeq_ps(other_value, value)), smaller_index));
  value = _mm_or_ps(_mm_and_ps(_mm_castsi128_ps(take), other_value),
                    _mm_andnot_ps(_mm_castsi128_ps(take), value));
  at = _mm_or_si128(_mm_and_si128(take, other_at), _mm_andnot_si128(take, at));
}

// Four lanes to one: the index of the first maximum.
inline int reduce_lanes(__m128 value, __m128i at) {
  merge_lanes(value, at, _mm_movehl_ps(value, value), _mm_unpackhi_epi64(at, at));
  merge_lanes(value, at, _mm_shuffle_ps(value, value, 1), _mm_shuffle_epi32(at, 1));
  return _mm_cvtsi128_si32(at);
}

// One lane's step: vertex `index` where its dot product is strictly greater. `best` takes the
// maximum, which is the dot product where it is greater and `best` otherwise either way.
inline void keep_sse2(__m128 dot, __m128& best, __m128i& at, __m128i index) {
  const __m128i greater = _mm_castps_si128(_mm_cmpgt_ps(dot, best));
  at = _mm_or_si128(_mm_and_si128(greater, index), _mm_andnot_si128(greater, at));
  best = _mm_max_ps(dot, best);
}

int scan_sse2(const float* xs, const float* ys, const float* zs, std::size_t count,
              const btVector3& d) {
  const __m128 dx = _mm_set1_ps(d.x()), dy = _mm_set1_ps(d.y()), dz = _mm_set1_ps(d.z());
  auto dots = [&](std::size_t i) {
    return _mm_add_ps(
        _mm_add_ps(_mm_mul_ps(_mm_loadu_ps(xs + i), dx), _mm_mul_ps(_mm_loadu_ps(ys + i), dy)),
        _mm_mul_ps(_mm_loadu_ps(zs + i), dz));
  };
  // Two independent accumulators, so the loop is not one long dependency chain.
  __m128 best_a = _mm_set1_ps(-SIMD_INFINITY), best_b = best_a;
  __m128i at_a = _mm_set1_epi32(-1), at_b = at_a;
  __m128i index_a = _mm_setr_epi32(0, 1, 2, 3), index_b = _mm_setr_epi32(4, 5, 6, 7);
  const __m128i eight = _mm_set1_epi32(8);
  for (std::size_t i = 0; i < count; i += 8) {
    keep_sse2(dots(i), best_a, at_a, index_a);
    keep_sse2(dots(i + 4), best_b, at_b, index_b);
    index_a = _mm_add_epi32(index_a, eight);
    index_b = _mm_add_epi32(index_b, eight);
  }
  merge_lanes(best_a, at_a, best_b, at_b);
  return reduce_lanes(best_a, at_a);
}

#if defined(__GNUC__)
__attribute__((target("avx2"))) int scan_avx2(const float* xs, const float* ys, const float* zs,
                                              std::size_t count, const btVector3& d) {
  const __m256 dx = _mm256_set1_ps(d.x()), dy = _mm256_set1_ps(d.y()), dz = _mm256_set1_ps(d.z());
  __m256 best = _mm256_set1_ps(-SIMD_INFINITY);
  __m256i at = _mm256_set1_epi32(-1);
  __m256i index = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  const __m256i eight = _mm256_set1_epi32(8);
  for (std::size_t i = 0; i < count; i += 8) {
    const __m256 dot = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(_mm256_loadu_ps(xs + i), dx),
                                                   _mm256_mul_ps(_mm256_loadu_ps(ys + i), dy)),
                                     _mm256_mul_ps(_mm256_loadu_ps(zs + i), dz));
    const __m256 greater = _mm256_cmp_ps(dot, best, _CMP_GT_OQ);
    at = _mm256_castps_si256(
        _mm256_blendv_ps(_mm256_castsi256_ps(at), _mm256_castsi256_ps(index), greater));
    best = _mm256_max_ps(dot, best);
    index = _mm256_add_epi32(index, eight);
  }
  __m128 value = _mm256_castps256_ps128(best);
  __m128i lanes = _mm256_castsi256_si128(at);
  merge_lanes(value, lanes, _mm256_extractf128_ps(best, 1), _mm256_extracti128_si256(at, 1));
  return reduce_lanes(value, lanes);
}

#endif

}  // namespace

HullShape::ScanFunction HullShape::scan_function(Scan scan) {
#if defined(__GNUC__)
  if (scan == Scan::avx2) return scan_avx2;
#endif
  (void)scan;
  return scan_sse2;
}

std::vector<HullShape::Scan> HullShape::available_scans() {
  std::vector<Scan> scans = {Scan::sse2};
#if defined(__GNUC__)
  if (__builtin_cpu_supports("avx2")) scans.push_back(Scan::avx2);
#endif
  return scans;
}

HullShape::HullShape(const Eigen::Matrix3Xf& points) {
  static const ScanFunction widest = scan_function(available_scans().back());
  scan_ = widest;
  if (points.cols() < 1) throw std::invalid_argument("HullShape: no points");
  m_shapeType = CUSTOM_POLYHEDRAL_SHAPE_TYPE;  // so Bullet calls the overrides below
  for (Eigen::Index k = 0; k < points.cols(); ++k)
    addPoint(btVector3(points(0, k), points(1, k), points(2, k)), false);
  recalcLocalAabb();
  const std::size_t n = static_cast<std::size_t>(points.cols());
  const std::size_t padded = (n + kPadding - 1) / kPadding * kPadding;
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

void HullShape::setLocalScaling(const btVector3& scaling) {
  unit_scaling_ = scaling == btVector3(1, 1, 1);  // first: the base recomputes the AABB
  btConvexHullShape::setLocalScaling(scaling);
}

int HullShape::farthest_vertex(const btVector3& direction, Scan scan) const {
  return scan_function(scan)(xs_.data(), ys_.data(), zs_.data(), xs_.size(), direction);
}

// With unit scaling the multiplications by it change no bit (x · 1 = x), so they are skipped.
btVector3 HullShape::localGetSupportingVertexWithoutMargin(const btVector3& direction) const {
  if (unit_scaling_) {
    const int k = scan_(xs_.data(), ys_.data(), zs_.data(), xs_.size(), direction);
    return k < 0 ? btVector3(0, 0, 0) : getUnscaledPoints()[k];
  }
  const int k = scan_(xs_.data(), ys_.data(), zs_.data(), xs_.size(), direction * m_localScaling);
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
