// fast_math.h — inline, branch-free float functions that compilers vectorise.
//
// atan2_nonneg: atan2(y, x) for y ≥ 0, result in [0, π]. Octant reduction to [0, 1], then the
// classic tan(π/8) split and a degree-9 odd polynomial (Cephes' atanf coefficients); maximum
// error about 2 ulp of float, checked against std::atan2 in tests. std::atan2 is 5–10× slower
// and, being a library call, blocks vectorisation of the DCH inner loops.
#pragma once

#include <cmath>

// The x86-64 vector paths (AVX-512 and AVX2 clones here, the AVX-512 and AVX2 neighbour
// compactions in dch_neighbours.cpp).
// GRASPD_BASELINE_ONLY leaves them out: the reference build that tests/core/dch_digest.cpp
// compares the vector paths with, bit for bit. GRASPD_FORCE_AVX2 builds the AVX2 versions
// alone, without dispatch (the digest build that runs them on an AVX-512 processor).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(GRASPD_BASELINE_ONLY)
#define GRASPD_X86_VECTOR_PATHS 1
#endif

// Marks a hot loop to be compiled three times, for AVX-512, AVX2 and baseline x86-64, with the
// choice made once at load time. GCC's avx512f target enables FMA, so the files that use this
// are built with -ffp-contract=off (GRASPD_KERNEL_OPTIONS, core/CMakeLists.txt): every version
// performs the same IEEE operations and gives bit-identical results. GCC only: clang 14 (the
// sanitizer build) cannot clone templates.
#if defined(GRASPD_X86_VECTOR_PATHS) && defined(GRASPD_FORCE_AVX2) && !defined(__clang__)
#define GRASPD_VECTOR_CLONES __attribute__((target("avx2")))
#elif defined(GRASPD_X86_VECTOR_PATHS) && !defined(__clang__)
#define GRASPD_VECTOR_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define GRASPD_VECTOR_CLONES
#endif

namespace graspd {

inline float atan2_nonneg(float y, float x) {
  constexpr float kPi = 3.14159265358979f, kHalfPi = 1.57079632679490f;
  constexpr float kQuarterPi = 0.785398163397448f, kTanPi8 = 0.414213562373095f;
  // Written without bool temporaries: GCC 12 vectorises float selects, not bool ones.
  const float ax = std::fabs(x);
  const float num = y > ax ? ax : y;
  const float den = y > ax ? y : ax;
  const float t = num / (den > 0.0f ? den : 1.0f);  // t ∈ [0, 1]; y = x = 0 gives 0
  const float r = t > kTanPi8 ? (t - 1.0f) / (t + 1.0f) : t;
  const float z = r * r;
  const float poly = (((8.05374449538e-2f * z - 1.38776856032e-1f) * z + 1.99777106478e-1f) * z -
                      3.33329491539e-1f) *
                         z * r +
                     r;
  const float octant = (t > kTanPi8 ? kQuarterPi : 0.0f) + poly;
  const float quadrant = y > ax ? kHalfPi - octant : octant;
  return x < 0.0f ? kPi - quadrant : quadrant;
}

}  // namespace graspd
