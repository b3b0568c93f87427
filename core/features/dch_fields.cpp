// dch_fields.cpp — the DCH parameter table, and the engine cache's key made from it.
#include "core/features/dch_fields.h"

#include "core/geometry/angles.h"

namespace graspd {
namespace {

using D = DchParams;
using F = FrameParams;

DchField degrees(DchField field) {
  return stored_scaled(std::move(field), kRadiansPerDegree);
}

}  // namespace

const std::vector<DchField>& dch_fields() {
  static const std::vector<DchField> fields = {
      field<&D::radius_m>("radius_m", "m", 1e-4, 1.0, "support radius"),
      field<&D::band_count>("band_count", "1", 1, 360, "number of bands"),
      field<&D::band_half_width_m>("band_half_width_m", "m", 1e-5, 1.0, "half-width of each band"),
      field<&D::band_shape>("band_shape", "1", 0, 0,
                            "half_line bands run one way from the point, full_line both",
                            {"half_line", "full_line"}),
      field<&D::statistic>("statistic", "1", 0, 0,
                           "per band: a histogram of angles, or the mean angle per distance bin",
                           {"histogram", "mean_angle"}),
      degrees(field<&D::bin_width_rad>("bin_width_deg", "deg", 0.1, 360, "histogram bin width")),
      degrees(field<&D::angle_min_rad>("angle_min_deg", "deg", -180, 180,
                                       "lower edge of the histogram's range")),
      degrees(field<&D::angle_max_rad>("angle_max_deg", "deg", -180, 180,
                                       "upper edge of the histogram's range")),
      field<&D::truncate_toward_zero>(
          "truncate_toward_zero", "1", 0, 1,
          "bin by truncation toward zero, as the published code does (false: a strict range)"),
      field<&D::normalize_bands>("normalize_bands", "1", 0, 1,
                                 "each band's histogram sums to 1 (false: counts)"),
      field<&D::distance_bins>("distance_bins", "1", 1, 1000,
                               "mean_angle: distance bins along each band"),
      field<&D::empty_bin_value>("empty_bin_value", "rad", -1e6, 1e6,
                                 "mean_angle: the value of a distance bin without neighbours"),
      field<&D::frame, &F::kind>("frame", "1", 0, 0,
                                 "reference frame: a global axis, the gripper's, or the local one",
                                 {"global", "effector", "lrf"}),
      field<&D::frame, &F::global_axis>("axis", "1", -1000, 1000,
                                        "frame global: the axis band 0 points along"),
      field<&D::frame, &F::lrf_distance_weighted>(
          "lrf_distance_weighted", "1", 0, 1,
          "frame lrf: weight neighbours by radius − distance, as SHOT does"),
      field<&D::frame, &F::lrf_min_anisotropy>(
          "lrf_min_anisotropy", "1", 0, 1,
          "frame lrf: least relative gap between the two largest eigenvalues"),
  };
  return fields;
}

std::string dch_params_key(const DchParams& params) {
  // A field added to DchParams or FrameParams changes these sizes: give it a row in the table.
  static_assert(sizeof(FrameParams) == 24 && sizeof(DchParams) == 96,
                "DchParams changed: give every new field a row in dch_fields()");
  return params_key(dch_fields(), params);
}

}  // namespace graspd
