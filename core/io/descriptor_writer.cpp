// descriptor_writer.cpp — CSV, JSON and .npy encoders for descriptor matrices.
//
// Text is produced with std::to_chars (shortest round-trip form) into a buffer that is flushed
// in large blocks: a full Kinect frame of DCH is 17 million numbers, so per-number iostream
// formatting would dominate the run time.
#include "core/io/descriptor_writer.h"

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/io/npz_writer.h"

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

// A JSON string literal of `text` (quotes, backslashes and control characters escaped).
void put_json_string(BufferedWriter& w, std::string_view text) {
  w.put('"');
  for (const char c : text) {
    if (c == '"' || c == '\\') {
      w.put('\\');
      w.put(c);
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\u%04x", c);
      w.put(std::string_view(escaped));
    } else {
      w.put(c);
    }
  }
  w.put('"');
}

// The status names as a fixed-width bytes array ("|S20"), in DescriptorStatus order.
std::string status_names_bytes(std::size_t width) {
  std::string bytes;
  for (int s = 0; s < kDescriptorStatusCount; ++s) {
    std::string name(to_string(static_cast<DescriptorStatus>(s)));
    name.resize(width, '\0');
    bytes += name;
  }
  return bytes;
}

}  // namespace

std::optional<DescriptorFormat> parse_descriptor_format(std::string_view name) {
  if (name == "csv") return DescriptorFormat::csv;
  if (name == "json") return DescriptorFormat::json;
  if (name == "npy") return DescriptorFormat::npy;
  if (name == "npz") return DescriptorFormat::npz;
  return std::nullopt;
}

std::optional<DescriptorFormat> descriptor_format_of_path(std::string_view path) {
  const std::size_t dot = path.rfind('.');
  const std::size_t slash = path.rfind('/');
  if (dot == std::string_view::npos || (slash != std::string_view::npos && dot < slash))
    return std::nullopt;
  return parse_descriptor_format(path.substr(dot + 1));
}

const char* to_string(DescriptorFormat format) {
  switch (format) {
    case DescriptorFormat::csv:
      return "csv";
    case DescriptorFormat::json:
      return "json";
    case DescriptorFormat::npy:
      return "npy";
    case DescriptorFormat::npz:
      return "npz";
  }
  return "?";
}

struct DescriptorStreamWriter::State {
  std::ostream& out;
  BufferedWriter text;
  DescriptorFormat format;
  std::string method, parameters_json;
  int dim;
  std::size_t total, written = 0, invalid = 0;
  bool finished = false;
  // Every row's point, angle and status: the npz's arrays and the sidecar's.
  std::vector<std::uint32_t> index;
  std::vector<float> angle_deg;
  std::vector<std::uint8_t> status;
  std::optional<NpzWriter> npz;
  State(std::ostream& o, DescriptorFormat f, std::string_view m, std::string_view p, int d,
        std::size_t t)
      : out(o), text(o), format(f), method(m), parameters_json(p), dim(d), total(t) {}
};

DescriptorStreamWriter::DescriptorStreamWriter(std::ostream& out, DescriptorFormat format,
                                               std::string_view method, int dim,
                                               std::size_t total_rows,
                                               std::string_view parameters_json)
    : state_(std::make_unique<State>(out, format, method, parameters_json, dim, total_rows)) {
  BufferedWriter& w = state_->text;
  const std::size_t shape[2] = {total_rows, static_cast<std::size_t>(dim)};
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
      if (!parameters_json.empty()) {
        w.put(",\"parameters\":");
        w.put(parameters_json);
      }
      w.put(",\"descriptors\":[");
      break;
    case DescriptorFormat::npy:
      w.put(std::string_view(npy_header("<f4", shape)));
      break;
    case DescriptorFormat::npz:
      state_->npz.emplace(out);
      state_->npz->begin(
          "descriptors", npy_header("<f4", shape),
          static_cast<std::uint64_t>(total_rows) * static_cast<std::uint64_t>(dim) * sizeof(float));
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
    case DescriptorFormat::npz:
      if (count > 0) s.npz->write(chunk.values.data(), chunk.values.size() * sizeof(float));
      break;
  }
  s.index.insert(s.index.end(), rows.index.begin(), rows.index.end());
  s.angle_deg.insert(s.angle_deg.end(), rows.angle_deg.begin(), rows.angle_deg.end());
  for (const DescriptorStatus status : chunk.status)
    s.status.push_back(static_cast<std::uint8_t>(status));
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
  if (s.format == DescriptorFormat::npz) {
    const std::size_t rows[1] = {s.total};
    s.npz->add("index", npy_header("<u4", rows), s.index.data(), s.index.size() * 4);
    s.npz->add("angle_deg", npy_header("<f4", rows), s.angle_deg.data(), s.angle_deg.size() * 4);
    s.npz->add("status", npy_header("|u1", rows), s.status.data(), s.status.size());
    constexpr std::size_t kNameWidth = 20;
    const std::string names = status_names_bytes(kNameWidth);
    const std::size_t name_count[1] = {static_cast<std::size_t>(kDescriptorStatusCount)};
    s.npz->add("status_names", npy_header("|S" + std::to_string(kNameWidth), name_count),
               names.data(), names.size());
    const std::string parameters = s.parameters_json.empty() ? "{}" : s.parameters_json;
    s.npz->add("parameters", npy_header("|S" + std::to_string(parameters.size()), {}),
               parameters.data(), parameters.size());
    s.npz->finish();
  }
  s.text.flush();
  s.out.flush();
  s.finished = true;
}

std::string DescriptorStreamWriter::sidecar_json(std::string_view file_name) const {
  std::ostringstream text;
  write_sidecar_json(text, file_name);
  return text.str();
}

void DescriptorStreamWriter::write_sidecar_json(std::ostream& out,
                                                std::string_view file_name) const {
  const State& s = *state_;
  if (!s.finished) throw std::logic_error("descriptor writer: sidecar before finish()");
  {
    BufferedWriter w(out);
    w.put("{\"file\":");
    put_json_string(w, file_name);
    w.put(",\"format\":\"");
    w.put(to_string(s.format));
    w.put("\",\"method\":");
    put_json_string(w, s.method);
    w.put(",\"shape\":[");
    w.number(s.total);
    w.put(',');
    w.number(s.dim);
    w.put("],\"parameters\":");
    w.put(s.parameters_json.empty() ? std::string_view("{}") : std::string_view(s.parameters_json));
    w.put(",\n\"index\":[");
    for (std::size_t i = 0; i < s.index.size(); ++i) {
      if (i) w.put(',');
      w.number(s.index[i]);
    }
    w.put("],\n\"angle_deg\":[");
    for (std::size_t i = 0; i < s.angle_deg.size(); ++i) {
      if (i) w.put(',');
      w.number(s.angle_deg[i]);
    }
    w.put("],\n\"status\":[");
    for (std::size_t i = 0; i < s.status.size(); ++i) {
      if (i) w.put(',');
      w.put('"');
      w.put(to_string(static_cast<DescriptorStatus>(s.status[i])));
      w.put('"');
    }
    w.put("]}\n");
    w.flush();
  }
}

void write_descriptors(std::ostream& out, DescriptorFormat format, const DescriptorSet& set,
                       const DescriptorRows& rows, std::string_view method,
                       std::string_view parameters_json) {
  DescriptorStreamWriter writer(out, format, method, static_cast<int>(set.values.rows()),
                                static_cast<std::size_t>(set.values.cols()), parameters_json);
  writer.write(set, rows);
  writer.finish();
}

}  // namespace graspd
