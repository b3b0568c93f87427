// descriptor_writer.h — writing a DescriptorSet as CSV, JSON, NumPy .npy or .npz.
//
//   csv:  header "index,angle_deg,v0,…"; one row per query; failed rows hold "nan" values.
//   json: {"method", "dim", "count", "parameters", "descriptors": [{"index", "angle_deg",
//          "status", "values"}], "invalid"}; failed rows have "values": null.
//   npy:  float32 array of shape (queries, dim), C order, rows in query order; failed rows NaN.
//   npz:  the file that says everything it holds: "descriptors" as in npy, "index" (uint32, the
//         file index of each row's point), "angle_deg" (float32), "status" (uint8, an index
//         into "status_names", fixed-width bytes), and "parameters" (the parameters' JSON text,
//         0-d bytes: json.loads(z["parameters"].item())).
// For csv and npy the rows and the parameters can go beside the file (sidecar_json).
// DescriptorStreamWriter takes the rows in chunks, so a caller can compute and write a large
// cloud piece by piece without holding every descriptor in memory. Not thread-safe.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <ostream>
#include <span>
#include <string_view>

#include "core/features/descriptor.h"

namespace graspd {

enum class DescriptorFormat { csv, json, npy, npz };
std::optional<DescriptorFormat> parse_descriptor_format(std::string_view name);
const char* to_string(DescriptorFormat format);
// The format a file name's extension names (.csv, .json, .npy, .npz); nullopt for any other.
std::optional<DescriptorFormat> descriptor_format_of_path(std::string_view path);

struct DescriptorRows {
  std::span<const std::uint32_t> index;  // the point's index as the user knows it (file index)
  std::span<const float> angle_deg;      // roll angle of the row
};

class DescriptorStreamWriter {
 public:
  // `total_rows` is promised up front (the .npy header states the shape). `parameters_json`,
  // a JSON object's text (what computed the descriptors: method, parameters, version), goes
  // into json and npz documents and the sidecar; empty: none.
  DescriptorStreamWriter(std::ostream& out, DescriptorFormat format, std::string_view method,
                         int dim, std::size_t total_rows, std::string_view parameters_json = {});
  ~DescriptorStreamWriter();
  DescriptorStreamWriter(const DescriptorStreamWriter&) = delete;
  DescriptorStreamWriter& operator=(const DescriptorStreamWriter&) = delete;

  // Appends the chunk's rows. Throws std::invalid_argument when the row info does not match
  // the chunk or the rows exceed the promised total, std::runtime_error when the stream fails.
  void write(const DescriptorSet& chunk, const DescriptorRows& rows);
  // Closes the document; throws std::logic_error if fewer rows than promised were written.
  void finish();
  // After finish(): a JSON document for beside the file `file_name` (its name without folders),
  // {"file", "format", "method", "shape", "parameters", "index", "angle_deg", "status"}, with
  // one entry per row in the three arrays.
  std::string sidecar_json(std::string_view file_name) const;
  // The same document written to `out` as it is made (a frame's is megabytes); throws
  // std::runtime_error when the stream fails.
  void write_sidecar_json(std::ostream& out, std::string_view file_name) const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// One-shot form of the above.
void write_descriptors(std::ostream& out, DescriptorFormat format, const DescriptorSet& set,
                       const DescriptorRows& rows, std::string_view method,
                       std::string_view parameters_json = {});

}  // namespace graspd
