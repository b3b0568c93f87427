// descriptor.h — what every local descriptor in graspd takes and returns.
//
// A descriptor is computed for a list of queries (a cloud point plus a roll angle, and for the
// effector frame the gripper's Z axis). The result is a plain dim × queries float matrix, one
// column per query in query order, plus a status per query. Columns whose status is not `ok`
// hold NaN and must be filtered out before learning; the status says why.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <limits>
#include <string_view>
#include <vector>

namespace graspd {

enum class DescriptorStatus : std::uint8_t {
  ok = 0,
  degenerate_frame,    // reference axis parallel to the normal, or no dominant LRF direction
  too_few_neighbours,  // the neighbourhood cannot define the frame or the descriptor
  invalid_result,      // the method produced non-finite values (PCL baselines)
  invalid_normal,      // the point's normal is missing (NaN): no frame can be built on it
};
inline constexpr int kDescriptorStatusCount = 5;
std::string_view to_string(DescriptorStatus status);

struct DescriptorQuery {
  std::uint32_t point = 0;  // column of the cloud
  // Roll of the reference direction about the point's normal, right-handed, radians.
  float angle_rad = 0.0f;
  // The gripper's Z axis (cloud frame) for FrameKind::effector; ignored by other frames.
  Eigen::Vector3f effector_axis =
      Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
};

struct DescriptorSet {
  Eigen::MatrixXf values;                // dim × queries, column-major: a column is a descriptor
  std::vector<DescriptorStatus> status;  // one per query
  [[nodiscard]] std::size_t count(DescriptorStatus s) const;
  [[nodiscard]] std::size_t invalid_count() const {
    return status.size() - count(DescriptorStatus::ok);
  }
};

struct ComputeOptions {
  int threads = 0;  // <= 0: all cores
  // Called now and then with (queries done, total), always from a single thread.
  std::function<void(std::size_t, std::size_t)> progress;
};

// One query per point of a cloud of `point_count` points, each at the given angles.
std::vector<DescriptorQuery> queries_for_all_points(std::size_t point_count,
                                                    const std::vector<float>& angles_rad = {0.0f});

}  // namespace graspd
