// compute_descriptors.h — one entry point for every descriptor method, so callers (the CLI,
// the server, experiments) choose DCH or a baseline by value, not by code path.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "core/features/baselines.h"
#include "core/features/dch.h"

namespace graspd {

enum class DescriptorMethod { dch, shot, spin_image, fpfh };

std::string_view to_string(DescriptorMethod method);
// Accepts "dch", "shot", "spin" (or "spin_image"), "fpfh"; nullopt otherwise.
std::optional<DescriptorMethod> parse_descriptor_method(std::string_view name);

struct DescriptorParams {
  DescriptorMethod method = DescriptorMethod::dch;
  DchParams dch;            // used when method == dch
  BaselineParams baseline;  // used otherwise
};

int descriptor_length(const DescriptorParams& params);

DescriptorSet compute_descriptors(const PointCloud& cloud, std::span<const DescriptorQuery> queries,
                                  const DescriptorParams& params,
                                  const ComputeOptions& options = {});

}  // namespace graspd
