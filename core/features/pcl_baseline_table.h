// pcl_baseline_table.h — the interface between core and the graspd_pcl plug-in module that
// holds the PCL baselines (private to core/features). Both sides are built by the same build,
// so the table carries C++ function pointers; the ABI number guards against a stale module.
#pragma once

#include <span>

#include "core/features/baselines.h"

namespace graspd {

inline constexpr int kPclBaselineAbi = 1;

using BaselineFunction = DescriptorSet (*)(const PointCloud&, std::span<const DescriptorQuery>,
                                           const BaselineParams&, const ComputeOptions&);

struct PclBaselineTable {
  int abi;
  BaselineFunction shot;
  BaselineFunction spin_image;
  BaselineFunction fpfh;
};

}  // namespace graspd
