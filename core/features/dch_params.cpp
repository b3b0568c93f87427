// dch_params.cpp — DCH parameter validation, derived sizes and the published presets.
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/features/dch.h"

namespace graspd {

DchParams dch_preset(std::string_view name) {
  DchParams params;  // the defaults are schulz2017-grasp
  if (name == "schulz2017-grasp") return params;
  if (name == "schulz2017-label") {
    params.statistic = DchStatistic::mean_angle;
    params.distance_bins = 4;
    params.empty_bin_value = 5.0f;
    return params;
  }
  std::string known;
  for (const auto& n : dch_preset_names()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown DCH preset '" + std::string(name) + "' (known: " + known +
                              ")");
}

std::vector<std::string> dch_preset_names() {
  return {"schulz2017-grasp", "schulz2017-label"};
}

int dch_bin_count(const DchParams& params) {
  const double bins = (params.angle_max_rad - params.angle_min_rad) / params.bin_width_rad;
  // A small tolerance: 180° / (20 × 0.017453293) is 9.0000001, which is meant as 9 bins.
  return static_cast<int>(std::ceil(bins - 1e-6));
}

int dch_length(const DchParams& params) {
  const int per_band =
      params.statistic == DchStatistic::histogram ? dch_bin_count(params) : params.distance_bins;
  return params.band_count * per_band;
}

void validate(const DchParams& params) {
  auto fail = [](const std::string& what) { throw std::invalid_argument("DCH: " + what); };
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(params.radius_m))
    fail("radius must be a positive number of metres, got " + std::to_string(params.radius_m));
  if (params.band_count < 1 || params.band_count > 360)
    fail("band count must be between 1 and 360, got " + std::to_string(params.band_count));
  if (!positive(params.band_half_width_m))
    fail("band half-width must be a positive number of metres, got " +
         std::to_string(params.band_half_width_m));
  if (params.statistic == DchStatistic::histogram) {
    if (!positive(params.bin_width_rad))
      fail("histogram bin width must be a positive angle, got " +
           std::to_string(params.bin_width_rad));
    if (!std::isfinite(params.angle_min_rad) || !std::isfinite(params.angle_max_rad) ||
        params.angle_max_rad <= params.angle_min_rad)
      fail("histogram angle range must satisfy min < max");
    if (params.angle_min_rad < -M_PI - 1e-6 || params.angle_max_rad > M_PI + 1e-6)
      fail("histogram angle range must lie within [-pi, pi]");
    const int bins = dch_bin_count(params);
    if (bins < 1 || bins > 3600)
      fail("histogram must have 1 to 3600 bins, got " + std::to_string(bins));
  } else {
    if (params.distance_bins < 1 || params.distance_bins > 1000)
      fail("distance bins must be between 1 and 1000, got " + std::to_string(params.distance_bins));
    if (!std::isfinite(params.empty_bin_value)) fail("the empty-bin value must be finite");
  }
  const FrameParams& frame = params.frame;
  if (frame.kind == FrameKind::global &&
      (!frame.global_axis.allFinite() || !(frame.global_axis.norm() > 0.0f)))
    fail("the global frame axis must be a finite non-zero vector");
  if (!(frame.lrf_min_anisotropy >= 0.0f) || !(frame.lrf_min_anisotropy < 1.0f))
    fail("the LRF anisotropy threshold must lie in [0, 1)");
}

}  // namespace graspd
