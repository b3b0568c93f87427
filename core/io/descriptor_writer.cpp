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
  ~BufferedWriter() = default;  // callers flush explicitly: a destructor must not throw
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

void write_csv_header(BufferedWriter& w, int dim) {
  w.put("index,angle_deg");
  for (int d = 0; d < dim; ++d) {
    w.put(",v");
    w.number(d);
  }
  w.put('\n');
}

void write_csv_rows(BufferedWriter& w, const DescriptorSet& set, const DescriptorRows& rows) {
  const auto dim = set.values.rows();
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

void write_json_rows(BufferedWriter& w, const DescriptorSet& set, const DescriptorRows& rows,
                     bool first_chunk) {
  const auto dim = set.values.rows();
  for (Eigen::Index q = 0; q < set.values.cols(); ++q) {
    const auto row = static_cast<std::size_t>(q);
    w.put(first_chunk && q == 0 ? "\n{\"index\":" : ",\n{\"index\":");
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
}

std::string npy_header(std::size_t rows, int dim) {
  std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': (" +
                       std::to_string(rows) + ", " + std::to_string(dim) + "), }";
  // Magic (6) + version (2) + length (2) + header + '\n' must be a multiple of 64 bytes.
  const std::size_t unpadded = 10 + header.size() + 1;
  header.append((64 - unpadded % 64) % 64, ' ');
  header.push_back('\n');
  const auto length = static_cast<std::uint16_t>(header.size());
  const char preamble[10] = {'\x93',
                             'N',
                             'U',
                             'M',
                             'P',
                             'Y',
                             '\x01',
                             '\x00',
                             static_cast<char>(length & 0xff),
                             static_cast<char>(length >> 8)};
  return std::string(preamble, 10) + header;
}

}  // namespace

std::optional<DescriptorFormat> parse_descriptor_format(std::string_view name) {
  if (name == "csv") return DescriptorFormat::csv;
  if (name == "json") return DescriptorFormat::json;
  if (name == "npy") return DescriptorFormat::npy;
  return std::nullopt;
}

std::optional<DescriptorFormat> descriptor_format_of_path(std::string_view path) {
  const std::size_t dot = path.rfind('.');
  const std::size_t slash = path.rfind('/');
  if (dot == std::string_view::npos || (slash != std::string_view::npos && dot < slash))
    return std::nullopt;
  return parse_descriptor_format(path.substr(dot + 1));
}

struct DescriptorStreamWriter::State {
  std::ostream& out;
  BufferedWriter text;
  DescriptorFormat format;
  int dim;
  std::size_t total, written = 0, invalid = 0;
  bool finished = false;
  State(std::ostream& o, DescriptorFormat f, int d, std::size_t t)
      : out(o), text(o), format(f), dim(d), total(t) {}
};

DescriptorStreamWriter::DescriptorStreamWriter(std::ostream& out, DescriptorFormat format,
                                               std::string_view method, int dim,
                                               std::size_t total_rows)
    : state_(std::make_unique<State>(out, format, dim, total_rows)) {
  BufferedWriter& w = state_->text;
  switch (format) {
    case DescriptorFormat::csv:
      write_csv_header(w, dim);
      break;
    case DescriptorFormat::json:
      w.put("{\"method\":\"");
      w.put(method);
      w.put("\",\"dim\":");
      w.number(dim);
      w.put(",\"count\":");
      w.number(total_rows);
      w.put(",\"descriptors\":[");
      break;
    case DescriptorFormat::npy:
      w.put(std::string_view(npy_header(total_rows, dim)));
      break;
  }
}

DescriptorStreamWriter::~DescriptorStreamWriter() = default;

void DescriptorStreamWriter::write(const DescriptorSet& chunk, const DescriptorRows& rows) {
  State& s = *state_;
  const auto count = static_cast<std::size_t>(chunk.values.cols());
  if (rows.index.size() != count || rows.angle_deg.size() != count ||
      chunk.status.size() != count || (count > 0 && chunk.values.rows() != s.dim))
    throw std::invalid_argument("descriptor writer: row information does not match the set");
  if (s.written + count > s.total)
    throw std::invalid_argument("descriptor writer: more rows than the promised total");
  switch (s.format) {
    case DescriptorFormat::csv:
      write_csv_rows(s.text, chunk, rows);
      break;
    case DescriptorFormat::json:
      write_json_rows(s.text, chunk, rows, s.written == 0);
      break;
    case DescriptorFormat::npy:
      // Eigen's column-major dim × n matrix is exactly the row-major (n, dim) array.
      static_assert(std::endian::native == std::endian::little, "npy writer assumes little endian");
      s.text.flush();
      s.out.write(reinterpret_cast<const char*>(chunk.values.data()),
                  static_cast<std::streamsize>(chunk.values.size() * sizeof(float)));
      if (!s.out)
        throw std::runtime_error("writing descriptors failed (disk full or closed pipe?)");
      break;
  }
  s.written += count;
  s.invalid += chunk.invalid_count();
}

void DescriptorStreamWriter::finish() {
  State& s = *state_;
  if (s.finished) return;
  if (s.written != s.total)
    throw std::logic_error("descriptor writer: " + std::to_string(s.written) + " rows written, " +
                           std::to_string(s.total) + " promised");
  if (s.format == DescriptorFormat::json) {
    s.text.put("\n],\"invalid\":");
    s.text.number(s.invalid);
    s.text.put("}\n");
  }
  s.text.flush();
  s.out.flush();
  s.finished = true;
}

void write_descriptors(std::ostream& out, DescriptorFormat format, const DescriptorSet& set,
                       const DescriptorRows& rows, std::string_view method) {
  DescriptorStreamWriter writer(out, format, method, static_cast<int>(set.values.rows()),
                                static_cast<std::size_t>(set.values.cols()));
  writer.write(set, rows);
  writer.finish();
}

}  // namespace graspd
