// descriptor_writer.cpp — CSV, JSON and .npy encoders for descriptor matrices.
//
// Text is produced with std::to_chars (shortest round-trip form) into a buffer that is flushed
// in large blocks: a full Kinect frame of DCH is 17 million numbers, so per-number iostream
// formatting would dominate the run time.
#include "core/io/descriptor_writer.h"

#include <bit>
#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string>

namespace graspd {
namespace {

class BufferedWriter {
 public:
  explicit BufferedWriter(std::ostream& out) : out_(out) { buffer_.reserve(kBlock + 256); }
  ~BufferedWriter() { flush(); }
  BufferedWriter(const BufferedWriter&) = delete;
  BufferedWriter& operator=(const BufferedWriter&) = delete;

  void put(std::string_view s) {
    buffer_.append(s);
    if (buffer_.size() >= kBlock) flush();
  }
  void put(char c) { buffer_.push_back(c); }
  template <class Number>
  void number(Number value) {
    char text[64];
    const auto result = std::to_chars(text, text + sizeof text, value);
    buffer_.append(text, result.ptr);
    if (buffer_.size() >= kBlock) flush();
  }
  void value(float v, std::string_view nan_text) {
    if (v == 0.0f)
      put('0');
    else if (std::isfinite(v))
      number(v);
    else
      put(nan_text);
  }
  void flush() {
    out_.write(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
    buffer_.clear();
    if (!out_) throw std::runtime_error("writing descriptors failed (disk full or closed pipe?)");
  }

 private:
  static constexpr std::size_t kBlock = 1 << 20;
  std::ostream& out_;
  std::string buffer_;
};

void write_csv(BufferedWriter& w, const DescriptorSet& set, const DescriptorRows& rows) {
  const auto dim = set.values.rows();
  w.put("index,angle_deg");
  for (Eigen::Index d = 0; d < dim; ++d) {
    w.put(",v");
    w.number(d);
  }
  w.put('\n');
  for (Eigen::Index q = 0; q < set.values.cols(); ++q) {
    w.number(rows.index[static_cast<std::size_t>(q)]);
    w.put(',');
    w.number(rows.angle_deg[static_cast<std::size_t>(q)]);
    const float* v = set.values.col(q).data();
    for (Eigen::Index d = 0; d < dim; ++d) {
      w.put(',');
      w.value(v[d], "nan");
    }
    w.put('\n');
  }
}

void write_json(BufferedWriter& w, const DescriptorSet& set, const DescriptorRows& rows,
                std::string_view method) {
  const auto dim = set.values.rows();
  w.put("{\"method\":\"");
  w.put(method);
  w.put("\",\"dim\":");
  w.number(dim);
  w.put(",\"count\":");
  w.number(set.values.cols());
  w.put(",\"invalid\":");
  w.number(set.invalid_count());
  w.put(",\"descriptors\":[");
  for (Eigen::Index q = 0; q < set.values.cols(); ++q) {
    const auto row = static_cast<std::size_t>(q);
    w.put(q == 0 ? "\n{\"index\":" : ",\n{\"index\":");
    w.number(rows.index[row]);
    w.put(",\"angle_deg\":");
    w.number(rows.angle_deg[row]);
    w.put(",\"status\":\"");
    w.put(to_string(set.status[row]));
    if (set.status[row] != DescriptorStatus::ok) {
      w.put("\",\"values\":null}");
      continue;
    }
    w.put("\",\"values\":[");
    const float* v = set.values.col(q).data();
    for (Eigen::Index d = 0; d < dim; ++d) {
      if (d) w.put(',');
      w.value(v[d], "null");
    }
    w.put("]}");
  }
  w.put("\n]}\n");
}

void write_npy(std::ostream& out, const DescriptorSet& set) {
  std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': (" +
                       std::to_string(set.values.cols()) + ", " +
                       std::to_string(set.values.rows()) + "), }";
  // Magic (6) + version (2) + length (2) + header + '\n' must be a multiple of 64 bytes.
  const std::size_t unpadded = 10 + header.size() + 1;
  header.append((64 - unpadded % 64) % 64, ' ');
  header.push_back('\n');
  const auto length = static_cast<std::uint16_t>(header.size());
  out.write("\x93NUMPY\x01\x00", 8);
  const char length_bytes[2] = {static_cast<char>(length & 0xff), static_cast<char>(length >> 8)};
  out.write(length_bytes, 2);
  out.write(header.data(), static_cast<std::streamsize>(header.size()));
  // Eigen's column-major dim × n matrix is exactly the row-major (n, dim) array.
  static_assert(std::endian::native == std::endian::little, "npy writer assumes little endian");
  out.write(reinterpret_cast<const char*>(set.values.data()),
            static_cast<std::streamsize>(set.values.size() * sizeof(float)));
  if (!out) throw std::runtime_error("writing descriptors failed (disk full or closed pipe?)");
}

}  // namespace

std::optional<DescriptorFormat> parse_descriptor_format(std::string_view name) {
  if (name == "csv") return DescriptorFormat::csv;
  if (name == "json") return DescriptorFormat::json;
  if (name == "npy") return DescriptorFormat::npy;
  return std::nullopt;
}

void write_descriptors(std::ostream& out, DescriptorFormat format, const DescriptorSet& set,
                       const DescriptorRows& rows, std::string_view method) {
  const auto count = static_cast<std::size_t>(set.values.cols());
  if (rows.index.size() != count || rows.angle_deg.size() != count || set.status.size() != count)
    throw std::invalid_argument("descriptor writer: row information does not match the set");
  if (format == DescriptorFormat::npy) {
    write_npy(out, set);
    return;
  }
  BufferedWriter writer(out);
  if (format == DescriptorFormat::csv)
    write_csv(writer, set, rows);
  else
    write_json(writer, set, rows, method);
  writer.flush();
}

}  // namespace graspd
