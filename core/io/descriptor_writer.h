// descriptor_writer.h — writing a DescriptorSet as CSV, JSON or NumPy .npy.
//
//   csv:  header "index,angle_deg,v0,…"; one row per query; failed rows hold "nan" values.
//   json: {"method", "dim", "count", "invalid", "descriptors": [{"index", "angle_deg", "status",
//          "values"}]}; failed rows have "values": null.
//   npy:  float32 array of shape (queries, dim), C order, rows in query order; failed rows NaN.
// Writers stream (no whole-output copy) and are thread-compatible (one stream per call).
#pragma once

#include <cstdint>
#include <optional>
#include <ostream>
#include <span>
#include <string_view>

#include "core/features/descriptor.h"

namespace graspd {

enum class DescriptorFormat { csv, json, npy };
std::optional<DescriptorFormat> parse_descriptor_format(std::string_view name);

struct DescriptorRows {
  std::span<const std::uint32_t> index;  // the point's index as the user knows it (file index)
  std::span<const float> angle_deg;      // roll angle of the row
};

// Throws std::invalid_argument when the row info does not match the set, std::runtime_error
// when the stream fails.
void write_descriptors(std::ostream& out, DescriptorFormat format, const DescriptorSet& set,
                       const DescriptorRows& rows, std::string_view method);

}  // namespace graspd
