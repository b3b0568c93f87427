// dch_kernel.cpp — DCH inner loops after the neighbours are collected (dch_neighbours.cpp):
// the projection into the tangent frame and the per-band statistics, written as flat loops over
// float arrays so that the compiler vectorises them (no calls, no data-dependent branches).
#include "core/features/dch_kernel.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/common/fast_math.h"

namespace graspd::dch_kernel {
namespace {
constexpr float kPi = 3.14159265358979323846f;
constexpr float kSignEpsilon = 1e-7f;           // |d_j·n_q| at or below this gives θ = 0 (or π)
constexpr float kAboveMinusOne = -0.99999994f;  // the float just above −1
constexpr int kPresetBins = 9;  // the published 20° histogram has a specialised, fused loop
}  // namespace

// GCC honours __restrict only on function parameters, hence the flat helper signatures.
GRASPD_VECTOR_CLONES void project_loop(std::size_t m, const float* __restrict e1,
                                       const float* __restrict e2, const float* __restrict n,
                                       const float* __restrict dx, const float* __restrict dy,
                                       const float* __restrict dz, const float* __restrict qx,
                                       const float* __restrict qy, const float* __restrict qz,
                                       float* __restrict u, float* __restrict v,
                                       float* __restrict a, float* __restrict b,
                                       float* __restrict c, float* __restrict angle) {
  const float e1x = e1[0], e1y = e1[1], e1z = e1[2];
  const float e2x = e2[0], e2y = e2[1], e2z = e2[2];
  const float nx = n[0], ny = n[1], nz = n[2];
  for (std::size_t k = 0; k < m; ++k) {
    u[k] = e1x * dx[k] + e1y * dy[k] + e1z * dz[k];
    v[k] = e2x * dx[k] + e2y * dy[k] + e2z * dz[k];
    a[k] = e1x * qx[k] + e1y * qy[k] + e1z * qz[k];
    b[k] = e2x * qx[k] + e2y * qy[k] + e2z * qz[k];
    const float dot = nx * qx[k] + ny * qy[k] + nz * qz[k];
    const float cx = ny * qz[k] - nz * qy[k];
    const float cy = nz * qx[k] - nx * qz[k];
    const float cz = nx * qy[k] - ny * qx[k];
    c[k] = dot;
    angle[k] = atan2_nonneg(std::sqrt(cx * cx + cy * cy + cz * cz), dot);
  }
}

void project_neighbours(const Eigen::Vector3f& n, const TangentFrame& base, Neighbourhood& nb) {
  const std::size_t m = nb.size;
  for (auto* v : {&nb.u, &nb.v, &nb.a, &nb.b, &nb.cos_angle, &nb.angle}) grow_to(*v, m);
  project_loop(m, base.e1.data(), base.e2.data(), n.data(), nb.dx.data(), nb.dy.data(),
               nb.dz.data(), nb.qnx.data(), nb.qny.data(), nb.qnz.data(), nb.u.data(), nb.v.data(),
               nb.a.data(), nb.b.data(), nb.cos_angle.data(), nb.angle.data());
}

namespace {

// Bin of a histogram coordinate t = (θ − angle_min)/bin_width, or `discard` when not counted.
// Truncation toward zero (the published code) admits t ∈ (−1, 0) into bin 0; floor binning
// needs t ≥ 0. The range check happens in float, so the integer conversion never overflows.
template <bool kTruncate>
inline std::int32_t histogram_bin(float t, float bins, std::int32_t discard) {
  const float lowest = kTruncate ? kAboveMinusOne : 0.0f;
  const bool keep = (t >= lowest) & (t < bins);
  const float safe = keep ? t : 0.0f;
  std::int32_t index = static_cast<std::int32_t>(safe);  // toward zero
  if constexpr (!kTruncate) index = static_cast<float>(index) > safe ? index - 1 : index;
  return keep ? index : discard;
}

// θ depends on the band only through its sign, so each neighbour's three possible bins
// (θ = +angle, −angle, or the flat value 0/π) are computed once per point, not once per band.
template <bool kTruncate>
GRASPD_VECTOR_CLONES void histogram_bins(std::size_t m, const float* __restrict angle,
                                         const float* __restrict c, float angle_min,
                                         float bin_width, float bins, std::int32_t discard,
                                         std::int32_t* __restrict bin_positive,
                                         std::int32_t* __restrict bin_negative,
                                         std::int32_t* __restrict bin_flat) {
  for (std::size_t k = 0; k < m; ++k) {
    const float magnitude = angle[k];
    const float flat = c[k] < 0.0f ? kPi : 0.0f;
    bin_positive[k] = histogram_bin<kTruncate>((magnitude - angle_min) / bin_width, bins, discard);
    bin_negative[k] = histogram_bin<kTruncate>((-magnitude - angle_min) / bin_width, bins, discard);
    bin_flat[k] = histogram_bin<kTruncate>((flat - angle_min) / bin_width, bins, discard);
  }
}

// Histogram statistic: the bin of neighbour k in the band along (cj, sj), or `discard` when it
// is not a member. θ's sign picks one of the neighbour's three precomputed bins.
template <bool kHalfLine>
inline std::int32_t band_slot(std::size_t k, float cj, float sj, float half_width,
                              std::int32_t discard, const float* __restrict u,
                              const float* __restrict v, const float* __restrict a,
                              const float* __restrict b,
                              const std::int32_t* __restrict bin_positive,
                              const std::int32_t* __restrict bin_negative,
                              const std::int32_t* __restrict bin_flat) {
  const float perpendicular = cj * v[k] - sj * u[k];
  const float forward = cj * u[k] + sj * v[k];
  const float along = cj * a[k] + sj * b[k];
  // Full-line bands: the outward direction is the half of the line that q lies on.
  const float dn = (!kHalfLine && forward < 0.0f) ? -along : along;
  const bool member = (std::fabs(perpendicular) <= half_width) & (!kHalfLine | (forward >= 0.0f));
  // All three loaded unconditionally, so the selects vectorise.
  const std::int32_t positive = bin_positive[k], negative = bin_negative[k], flat = bin_flat[k];
  const std::int32_t signed_bin =
      std::fabs(dn) <= kSignEpsilon ? flat : (dn > 0.0f ? positive : negative);
  return member ? signed_bin : discard;
}

// One band, any bin count: every neighbour's bin (or `discard`), counted afterwards.
template <bool kHalfLine>
GRASPD_VECTOR_CLONES void histogram_band(std::size_t m, float cj, float sj, float half_width,
                                         std::int32_t discard, const float* __restrict u,
                                         const float* __restrict v, const float* __restrict a,
                                         const float* __restrict b,
                                         const std::int32_t* __restrict bin_positive,
                                         const std::int32_t* __restrict bin_negative,
                                         const std::int32_t* __restrict bin_flat,
                                         std::int32_t* __restrict bin) {
  for (std::size_t k = 0; k < m; ++k)
    bin[k] = band_slot<kHalfLine>(k, cj, sj, half_width, discard, u, v, a, b, bin_positive,
                                  bin_negative, bin_flat);
}

// One band of the published 9-bin histogram, counted in the loop: nine running sums that the
// compiler keeps in vector registers (one compare-and-add per bin per neighbour), so no bin
// index is stored and re-read. Named scalars, not an array: GCC 12 does not vectorise
// reductions into array elements.
template <bool kHalfLine>
GRASPD_VECTOR_CLONES void histogram_band_counts9(
    std::size_t m, float cj, float sj, float half_width, const float* __restrict u,
    const float* __restrict v, const float* __restrict a, const float* __restrict b,
    const std::int32_t* __restrict bin_positive, const std::int32_t* __restrict bin_negative,
    const std::int32_t* __restrict bin_flat, std::uint32_t* __restrict counts) {
  std::uint32_t c0 = 0, c1 = 0, c2 = 0, c3 = 0, c4 = 0, c5 = 0, c6 = 0, c7 = 0, c8 = 0;
  for (std::size_t k = 0; k < m; ++k) {
    const std::int32_t slot = band_slot<kHalfLine>(k, cj, sj, half_width, 9, u, v, a, b,
                                                   bin_positive, bin_negative, bin_flat);
    c0 += (slot == 0);
    c1 += (slot == 1);
    c2 += (slot == 2);
    c3 += (slot == 3);
    c4 += (slot == 4);
    c5 += (slot == 5);
    c6 += (slot == 6);
    c7 += (slot == 7);
    c8 += (slot == 8);
  }
  counts[0] = c0, counts[1] = c1, counts[2] = c2, counts[3] = c3, counts[4] = c4;
  counts[5] = c5, counts[6] = c6, counts[7] = c7, counts[8] = c8;
}

// Half-line bands of an even count come in opposite pairs, j and j + B/2.
bool has_opposite_bands(const DchParams& params) {
  return params.band_shape == BandShape::half_line && params.band_count % 2 == 0;
}

// Bands j and j + B/2 of the published 9-bin histogram in one pass, for half-line bands and an
// even band count. The second band's direction is exactly the first's negated (fill_descriptor
// builds the table so), and IEEE negation is exact, so its perpendicular distance, forward
// distance and normal projection are exactly the first's negated: one computation serves both
// bands, with membership forward ≤ 0 and the signs of θ swapped. The counts are packed 8 bits
// per bin into three words per band, bins 0–3, 4–7 and 8 (slot s adds 1 << 8s in its word, one
// variable shift in the vector units; slot 9, not a member, lands in word three's second byte).
// The caller passes at most 255 neighbours, so no bin's byte overflows; integer sums are exact
// in any order, so the counts are those of the one-band loops. θ's sign is chosen as in
// band_slot, written out for the two bands; integer products and comparisons rather than bool
// selects, as GCC 12 does not vectorise conditional increments.
GRASPD_VECTOR_CLONES void histogram_band_pair_packed9(
    std::size_t m, float cj, float sj, float half_width, const float* __restrict u,
    const float* __restrict v, const float* __restrict a, const float* __restrict b,
    const std::int32_t* __restrict bin_positive, const std::int32_t* __restrict bin_negative,
    const std::int32_t* __restrict bin_flat, std::uint32_t* __restrict packed) {
  std::uint32_t f0 = 0, f1 = 0, f2 = 0, g0 = 0, g1 = 0, g2 = 0;
  for (std::size_t k = 0; k < m; ++k) {
    const float perpendicular = cj * v[k] - sj * u[k];
    const float forward = cj * u[k] + sj * v[k];
    const float along = cj * a[k] + sj * b[k];
    const std::int32_t positive = bin_positive[k], negative = bin_negative[k], flat = bin_flat[k];
    const std::int32_t first =
        std::fabs(along) <= kSignEpsilon ? flat : (along > 0.0f ? positive : negative);
    const std::int32_t second =
        std::fabs(along) <= kSignEpsilon ? flat : (along < 0.0f ? positive : negative);
    const std::int32_t s1 =
        (((std::fabs(perpendicular) <= half_width) & (forward >= 0.0f)) ? first : kPresetBins) * 8;
    const std::int32_t s2 =
        (((std::fabs(perpendicular) <= half_width) & (forward <= 0.0f)) ? second : kPresetBins) * 8;
    f0 += (1u << (s1 & 31)) * static_cast<std::uint32_t>(s1 < 32);
    f1 += (1u << (s1 & 31)) * static_cast<std::uint32_t>((s1 >= 32) & (s1 < 64));
    f2 += (1u << (s1 & 31)) * static_cast<std::uint32_t>(s1 >= 64);
    g0 += (1u << (s2 & 31)) * static_cast<std::uint32_t>(s2 < 32);
    g1 += (1u << (s2 & 31)) * static_cast<std::uint32_t>((s2 >= 32) & (s2 < 64));
    g2 += (1u << (s2 & 31)) * static_cast<std::uint32_t>(s2 >= 64);
  }
  packed[0] = f0, packed[1] = f1, packed[2] = f2;
  packed[3] = g0, packed[4] = g1, packed[5] = g2;
}

// The two bands' counts, in blocks of 255 neighbours (see histogram_band_pair_packed9).
void histogram_band_pair_counts9(std::size_t m, float cj, float sj, float half_width,
                                 const float* u, const float* v, const float* a, const float* b,
                                 const std::int32_t* bin_positive, const std::int32_t* bin_negative,
                                 const std::int32_t* bin_flat, std::uint32_t* first_counts,
                                 std::uint32_t* second_counts) {
  constexpr std::size_t kBlock = 255;
  for (int i = 0; i < kPresetBins; ++i) first_counts[i] = second_counts[i] = 0;
  for (std::size_t start = 0; start < m; start += kBlock) {
    std::uint32_t packed[6];
    histogram_band_pair_packed9(std::min(kBlock, m - start), cj, sj, half_width, u + start,
                                v + start, a + start, b + start, bin_positive + start,
                                bin_negative + start, bin_flat + start, packed);
    for (int i = 0; i < kPresetBins; ++i) {
      const auto word = static_cast<std::size_t>(i / 4);
      const int shift = 8 * (i % 4);
      first_counts[i] += (packed[word] >> shift) & 0xffu;
      second_counts[i] += (packed[3 + word] >> shift) & 0xffu;
    }
  }
}

// Mean-angle statistic, one band: each neighbour's signed θ and distance bin (or `discard`).
template <bool kHalfLine>
GRASPD_VECTOR_CLONES void mean_band(std::size_t m, float cj, float sj, float half_width,
                                    float slice, float bins, std::int32_t discard,
                                    const float* __restrict u, const float* __restrict v,
                                    const float* __restrict a, const float* __restrict b,
                                    const float* __restrict c, const float* __restrict angle,
                                    float* __restrict theta, std::int32_t* __restrict bin) {
  for (std::size_t k = 0; k < m; ++k) {
    const float perpendicular = cj * v[k] - sj * u[k];
    const float forward = cj * u[k] + sj * v[k];
    const float along = cj * a[k] + sj * b[k];
    const float dn = (!kHalfLine && forward < 0.0f) ? -along : along;
    const float magnitude = angle[k];  // loaded unconditionally so the select can vectorise
    const float flat = c[k] < 0.0f ? kPi : 0.0f;
    theta[k] = std::fabs(dn) <= kSignEpsilon ? flat : (dn > 0.0f ? magnitude : -magnitude);
    const float t = std::fabs(forward) / slice;
    const bool keep =
        (std::fabs(perpendicular) <= half_width) & (!kHalfLine | (forward >= 0.0f)) & (t < bins);
    bin[k] = keep ? static_cast<std::int32_t>(keep ? t : 0.0f) : discard;
  }
}

// counts[i] = number of k with bin[k] == i, for i in 0…slots−1. One vectorised compare-and-sum
// pass per slot: with ~10 slots this beats scalar increments, whose store-to-load chains
// serialise on the (very common) discard slot.
GRASPD_VECTOR_CLONES void count_bins(std::size_t m, const std::int32_t* __restrict bin,
                                     std::size_t slots, std::uint32_t* __restrict counts) {
  for (std::size_t i = 0; i < slots; ++i) {
    const auto slot = static_cast<std::int32_t>(i);
    std::uint32_t count = 0;
    for (std::size_t k = 0; k < m; ++k) count += bin[k] == slot ? 1u : 0u;
    counts[i] = count;
  }
}

}  // namespace

void prepare_statistic(Neighbourhood& nb, const DchParams& params) {
  if (params.statistic != DchStatistic::histogram) return;
  const std::size_t m = nb.size;
  for (auto* v : {&nb.bin_positive, &nb.bin_negative, &nb.bin_flat, &nb.bin})
    if (v->size() < m) v->resize(m);
  const int bins = dch_bin_count(params);
  const auto run = params.truncate_toward_zero ? histogram_bins<true> : histogram_bins<false>;
  run(m, nb.angle.data(), nb.cos_angle.data(), static_cast<float>(params.angle_min_rad),
      static_cast<float>(params.bin_width_rad), static_cast<float>(bins), bins,
      nb.bin_positive.data(), nb.bin_negative.data(), nb.bin_flat.data());
}

void fill_descriptor(Neighbourhood& nb, const DchParams& params, double offset_rad, float* out) {
  const std::size_t m = nb.size;
  const bool half_line = params.band_shape == BandShape::half_line;
  const bool histogram = params.statistic == DchStatistic::histogram;
  const int per_band = histogram ? dch_bin_count(params) : params.distance_bins;
  const auto slots = static_cast<std::size_t>(per_band) + 1;  // the last slot: not counted
  const double delta = (half_line ? 2.0 * M_PI : M_PI) / params.band_count;
  const auto half_width = static_cast<float>(params.band_half_width_m);

  if (nb.bin.size() < m) nb.bin.resize(m);
  grow_to(nb.theta, m);
  auto& counts = nb.bin_counts;
  counts.resize(slots);
  nb.bin_sums.resize(slots);
  std::int32_t* bin = nb.bin.data();

  // cos/sin of offset + j·Δ by the angle-addition formula in double from a per-thread table:
  // one sincos per descriptor instead of one per band, same float values.
  if (nb.band_table_count != params.band_count || nb.band_table_delta != delta) {
    nb.band_cos.resize(static_cast<std::size_t>(params.band_count));
    nb.band_sin.resize(static_cast<std::size_t>(params.band_count));
    // Opposite pairs j, j + B/2: the second's table entry is the first's negated exactly (not
    // cos((j + B/2)·Δ), which differs in the last bit), so that each pair can be counted in one
    // pass (histogram_band_pair_counts9).
    const int pairs = has_opposite_bands(params) ? params.band_count / 2 : 0;
    for (int j = 0; j < params.band_count; ++j) {
      const auto slot = static_cast<std::size_t>(j);
      const bool opposite = pairs > 0 && j >= pairs;
      nb.band_cos[slot] =
          opposite ? -nb.band_cos[slot - static_cast<std::size_t>(pairs)] : std::cos(j * delta);
      nb.band_sin[slot] =
          opposite ? -nb.band_sin[slot - static_cast<std::size_t>(pairs)] : std::sin(j * delta);
    }
    nb.band_table_count = params.band_count;
    nb.band_table_delta = delta;
  }
  // The counts of band j as its values: shares of the band's members, or the counts. Counts
  // below 2^24 are exact floats, and a float quotient equals the double quotient rounded to
  // float (double rounding is innocuous for division when 53 ≥ 2·24 + 2 bits, Figueroa 1995),
  // so dividing in float gives the published values.
  const auto write_histogram = [&](int j, const std::uint32_t* band_counts) {
    float* band = out + static_cast<std::ptrdiff_t>(j) * per_band;
    std::uint32_t members = 0;
    for (int i = 0; i < per_band; ++i) members += band_counts[i];
    const bool divide = params.normalize_bands && members > 0;
    if (members >= (1u << 24)) {  // beyond exact floats: the division in double
      for (int i = 0; i < per_band; ++i)
        band[i] = static_cast<float>(divide ? double(band_counts[i]) / members : band_counts[i]);
      return;
    }
    const float divisor = divide ? static_cast<float>(members) : 1.0f;
    for (int i = 0; i < per_band; ++i) band[i] = static_cast<float>(band_counts[i]) / divisor;
  };
  const bool paired = histogram && per_band == kPresetBins && has_opposite_bands(params);
  const int pairs = params.band_count / 2;
  std::array<std::uint32_t, kPresetBins> opposite_counts{};
  const double offset_cos = std::cos(offset_rad), offset_sin = std::sin(offset_rad);
  for (int j = 0; j < (paired ? pairs : params.band_count); ++j) {
    const double table_cos = nb.band_cos[static_cast<std::size_t>(j)];
    const double table_sin = nb.band_sin[static_cast<std::size_t>(j)];
    const auto cj = static_cast<float>(offset_cos * table_cos - offset_sin * table_sin);
    const auto sj = static_cast<float>(offset_sin * table_cos + offset_cos * table_sin);
    if (paired) {
      histogram_band_pair_counts9(m, cj, sj, half_width, nb.u.data(), nb.v.data(), nb.a.data(),
                                  nb.b.data(), nb.bin_positive.data(), nb.bin_negative.data(),
                                  nb.bin_flat.data(), counts.data(), opposite_counts.data());
      write_histogram(j, counts.data());
      write_histogram(j + pairs, opposite_counts.data());
      continue;
    }
    float* band = out + static_cast<std::ptrdiff_t>(j) * per_band;
    if (histogram && per_band == kPresetBins) {
      const auto run = half_line ? histogram_band_counts9<true> : histogram_band_counts9<false>;
      run(m, cj, sj, half_width, nb.u.data(), nb.v.data(), nb.a.data(), nb.b.data(),
          nb.bin_positive.data(), nb.bin_negative.data(), nb.bin_flat.data(), counts.data());
    } else if (histogram) {
      const auto run = half_line ? histogram_band<true> : histogram_band<false>;
      run(m, cj, sj, half_width, per_band, nb.u.data(), nb.v.data(), nb.a.data(), nb.b.data(),
          nb.bin_positive.data(), nb.bin_negative.data(), nb.bin_flat.data(), bin);
      count_bins(m, bin, slots - 1, counts.data());  // the discard slot is not needed
    }
    if (histogram) {
      write_histogram(j, counts.data());
    } else {
      const auto run = half_line ? mean_band<true> : mean_band<false>;
      run(m, cj, sj, half_width, static_cast<float>(params.radius_m / params.distance_bins),
          static_cast<float>(per_band), per_band, nb.u.data(), nb.v.data(), nb.a.data(),
          nb.b.data(), nb.cos_angle.data(), nb.angle.data(), nb.theta.data(), bin);
      std::fill(counts.begin(), counts.end(), 0u);
      std::fill(nb.bin_sums.begin(), nb.bin_sums.end(), 0.0);
      for (std::size_t k = 0; k < m; ++k) {
        const auto slot = static_cast<std::size_t>(bin[k]);
        ++counts[slot];
        nb.bin_sums[slot] += nb.theta[k];
      }
      for (int i = 0; i < per_band; ++i) {
        const auto slot = static_cast<std::size_t>(i);
        band[i] = counts[slot] > 0 ? static_cast<float>(nb.bin_sums[slot] / counts[slot])
                                   : params.empty_bin_value;
      }
    }
  }
}

}  // namespace graspd::dch_kernel
