// dch_kernel.h — the DCH inner loops (private to core/features; used by dch.cpp): collecting
// neighbours (dch_neighbours.cpp), projecting them and the per-band statistics (dch_kernel.cpp).
//
// A Block is a structure-of-arrays copy of the points of the 3 × 3 × 3 grid cells around one
// cell; a Neighbourhood holds one target point's neighbours, with every band-independent
// quantity precomputed in a base tangent frame so that each band and each roll angle costs one
// vectorisable pass. All buffers are reused between targets: one Block and one Neighbourhood
// per thread, no allocation in the steady state.
#pragma once

#include <cstdint>
#include <vector>

#include "core/features/dch.h"
#include "core/features/reference_frame.h"
#include "core/search/radius_grid.h"

namespace graspd::dch_kernel {

// Grows (never shrinks) a scratch buffer to at least n elements: the kernels write it by
// index, and a buffer reused across points keeps its largest size, so steady state allocates
// nothing.
inline void grow_to(std::vector<float>& v, std::size_t n) {
  if (v.size() < n) v.resize(n);
}

struct Block {
  std::vector<float> x, y, z, nx, ny, nz;
  std::size_t size = 0;
};

struct Neighbourhood {
  std::vector<float> dx, dy, dz;     // q − p, cloud frame
  std::vector<float> qnx, qny, qnz;  // n_q
  std::vector<float> u, v;           // q − p along base e1, e2
  std::vector<float> a, b;           // n_q·e1, n_q·e2
  std::vector<float> cos_angle;      // n·n_q
  std::vector<float> angle;          // atan2(|n × n_q|, n·n_q) ∈ [0, π]
  std::size_t size = 0;
  // Candidate scratch for collect_neighbours.
  std::vector<float> squared_distance;
  std::vector<std::uint32_t> selected;
  // Per-band scratch for fill_descriptor.
  std::vector<std::int32_t> bin;
  std::vector<std::int32_t> bin_positive, bin_negative, bin_flat;  // histogram: θ = ±angle, flat
  std::vector<float> theta;
  std::vector<double> bin_sums;
  std::vector<std::uint32_t> bin_counts;
  std::vector<double> band_cos, band_sin;  // cos/sin(j·Δ); opposite bands: exact negations
  int band_table_count = 0;
  double band_table_delta = 0.0;
};

// Copies the points of the cells around `cell` (centre included) into `block`, leaving out
// points whose normal is missing.
void gather_block(const RadiusGrid& grid, const PointCloud& cloud, std::uint32_t cell,
                  Block& block);

// Keeps the block points with |q − p|² < radius_sq (float arithmetic), in block order. Uses
// AVX-512 when the processor has it, else AVX2; collect_neighbours_portable is the baseline
// path, with identical results (tests compare them).
void collect_neighbours(const Block& block, const Eigen::Vector3f& p, float radius_sq,
                        Neighbourhood& nb);
void collect_neighbours_portable(const Block& block, const Eigen::Vector3f& p, float radius_sq,
                                 Neighbourhood& nb);
// The AVX2 path alone (collect_neighbours prefers AVX-512), for comparing it with the portable
// one on any processor with AVX2; false, and `nb` untouched, without it.
bool collect_neighbours_avx2(const Block& block, const Eigen::Vector3f& p, float radius_sq,
                             Neighbourhood& nb);
// Whether collect_neighbours takes a vector path (AVX-512 or AVX2) on this processor (else it
// is the portable one, and comparing the two proves nothing).
bool collect_neighbours_is_vectorised();

// Fills u, v, a, b, cos_angle and angle for the base frame.
void project_neighbours(const Eigen::Vector3f& n, const TangentFrame& base, Neighbourhood& nb);

// Per-point, band-independent part of the statistic (histogram bins for ±θ); call after
// project_neighbours and before fill_descriptor.
void prepare_statistic(Neighbourhood& nb, const DchParams& params);

// Writes dch_length(params) values to `out`; band j runs along offset_rad + j·Δ in the base
// frame.
void fill_descriptor(Neighbourhood& nb, const DchParams& params, double offset_rad, float* out);

}  // namespace graspd::dch_kernel
