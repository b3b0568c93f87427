// compute_descriptors.cpp — dispatch from DescriptorMethod to the implementations.
#include "core/features/compute_descriptors.h"

namespace graspd {

std::string_view to_string(DescriptorMethod method) {
  switch (method) {
    case DescriptorMethod::dch:
      return "dch";
    case DescriptorMethod::shot:
      return "shot";
    case DescriptorMethod::spin_image:
      return "spin";
    case DescriptorMethod::fpfh:
      return "fpfh";
  }
  return "unknown";
}

std::optional<DescriptorMethod> parse_descriptor_method(std::string_view name) {
  if (name == "dch") return DescriptorMethod::dch;
  if (name == "shot") return DescriptorMethod::shot;
  if (name == "spin" || name == "spin_image") return DescriptorMethod::spin_image;
  if (name == "fpfh") return DescriptorMethod::fpfh;
  return std::nullopt;
}

int descriptor_length(const DescriptorParams& params) {
  switch (params.method) {
    case DescriptorMethod::dch:
      return dch_length(params.dch);
    case DescriptorMethod::shot:
      return shot_length();
    case DescriptorMethod::spin_image:
      return spin_image_length(params.baseline);
    case DescriptorMethod::fpfh:
      return fpfh_length();
  }
  return 0;
}

DescriptorSet compute_descriptors(const PointCloud& cloud, std::span<const DescriptorQuery> queries,
                                  const DescriptorParams& params, const ComputeOptions& options) {
  switch (params.method) {
    case DescriptorMethod::dch:
      return compute_dch(cloud, queries, params.dch, options);
    case DescriptorMethod::shot:
      return compute_shot(cloud, queries, params.baseline, options);
    case DescriptorMethod::spin_image:
      return compute_spin_image(cloud, queries, params.baseline, options);
    case DescriptorMethod::fpfh:
      return compute_fpfh(cloud, queries, params.baseline, options);
  }
  return {};
}

}  // namespace graspd
