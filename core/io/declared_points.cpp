// declared_points.cpp — the check that keeps a file's header from making the reader allocate
// more than the file can hold: a 147-byte PLY that declares 200 million vertices must fail
// before 2.4 GB of columns are reserved for them.
#include <string>

#include "core/io/cloud_formats.h"

namespace graspd::cloud_formats {

void check_declared_points(std::size_t points, std::size_t max_points, std::size_t min_record_bytes,
                           std::size_t available_bytes) {
  if (points > max_points)
    throw PointLimitExceeded("the header declares " + std::to_string(points) +
                             " points; the limit is " + std::to_string(max_points));
  // Division, not multiplication: a declared count near 2^64 must not wrap around.
  if (min_record_bytes > 0 && points > available_bytes / min_record_bytes)
    throw std::runtime_error("the header declares " + std::to_string(points) +
                             " points of at least " + std::to_string(min_record_bytes) +
                             " bytes each, but the data after it has only " +
                             std::to_string(available_bytes) + " bytes");
}

}  // namespace graspd::cloud_formats
