// dch.h — Directed Curvature Histograms (Schulz, Guerrero, Bustos; core/README.md).
//
// For a target point p with unit normal n, B bands run from p in the tangent plane along
// d_j = cos(φ_j)·e1 + sin(φ_j)·e2, φ_j = α + j·Δ (Δ = 2π/B for half-line bands, π/B for
// full-line bands), where (e1, e2) is the reference frame (reference_frame.h) and α the query's
// roll angle. A neighbour q (|q − p| < radius, in float arithmetic, p itself included) belongs
// to band j when its tangent-plane distance to the band's line is ≤ band_half_width_m and, for
// half-line bands, d_j·(q − p) ≥ 0 (with B even, d_{j+B/2} is exactly −d_j, so a neighbour
// with d_j·(q − p) = 0 is in both). Its angle is θ = ±atan2(|n × n_q|, n·n_q), positive when
// n_q tilts toward the band's outward direction (convex), negative when away (concave), 0 when
// |d_j·n_q| ≤ 1e-7 (π if n·n_q < 0). For full-line bands the outward direction is the half of
// the line q lies on, so a convex surface is positive on both halves.
// Each band yields either a histogram of θ or the mean θ per distance bin; the descriptor is
// band 0, 1, …, B−1 concatenated.
//
// Units: metres and radians. Thread safety: compute_dch is reentrant and parallelises
// internally over options.threads (OpenMP); the output is bit-identical for any thread count.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/features/descriptor.h"
#include "core/features/reference_frame.h"
#include "core/geometry/point_cloud.h"

namespace graspd {

enum class BandShape { half_line, full_line };
enum class DchStatistic {
  histogram,   // per band: histogram of θ
  mean_angle,  // per band: mean θ in each of distance_bins equal slices of the radius
};

// Defaults are the `schulz2017-grasp` preset.
struct DchParams {
  double radius_m = 0.03;
  int band_count = 8;
  double band_half_width_m = 0.52 * 0.005;
  BandShape band_shape = BandShape::half_line;
  DchStatistic statistic = DchStatistic::histogram;

  // histogram: bins of bin_width_rad covering [angle_min_rad, angle_max_rad).
  double bin_width_rad = 20.0 * 0.017453293;  // the published code's degree constant
  double angle_min_rad = -1.5707963267948966;
  double angle_max_rad = 1.5707963267948966;
  // The published code truncates (θ − min)/width toward zero, so θ slightly below the range
  // still lands in bin 0. false uses floor(), i.e. a strict range.
  bool truncate_toward_zero = true;
  bool normalize_bands = true;  // each band sums to 1 (an empty band stays all zeros)

  // mean_angle: distance bins of radius/distance_bins by forward distance |d_j·(q − p)|.
  int distance_bins = 4;
  float empty_bin_value = 5.0f;  // value of a distance bin with no members

  FrameParams frame;
};

// The published presets: "schulz2017-grasp" (72 values) and "schulz2017-label" (32 values).
// Throws std::invalid_argument for an unknown name.
DchParams dch_preset(std::string_view name);
std::vector<std::string> dch_preset_names();

// Histogram bins per band for the histogram statistic.
int dch_bin_count(const DchParams& params);
// Values per descriptor: band_count × (bins or distance_bins).
int dch_length(const DchParams& params);
// Throws std::invalid_argument naming the offending parameter.
void validate(const DchParams& params);
// Every field as text, floats by their exact bits: equal exactly when two DchParams give the
// same descriptor. The key of caches of engines (a request's other members, such as its output
// file, are no part of it).
std::string dch_params_key(const DchParams& params);

class RadiusGrid;

// A cloud prepared for DCH: parameters validated and the neighbour grid built once, so that
// many batches of queries (a server's requests, a CLI streaming its output in chunks) share it.
// Keeps a reference to `cloud`, which must outlive the engine unchanged. compute() is const and
// may be called from several threads at once.
class DchEngine {
 public:
  // Throws std::invalid_argument on bad parameters, a cloud without normals or with infinite or
  // non-unit normals. A NaN normal marks a point without one: its queries get invalid_normal
  // and it is left out of every neighbourhood, so the other descriptors are those of the cloud
  // without it.
  DchEngine(const PointCloud& cloud, const DchParams& params);
  ~DchEngine();
  DchEngine(const DchEngine&) = delete;
  DchEngine& operator=(const DchEngine&) = delete;

  // One column per query into `result` (its storage is reused when the shape already fits).
  // Throws std::invalid_argument on a query index out of range, a non-finite angle, or a
  // missing effector axis for FrameKind::effector.
  void compute(std::span<const DescriptorQuery> queries, DescriptorSet& result,
               const ComputeOptions& options = {}) const;

  // The neighbour grid over the cloud's points, cells one radius wide (for count_neighbours).
  [[nodiscard]] const RadiusGrid& grid() const { return *grid_; }

 private:
  const PointCloud& cloud_;
  DchParams params_;
  std::unique_ptr<RadiusGrid> grid_;
};

// One-shot form: DchEngine(cloud, params).compute(queries).
DescriptorSet compute_dch(const PointCloud& cloud, std::span<const DescriptorQuery> queries,
                          const DchParams& params, const ComputeOptions& options = {});

}  // namespace graspd
