// pcd_format.cpp — the PCD format (PCL's Point Cloud Data): the header; ascii, binary and
// binary_compressed (LZF, fields stored one after another) bodies, all turned into point-major
// binary records; the columns graspd reads and the other fields it carries; a binary writer.
//
// graspd reads PCD itself rather than through pcl_io because pcl_io pulls VTK's ~60 shared
// libraries into every process, which costs ~0.1 s per command start; the decoder is checked
// against PCL's reader on files written by PCL in all three encodings (tests/core).
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <tuple>

#include "core/io/cloud_formats.h"

namespace graspd::cloud_formats {
namespace {

struct Field : CloudField {
  std::size_t offset = 0;  // bytes from the start of a point record
};

[[noreturn]] void fail(const std::string& what) {
  throw std::runtime_error(what);
}

float read_scalar(const char* p, char type, int size) {
  return static_cast<float>(read_binary_number(p, type, size));
}

// LZF (liblzf's format, as PCL uses it): literal runs and back references.
std::string lzf_decompress(const char* in, std::size_t in_size, std::size_t out_size) {
  std::string out(out_size, '\0');
  std::size_t ip = 0, op = 0;
  while (ip < in_size) {
    const unsigned ctrl = static_cast<unsigned char>(in[ip++]);
    if (ctrl < 32) {  // literal run of ctrl + 1 bytes
      const std::size_t run = ctrl + 1;
      if (ip + run > in_size || op + run > out_size) fail("corrupt compressed data (literal)");
      std::memcpy(&out[op], in + ip, run);
      ip += run;
      op += run;
    } else {  // back reference
      std::size_t length = ctrl >> 5;
      if (length == 7) {
        if (ip >= in_size) fail("corrupt compressed data (length)");
        length += static_cast<unsigned char>(in[ip++]);
      }
      length += 2;
      if (ip >= in_size) fail("corrupt compressed data (offset)");
      const std::size_t back = ((ctrl & 0x1fu) << 8) + static_cast<unsigned char>(in[ip++]) + 1;
      if (back > op || op + length > out_size) fail("corrupt compressed data (reference)");
      for (std::size_t i = 0; i < length; ++i, ++op) out[op] = out[op - back];  // may overlap
    }
  }
  if (op != out_size) fail("compressed data is shorter than its header says");
  return out;
}

std::vector<std::string> words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

int parse_int(const std::string& s, const char* what) {
  int v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size())
    fail(std::string("bad ") + what + " '" + s + "'");
  return v;
}

// A count in the header (WIDTH, HEIGHT, POINTS): not negative.
std::size_t parse_count(const std::string& s, const char* what) {
  const int v = parse_int(s, what);
  if (v < 0) fail(std::string(what) + " must not be negative (got " + s + ")");
  return static_cast<std::size_t>(v);
}

float parse_finite_float(const std::string& s, const char* what) {
  float v = 0.0f;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size() || !std::isfinite(v))
    fail(std::string("bad ") + what + " value '" + s + "'");
  return v;
}

// The header of a PCD file: its fields, organisation, encoding and where the body starts.
struct PcdHeader {
  std::vector<Field> fields;
  std::size_t width = 0, height = 1, points = 0;
  std::size_t record = 0;  // bytes per point record
  std::string data_kind;   // ascii | binary | binary_compressed
  std::size_t body = 0;    // offset of the body in the file
  std::optional<Eigen::Vector3f> sensor_origin;
};

PcdHeader parse_header(std::string_view bytes) {
  PcdHeader h;
  bool have_points = false;
  std::size_t pos = 0;
  while (h.data_kind.empty()) {
    if (pos >= bytes.size()) fail("the header ends before its DATA line");
    std::size_t end = bytes.find('\n', pos);
    if (end == std::string_view::npos) end = bytes.size();
    std::string line(bytes.substr(pos, end - pos));
    pos = end + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto w = words(line);
    if (w.empty() || w[0][0] == '#') continue;
    const std::string& key = w[0];
    if (key == "VERSION") continue;
    if (key == "FIELDS" || key == "COLUMNS") {
      h.fields.clear();
      for (std::size_t i = 1; i < w.size(); ++i) h.fields.push_back({{w[i]}});
    } else if (key == "SIZE" || key == "TYPE" || key == "COUNT") {
      if (w.size() != h.fields.size() + 1) fail(key + " does not list one value per field");
      for (std::size_t i = 0; i < h.fields.size(); ++i) {
        if (key == "SIZE") h.fields[i].size = parse_int(w[i + 1], "SIZE");
        if (key == "COUNT") h.fields[i].count = parse_int(w[i + 1], "COUNT");
        if (key == "TYPE") {
          if (w[i + 1].size() != 1 || std::string("FIU").find(w[i + 1][0]) == std::string::npos)
            fail("bad TYPE '" + w[i + 1] + "'");
          h.fields[i].type = w[i + 1][0];
        }
      }
    } else if (key == "WIDTH" && w.size() == 2) {
      h.width = parse_count(w[1], "WIDTH");
    } else if (key == "HEIGHT" && w.size() == 2) {
      h.height = parse_count(w[1], "HEIGHT");
    } else if (key == "POINTS" && w.size() == 2) {
      h.points = parse_count(w[1], "POINTS");
      have_points = true;
    } else if (key == "VIEWPOINT" && w.size() == 8) {
      Eigen::Vector3f origin;
      for (int a = 0; a < 3; ++a)
        origin[a] = parse_finite_float(w[static_cast<std::size_t>(a) + 1], "VIEWPOINT");
      h.sensor_origin = origin;
    } else if (key == "DATA" && w.size() == 2) {
      h.data_kind = w[1];
    } else {
      fail("unrecognised header line '" + line + "'");
    }
  }
  if (!have_points) h.points = h.width * h.height;
  if (h.fields.empty()) fail("the header names no FIELDS");
  for (Field& f : h.fields) {
    if (f.size <= 0 || f.count <= 0)
      fail("field '" + f.name + "' has a non-positive SIZE or COUNT");
    if (f.size != 1 && f.size != 2 && f.size != 4 && f.size != 8)
      fail("field '" + f.name + "' has SIZE " + std::to_string(f.size) + " (not 1, 2, 4 or 8)");
    if (f.type == 'F' && f.size != 4 && f.size != 8)
      fail("field '" + f.name + "' is a float of " + std::to_string(f.size) + " bytes");
    f.offset = h.record;
    h.record += f.bytes();
  }
  h.body = std::min(pos, bytes.size());
  return h;
}

// Refuses a header whose point count exceeds `max_points` or cannot fit in the body.
void check_body_size(const PcdHeader& h, std::size_t body_size, std::size_t max_points) {
  std::size_t tokens_per_point = 0;
  for (const Field& f : h.fields) tokens_per_point += static_cast<std::size_t>(f.count);
  if (h.data_kind == "ascii") {
    // Every value takes at least one character and one separator (the last may lack it).
    check_declared_points(h.points, max_points, 2 * tokens_per_point, body_size + 1);
  } else if (h.data_kind == "binary") {
    check_declared_points(h.points, max_points, h.record, body_size);
  } else if (h.data_kind == "binary_compressed") {
    // LZF turns 3 bytes into at most 264: the compressed body bounds what it can hold.
    const std::size_t compressed_body = body_size > 8 ? body_size - 8 : 0;
    check_declared_points(h.points, max_points, h.record,
                          compressed_body > std::numeric_limits<std::size_t>::max() / 88
                              ? std::numeric_limits<std::size_t>::max()
                              : compressed_body * 88 + 264);
  } else {
    fail("unknown DATA kind '" + h.data_kind + "'");
  }
}

// One ascii value stored in its field's binary type, as a binary body would hold it. Floats of
// 4 bytes are parsed as floats (no double rounding); "nan" is accepted for floats; a packed
// colour (rgb, rgba) written as an integer keeps its bits.
void store_ascii_value(const char* begin, const char* end, const Field& f, char* out) {
  const auto parsed = [&](auto& v) {
    const auto r = std::from_chars(begin, end, v);
    return r.ec == std::errc() && r.ptr == end;
  };
  const std::string_view token(begin, static_cast<std::size_t>(end - begin));
  const bool nan = token == "nan" || token == "NaN" || token == "-nan";
  if (f.type == 'F') {
    std::uint32_t packed = 0;
    if (f.size == 4 && (f.name == "rgb" || f.name == "rgba") && parsed(packed)) {
      std::memcpy(out, &packed, 4);  // PCL writes a packed colour as its integer bits
      return;
    }
    if (f.size == 4) {
      float v = std::numeric_limits<float>::quiet_NaN();
      if (!nan && !parsed(v)) fail("bad number '" + std::string(token) + "' in ascii data");
      std::memcpy(out, &v, 4);
    } else {
      double v = std::numeric_limits<double>::quiet_NaN();
      if (!nan && !parsed(v)) fail("bad number '" + std::string(token) + "' in ascii data");
      std::memcpy(out, &v, 8);
    }
    return;
  }
  std::uint64_t bits = 0;
  std::int64_t i = 0;
  std::uint64_t u = 0;
  double d = 0.0;
  if (f.type == 'I' && parsed(i))
    bits = static_cast<std::uint64_t>(i);
  else if (f.type == 'U' && parsed(u))
    bits = u;
  else if (parsed(d) && std::isfinite(d))  // lenient: 3.0 for an integer field
    bits = f.type == 'I' ? static_cast<std::uint64_t>(static_cast<std::int64_t>(d))
                         : static_cast<std::uint64_t>(d);
  else
    fail("bad number '" + std::string(token) + "' in ascii data");
  write_integer_bits(bits, f.size, out);
}

// An ascii body: whitespace-separated values, point after point, field after field.
std::string ascii_records(const char* body, const char* end, const PcdHeader& h) {
  std::string records(h.points * h.record, '\0');
  const char* p = body;
  for (std::size_t i = 0; i < h.points; ++i)
    for (const Field& f : h.fields)
      for (int e = 0; e < f.count; ++e) {
        while (p < end && std::isspace(static_cast<unsigned char>(*p))) ++p;
        if (p >= end)
          fail("ascii data ends after " + std::to_string(i) + " of " + std::to_string(h.points) +
               " points");
        const char* token_end = p;
        while (token_end < end && !std::isspace(static_cast<unsigned char>(*token_end)))
          ++token_end;
        store_ascii_value(p, token_end, f,
                          records.data() + i * h.record + f.offset +
                              static_cast<std::size_t>(e) * static_cast<std::size_t>(f.size));
        p = token_end;
      }
  return records;
}

// A binary_compressed body: compressed and uncompressed sizes, then LZF data that holds each
// field's values for all points, one field after another.
std::string compressed_records(const char* body, std::size_t body_size, const PcdHeader& h) {
  if (body_size < 8) fail("binary_compressed data has no size header");
  std::uint32_t compressed = 0, uncompressed = 0;
  std::memcpy(&compressed, body, 4);
  std::memcpy(&uncompressed, body + 4, 4);
  if (compressed > body_size - 8) fail("binary_compressed data is truncated");
  if (uncompressed != h.points * h.record) fail("binary_compressed size does not match the header");
  const std::string raw = lzf_decompress(body + 8, compressed, uncompressed);
  std::string records(h.points * h.record, '\0');
  for (const Field& f : h.fields) {
    const std::size_t element = f.bytes();
    const char* block = raw.data() + f.offset * h.points;
    for (std::size_t i = 0; i < h.points; ++i)
      std::memcpy(records.data() + i * h.record + f.offset, block + i * element, element);
  }
  return records;
}

// The body as point-major records, decoded; a binary body already is, and is left where it is
// in the file (the result is then empty).
std::string decoded_records(std::string_view bytes, const PcdHeader& h) {
  const std::size_t body_size = bytes.size() - h.body;
  const char* body = bytes.data() + h.body;
  if (h.data_kind == "binary") {
    if (body_size < h.points * h.record) fail("binary data is shorter than POINTS × record size");
    return {};
  }
  if (h.data_kind == "ascii") return ascii_records(body, bytes.data() + bytes.size(), h);
  return compressed_records(body, body_size, h);
}

int field_index(const std::vector<Field>& fields, const char* name) {
  for (std::size_t i = 0; i < fields.size(); ++i)
    if (fields[i].name == name) return static_cast<int>(i);
  return -1;
}

}  // namespace

DecodedColumns decode_pcd(std::string_view bytes, std::size_t max_points) {
  const PcdHeader h = parse_header(bytes);
  const int x = field_index(h.fields, "x"), y = field_index(h.fields, "y"),
            z = field_index(h.fields, "z");
  if (x < 0 || y < 0 || z < 0) fail("the file has no x/y/z fields");
  int nx = field_index(h.fields, "normal_x"), ny = field_index(h.fields, "normal_y"),
      nz = field_index(h.fields, "normal_z");
  // Normals are read all three or not at all: a file with normal_y but no normal_x must not
  // write into the normal columns, which stay empty (found by tests/fuzz/fuzz_cloud_readers).
  const bool normals = nx >= 0 && ny >= 0 && nz >= 0;
  if (!normals) nx = ny = nz = -1;
  check_body_size(h, bytes.size() - h.body, max_points);
  const std::string decoded = decoded_records(bytes, h);
  const char* records = h.data_kind == "binary" ? bytes.data() + h.body : decoded.data();

  DecodedColumns out;
  out.points = h.points;
  out.width = h.width;
  out.height = h.height;
  out.sensor_origin = h.sensor_origin;
  const auto n = static_cast<Eigen::Index>(h.points);
  out.positions.resize(3, n);
  if (normals) out.normals.resize(3, n);
  // (field, matrix, row): normals' rows are looked at only when the file has all three.
  const std::tuple<int, Eigen::Matrix3Xf*, int> columns[] = {
      {x, &out.positions, 0}, {y, &out.positions, 1}, {z, &out.positions, 2},
      {nx, &out.normals, 0},  {ny, &out.normals, 1},  {nz, &out.normals, 2}};
  for (const auto& [field, matrix, row] : columns) {
    if (field < 0 || h.points == 0) continue;
    const Field& f = h.fields[static_cast<std::size_t>(field)];
    float* coordinates = matrix->data();
    const auto record = [&](std::size_t i) { return records + i * h.record + f.offset; };
    if (f.type == 'F' && f.size == 4)  // the common case, read without the general conversion
      for (std::size_t i = 0; i < h.points; ++i)
        std::memcpy(coordinates + 3 * i + row, record(i), sizeof(float));
    else
      for (std::size_t i = 0; i < h.points; ++i)
        coordinates[3 * i + row] = read_scalar(record(i), f.type, f.size);
  }

  // Every other field (rgb, intensity, labels…) is kept as it is, to be written back; PCL's
  // "_" padding fields are not data.
  std::vector<const Field*> other;
  for (std::size_t i = 0; i < h.fields.size(); ++i) {
    const int idx = static_cast<int>(i);
    if (idx == x || idx == y || idx == z || idx == nx || idx == ny || idx == nz ||
        h.fields[i].name == "_")
      continue;
    other.push_back(&h.fields[i]);
    out.other_fields.push_back(h.fields[i]);
  }
  const std::size_t other_record = other_record_bytes(out.other_fields);
  out.other_values.resize(h.points * other_record);
  for (std::size_t i = 0, o = 0; i < h.points; ++i)
    for (const Field* f : other) {
      std::memcpy(out.other_values.data() + o, records + i * h.record + f->offset, f->bytes());
      o += f->bytes();
    }
  return out;
}

std::size_t other_record_bytes(const std::vector<CloudField>& fields) {
  std::size_t bytes = 0;
  for (const CloudField& f : fields) bytes += f.bytes();
  return bytes;
}

std::string encode_pcd(const Eigen::Matrix3Xf& points, const Eigen::Matrix3Xf& normals,
                       const Eigen::Vector3f& sensor_origin, std::size_t width, std::size_t height,
                       const std::vector<CloudField>& other_fields, std::string_view other_values) {
  const bool with_normals = normals.cols() == points.cols() && points.cols() > 0;
  const auto n = static_cast<std::size_t>(points.cols());
  const std::size_t other_record = other_record_bytes(other_fields);
  if (width * height != n || other_values.size() != n * other_record)
    throw std::logic_error("encode_pcd: the layout does not match the points");
  std::ostringstream names, sizes, types, counts;
  names << "x y z" << (with_normals ? " normal_x normal_y normal_z" : "");
  sizes << "4 4 4" << (with_normals ? " 4 4 4" : "");
  types << "F F F" << (with_normals ? " F F F" : "");
  counts << "1 1 1" << (with_normals ? " 1 1 1" : "");
  for (const CloudField& f : other_fields) {
    names << ' ' << f.name;
    sizes << ' ' << f.size;
    types << ' ' << f.type;
    counts << ' ' << f.count;
  }
  std::ostringstream header;
  header.precision(9);
  header << "# .PCD v0.7 - Point Cloud Data file format (written by graspd)\nVERSION 0.7\n"
         << "FIELDS " << names.str() << "\nSIZE " << sizes.str() << "\nTYPE " << types.str()
         << "\nCOUNT " << counts.str() << "\nWIDTH " << width << "\nHEIGHT " << height
         << "\nVIEWPOINT " << sensor_origin.x() << ' ' << sensor_origin.y() << ' '
         << sensor_origin.z() << " 1 0 0 0\nPOINTS " << n << "\nDATA binary\n";
  std::string out = header.str();
  const std::size_t record = (with_normals ? 6 : 3) * sizeof(float) + other_record;
  const std::size_t start = out.size();
  out.resize(start + n * record);
  char* p = out.data() + start;
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<Eigen::Index>(i);
    std::memcpy(p, points.col(c).data(), 3 * sizeof(float));
    p += 3 * sizeof(float);
    if (with_normals) {
      std::memcpy(p, normals.col(c).data(), 3 * sizeof(float));
      p += 3 * sizeof(float);
    }
    std::memcpy(p, other_values.data() + i * other_record, other_record);
    p += other_record;
  }
  return out;
}

}  // namespace graspd::cloud_formats
