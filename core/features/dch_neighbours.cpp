// dch_neighbours.cpp — gathering a cell's 3 × 3 × 3 block and collecting one point's
// neighbours from it (AVX-512, AVX2 and portable compaction, identical results).
#include <algorithm>
#include <array>

#include "core/common/fast_math.h"
#include "core/features/dch_kernel.h"
#if defined(GRASPD_X86_VECTOR_PATHS)
#include <immintrin.h>
#endif

namespace graspd::dch_kernel {

void gather_block(const RadiusGrid& grid, const PointCloud& cloud, std::uint32_t cell,
                  Block& block) {
  std::array<std::uint32_t, 27> cells{};
  const int count = grid.neighbour_cells(cell, cells);
  const auto& order = grid.point_order();
  std::size_t total = 0;
  for (int c = 0; c < count; ++c) {
    const auto& range = grid.cells()[cells[static_cast<std::size_t>(c)]];
    total += range.end - range.begin;
  }
  for (auto* v : {&block.x, &block.y, &block.z, &block.nx, &block.ny, &block.nz})
    grow_to(*v, total);
  std::size_t k = 0;
  for (int c = 0; c < count; ++c) {
    const auto& range = grid.cells()[cells[static_cast<std::size_t>(c)]];
    for (std::uint32_t s = range.begin; s < range.end; ++s) {
      const float* p = cloud.points.col(order[s]).data();
      const float* n = cloud.normals.col(order[s]).data();
      // A point with an unknown normal has no normal to turn: it is nobody's neighbour.
      if (normal_is_missing(n)) continue;
      block.x[k] = p[0];
      block.y[k] = p[1];
      block.z[k] = p[2];
      block.nx[k] = n[0];
      block.ny[k] = n[1];
      block.nz[k] = n[2];
      ++k;
    }
  }
  block.size = k;
}

namespace {

GRASPD_VECTOR_CLONES void squared_distances(std::size_t m, const float* __restrict x,
                                            const float* __restrict y, const float* __restrict z,
                                            float px, float py, float pz, float* __restrict d2) {
  for (std::size_t k = 0; k < m; ++k) {
    const float ex = x[k] - px, ey = y[k] - py, ez = z[k] - pz;
    d2[k] = ex * ex + ey * ey + ez * ez;
  }
}

#if defined(GRASPD_X86_VECTOR_PATHS)
// AVX-512 version of the compaction below: 16 candidates per step, kept lanes packed with
// vcompressps. Same arithmetic in the same order (no FMA), so the same neighbours and values.
__attribute__((target("avx512f"))) std::size_t collect_avx512(const Block& block,
                                                              const Eigen::Vector3f& p,
                                                              float radius_sq, Neighbourhood& nb) {
  const std::size_t m = block.size;
  const __m512 px = _mm512_set1_ps(p.x()), py = _mm512_set1_ps(p.y()), pz = _mm512_set1_ps(p.z());
  const __m512 r2 = _mm512_set1_ps(radius_sq);
  std::size_t count = 0;
  for (std::size_t k = 0; k < m; k += 16) {
    const std::size_t lanes = std::min<std::size_t>(16, m - k);
    const __mmask16 valid = static_cast<__mmask16>((1u << lanes) - 1u);
    const __m512 ex = _mm512_sub_ps(_mm512_maskz_loadu_ps(valid, block.x.data() + k), px);
    const __m512 ey = _mm512_sub_ps(_mm512_maskz_loadu_ps(valid, block.y.data() + k), py);
    const __m512 ez = _mm512_sub_ps(_mm512_maskz_loadu_ps(valid, block.z.data() + k), pz);
    const __m512 d2 = _mm512_add_ps(_mm512_add_ps(_mm512_mul_ps(ex, ex), _mm512_mul_ps(ey, ey)),
                                    _mm512_mul_ps(ez, ez));
    const __mmask16 keep = _mm512_mask_cmp_ps_mask(valid, d2, r2, _CMP_LT_OQ);
    _mm512_storeu_ps(nb.dx.data() + count, _mm512_maskz_compress_ps(keep, ex));
    _mm512_storeu_ps(nb.dy.data() + count, _mm512_maskz_compress_ps(keep, ey));
    _mm512_storeu_ps(nb.dz.data() + count, _mm512_maskz_compress_ps(keep, ez));
    _mm512_storeu_ps(
        nb.qnx.data() + count,
        _mm512_maskz_compress_ps(keep, _mm512_maskz_loadu_ps(valid, block.nx.data() + k)));
    _mm512_storeu_ps(
        nb.qny.data() + count,
        _mm512_maskz_compress_ps(keep, _mm512_maskz_loadu_ps(valid, block.ny.data() + k)));
    _mm512_storeu_ps(
        nb.qnz.data() + count,
        _mm512_maskz_compress_ps(keep, _mm512_maskz_loadu_ps(valid, block.nz.data() + k)));
    count += static_cast<std::size_t>(__builtin_popcount(keep));
  }
  return count;
}

bool have_avx512() {
#if defined(GRASPD_FORCE_AVX2)
  return false;
#else
  static const bool supported = __builtin_cpu_supports("avx512f");
  return supported;
#endif
}

// For each 8-lane keep mask, the lanes to gather so that the kept ones come first, in order.
struct PackTable {
  alignas(32) std::uint32_t lanes[256][8];
  PackTable() {
    for (unsigned mask = 0; mask < 256; ++mask) {
      unsigned next = 0;
      for (unsigned lane = 0; lane < 8; ++lane)
        if (mask & (1u << lane)) lanes[mask][next++] = lane;
      while (next < 8) lanes[mask][next++] = 0;
    }
  }
};

// AVX2 version for processors without AVX-512: 8 candidates per step, the kept lanes packed by
// a permutation from PackTable. The same arithmetic in the same order (no FMA: the target
// enables AVX2 only), so the same neighbours and values as the portable loop.
__attribute__((target("avx2"))) std::size_t collect_avx2(const Block& block,
                                                         const Eigen::Vector3f& p, float radius_sq,
                                                         Neighbourhood& nb) {
  static const PackTable table;
  const std::size_t m = block.size;
  const __m256 px = _mm256_set1_ps(p.x()), py = _mm256_set1_ps(p.y()), pz = _mm256_set1_ps(p.z());
  const __m256 r2 = _mm256_set1_ps(radius_sq);
  const __m256i lane_index = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  std::size_t count = 0;
  // (Written out: a lambda would not inherit the function's target.)
  for (std::size_t k = 0; k < m; k += 8) {
    const auto lanes = static_cast<int>(std::min<std::size_t>(8, m - k));
    // Lanes past the block's end load 0 and are never kept.
    const __m256i valid = _mm256_cmpgt_epi32(_mm256_set1_epi32(lanes), lane_index);
    const __m256 ex = _mm256_sub_ps(_mm256_maskload_ps(block.x.data() + k, valid), px);
    const __m256 ey = _mm256_sub_ps(_mm256_maskload_ps(block.y.data() + k, valid), py);
    const __m256 ez = _mm256_sub_ps(_mm256_maskload_ps(block.z.data() + k, valid), pz);
    const __m256 d2 = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(ex, ex), _mm256_mul_ps(ey, ey)),
                                    _mm256_mul_ps(ez, ez));
    const int keep = _mm256_movemask_ps(
        _mm256_and_ps(_mm256_cmp_ps(d2, r2, _CMP_LT_OQ), _mm256_castsi256_ps(valid)));
    const __m256i order = _mm256_load_si256(reinterpret_cast<const __m256i*>(table.lanes[keep]));
    _mm256_storeu_ps(nb.dx.data() + count, _mm256_permutevar8x32_ps(ex, order));
    _mm256_storeu_ps(nb.dy.data() + count, _mm256_permutevar8x32_ps(ey, order));
    _mm256_storeu_ps(nb.dz.data() + count, _mm256_permutevar8x32_ps(ez, order));
    _mm256_storeu_ps(
        nb.qnx.data() + count,
        _mm256_permutevar8x32_ps(_mm256_maskload_ps(block.nx.data() + k, valid), order));
    _mm256_storeu_ps(
        nb.qny.data() + count,
        _mm256_permutevar8x32_ps(_mm256_maskload_ps(block.ny.data() + k, valid), order));
    _mm256_storeu_ps(
        nb.qnz.data() + count,
        _mm256_permutevar8x32_ps(_mm256_maskload_ps(block.nz.data() + k, valid), order));
    count += static_cast<std::size_t>(__builtin_popcount(static_cast<unsigned>(keep)));
  }
  return count;
}

bool have_avx2() {
  static const bool supported = __builtin_cpu_supports("avx2");
  return supported;
}
#endif

}  // namespace

void collect_neighbours(const Block& block, const Eigen::Vector3f& p, float radius_sq,
                        Neighbourhood& nb) {
  const std::size_t m = block.size;
  // +16: the vector paths store whole registers (16 lanes AVX-512, 8 AVX2) past the last kept
  // element.
  for (auto* v : {&nb.dx, &nb.dy, &nb.dz, &nb.qnx, &nb.qny, &nb.qnz}) grow_to(*v, m + 16);
#if defined(GRASPD_X86_VECTOR_PATHS)
  if (have_avx512()) {
    nb.size = collect_avx512(block, p, radius_sq, nb);
    return;
  }
  if (have_avx2()) {
    nb.size = collect_avx2(block, p, radius_sq, nb);
    return;
  }
#endif
  collect_neighbours_portable(block, p, radius_sq, nb);
}

bool collect_neighbours_avx2(const Block& block, const Eigen::Vector3f& p, float radius_sq,
                             Neighbourhood& nb) {
#if defined(GRASPD_X86_VECTOR_PATHS)
  if (!have_avx2()) return false;
  for (auto* v : {&nb.dx, &nb.dy, &nb.dz, &nb.qnx, &nb.qny, &nb.qnz}) grow_to(*v, block.size + 16);
  nb.size = collect_avx2(block, p, radius_sq, nb);
  return true;
#else
  (void)block, (void)p, (void)radius_sq, (void)nb;
  return false;
#endif
}

bool collect_neighbours_is_vectorised() {
#if defined(GRASPD_X86_VECTOR_PATHS)
  return have_avx512() || have_avx2();
#else
  return false;
#endif
}

void collect_neighbours_portable(const Block& block, const Eigen::Vector3f& p, float radius_sq,
                                 Neighbourhood& nb) {
  const std::size_t m = block.size;
  for (auto* v : {&nb.dx, &nb.dy, &nb.dz, &nb.qnx, &nb.qny, &nb.qnz}) grow_to(*v, m + 16);
  grow_to(nb.squared_distance, m);
  if (nb.selected.size() < m) nb.selected.resize(m);
  squared_distances(m, block.x.data(), block.y.data(), block.z.data(), p.x(), p.y(), p.z(),
                    nb.squared_distance.data());
  // Branch-free compaction of the indices: the slot advances only for kept candidates.
  std::uint32_t* selected = nb.selected.data();
  const float* d2 = nb.squared_distance.data();
  std::size_t count = 0;
  for (std::size_t k = 0; k < m; ++k) {
    selected[count] = static_cast<std::uint32_t>(k);
    count += d2[k] < radius_sq ? 1u : 0u;
  }
  for (std::size_t i = 0; i < count; ++i) {
    const std::uint32_t k = selected[i];
    nb.dx[i] = block.x[k] - p.x();
    nb.dy[i] = block.y[k] - p.y();
    nb.dz[i] = block.z[k] - p.z();
    nb.qnx[i] = block.nx[k];
    nb.qny[i] = block.ny[k];
    nb.qnz[i] = block.nz[k];
  }
  nb.size = count;
}

}  // namespace graspd::dch_kernel
