// descriptor.cpp — helpers shared by all descriptor methods.
#include "core/features/descriptor.h"

#include <algorithm>

namespace graspd {

std::string_view to_string(DescriptorStatus status) {
  switch (status) {
    case DescriptorStatus::ok:
      return "ok";
    case DescriptorStatus::degenerate_frame:
      return "degenerate_frame";
    case DescriptorStatus::too_few_neighbours:
      return "too_few_neighbours";
    case DescriptorStatus::invalid_result:
      return "invalid_result";
    case DescriptorStatus::invalid_normal:
      return "invalid_normal";
  }
  return "unknown";
}

std::size_t DescriptorSet::count(DescriptorStatus s) const {
  return static_cast<std::size_t>(std::count(status.begin(), status.end(), s));
}

std::vector<DescriptorQuery> queries_for_all_points(std::size_t point_count,
                                                    const std::vector<float>& angles_rad) {
  std::vector<DescriptorQuery> queries;
  queries.reserve(point_count * angles_rad.size());
  for (std::size_t i = 0; i < point_count; ++i)
    for (const float angle : angles_rad) {
      DescriptorQuery q;
      q.point = static_cast<std::uint32_t>(i);
      q.angle_rad = angle;
      queries.push_back(q);
    }
  return queries;
}

}  // namespace graspd
