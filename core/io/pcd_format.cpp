// pcd_format.cpp — the PCD format (PCL's Point Cloud Data): header parsing, ascii / binary /
// binary_compressed (LZF, fields stored one after another) bodies, and a binary writer.
//
// graspd reads PCD itself rather than through pcl_io because pcl_io pulls VTK's ~60 shared
// libraries into every process, which costs ~0.1 s per command start; the decoder is checked
// against PCL's reader on files written by PCL in all three encodings (tests/core).
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "core/io/cloud_formats.h"

namespace graspd::cloud_formats {
namespace {

struct Field {
  std::string name;
  char type = 'F';         // F float, I signed, U unsigned
  int size = 4;            // bytes per element
  int count = 1;           // elements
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

struct Wanted {  // index into fields of each column graspd reads, -1 when absent
  int x = -1, y = -1, z = -1, nx = -1, ny = -1, nz = -1;
};

}  // namespace

DecodedColumns decode_pcd(const std::string& bytes, std::size_t max_points) {
  std::vector<Field> fields;
  std::size_t width = 0, height = 1, points = 0;
  bool have_points = false;
  std::string data_kind;
  DecodedColumns out;
  std::size_t pos = 0;
  while (data_kind.empty()) {
    if (pos >= bytes.size()) fail("the header ends before its DATA line");
    std::size_t end = bytes.find('\n', pos);
    if (end == std::string::npos) end = bytes.size();
    std::string line = bytes.substr(pos, end - pos);
    pos = end + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto w = words(line);
    if (w.empty() || w[0][0] == '#') continue;
    const std::string& key = w[0];
    if (key == "VERSION") continue;
    if (key == "FIELDS" || key == "COLUMNS") {
      fields.clear();
      for (std::size_t i = 1; i < w.size(); ++i) fields.push_back({w[i]});
    } else if (key == "SIZE" || key == "TYPE" || key == "COUNT") {
      if (w.size() != fields.size() + 1) fail(key + " does not list one value per field");
      for (std::size_t i = 0; i < fields.size(); ++i) {
        if (key == "SIZE") fields[i].size = parse_int(w[i + 1], "SIZE");
        if (key == "COUNT") fields[i].count = parse_int(w[i + 1], "COUNT");
        if (key == "TYPE") {
          if (w[i + 1].size() != 1 || std::string("FIU").find(w[i + 1][0]) == std::string::npos)
            fail("bad TYPE '" + w[i + 1] + "'");
          fields[i].type = w[i + 1][0];
        }
      }
    } else if (key == "WIDTH" && w.size() == 2) {
      width = parse_count(w[1], "WIDTH");
    } else if (key == "HEIGHT" && w.size() == 2) {
      height = parse_count(w[1], "HEIGHT");
    } else if (key == "POINTS" && w.size() == 2) {
      points = parse_count(w[1], "POINTS");
      have_points = true;
    } else if (key == "VIEWPOINT" && w.size() == 8) {
      Eigen::Vector3f origin;
      for (int a = 0; a < 3; ++a)
        origin[a] = parse_finite_float(w[static_cast<std::size_t>(a) + 1], "VIEWPOINT");
      out.sensor_origin = origin;
    } else if (key == "DATA" && w.size() == 2) {
      data_kind = w[1];
    } else {
      fail("unrecognised header line '" + line + "'");
    }
  }
  if (!have_points) points = width * height;
  if (fields.empty()) fail("the header names no FIELDS");
  std::size_t record = 0;
  Wanted want;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    Field& f = fields[i];
    if (f.size <= 0 || f.count <= 0)
      fail("field '" + f.name + "' has a non-positive SIZE or COUNT");
    f.offset = record;
    record += static_cast<std::size_t>(f.size) * static_cast<std::size_t>(f.count);
    const int idx = static_cast<int>(i);
    if (f.name == "x") want.x = idx;
    if (f.name == "y") want.y = idx;
    if (f.name == "z") want.z = idx;
    if (f.name == "normal_x") want.nx = idx;
    if (f.name == "normal_y") want.ny = idx;
    if (f.name == "normal_z") want.nz = idx;
  }
  if (want.x < 0 || want.y < 0 || want.z < 0) fail("the file has no x/y/z fields");
  const bool normals = want.nx >= 0 && want.ny >= 0 && want.nz >= 0;
  // Normals are read all three or not at all: a file with normal_y but no normal_x must not
  // write into the normal columns, which stay empty (found by tests/fuzz/fuzz_cloud_readers).
  if (!normals) want.nx = want.ny = want.nz = -1;
  const std::size_t body_size = pos <= bytes.size() ? bytes.size() - pos : 0;
  std::size_t tokens_per_point = 0;
  for (const Field& f : fields) tokens_per_point += static_cast<std::size_t>(f.count);
  if (data_kind == "ascii") {
    // Every value takes at least one character and one separator (the last may lack it).
    check_declared_points(points, max_points, 2 * tokens_per_point, body_size + 1);
  } else if (data_kind == "binary") {
    check_declared_points(points, max_points, record, body_size);
  } else if (data_kind == "binary_compressed") {
    // LZF turns 3 bytes into at most 264: the compressed body bounds what it can hold.
    const std::size_t compressed_body = body_size > 8 ? body_size - 8 : 0;
    check_declared_points(points, max_points, record,
                          compressed_body > std::numeric_limits<std::size_t>::max() / 88
                              ? std::numeric_limits<std::size_t>::max()
                              : compressed_body * 88 + 264);
  } else {
    fail("unknown DATA kind '" + data_kind + "'");
  }
  out.points = points;
  for (auto* c : {&out.x, &out.y, &out.z}) c->resize(points);
  if (normals)
    for (auto* c : {&out.nx, &out.ny, &out.nz}) c->resize(points);
  const std::pair<int, std::vector<float>*> columns[] = {{want.x, &out.x},   {want.y, &out.y},
                                                         {want.z, &out.z},   {want.nx, &out.nx},
                                                         {want.ny, &out.ny}, {want.nz, &out.nz}};

  if (data_kind == "ascii") {
    // Tokens per point: one per element of every field.
    std::vector<std::size_t> first_token(fields.size());
    for (std::size_t i = 0, t = 0; i < fields.size(); ++i) {
      first_token[i] = t;
      t += static_cast<std::size_t>(fields[i].count);
    }
    const char* p = bytes.data() + std::min(pos, bytes.size());
    const char* const end = bytes.data() + bytes.size();
    std::vector<float> values(tokens_per_point);
    for (std::size_t i = 0; i < points; ++i) {
      for (std::size_t t = 0; t < tokens_per_point; ++t) {
        while (p < end && std::isspace(static_cast<unsigned char>(*p))) ++p;
        if (p >= end)
          fail("ascii data ends after " + std::to_string(i) + " of " + std::to_string(points) +
               " points");
        const char* token_end = p;
        while (token_end < end && !std::isspace(static_cast<unsigned char>(*token_end)))
          ++token_end;
        float v = 0.0f;
        const auto r = std::from_chars(p, token_end, v);
        if (r.ec != std::errc() || r.ptr != token_end) {
          const std::string token(p, token_end);
          if (token == "nan" || token == "NaN" || token == "-nan")
            v = std::numeric_limits<float>::quiet_NaN();
          else
            fail("bad number '" + token + "' in ascii data");
        }
        values[t] = v;
        p = token_end;
      }
      for (const auto& [field, column] : columns)
        if (field >= 0) (*column)[i] = values[first_token[static_cast<std::size_t>(field)]];
    }
    return out;
  }

  const char* body = bytes.data() + pos;
  if (data_kind == "binary") {
    if (body_size < points * record) fail("binary data is shorter than POINTS × record size");
    for (const auto& [field, column] : columns) {
      if (field < 0) continue;
      const Field& f = fields[static_cast<std::size_t>(field)];
      for (std::size_t i = 0; i < points; ++i)
        (*column)[i] = read_scalar(body + i * record + f.offset, f.type, f.size);
    }
    return out;
  }
  if (data_kind == "binary_compressed") {
    if (body_size < 8) fail("binary_compressed data has no size header");
    std::uint32_t compressed = 0, uncompressed = 0;
    std::memcpy(&compressed, body, 4);
    std::memcpy(&uncompressed, body + 4, 4);
    if (compressed > body_size - 8) fail("binary_compressed data is truncated");
    if (uncompressed != points * record) fail("binary_compressed size does not match the header");
    const std::string raw = lzf_decompress(body + 8, compressed, uncompressed);
    // Decompressed layout: each field's values for all points, one field after another.
    for (const auto& [field, column] : columns) {
      if (field < 0) continue;
      const Field& f = fields[static_cast<std::size_t>(field)];
      const std::size_t element =
          static_cast<std::size_t>(f.size) * static_cast<std::size_t>(f.count);
      const char* block = raw.data() + f.offset * points;
      for (std::size_t i = 0; i < points; ++i)
        (*column)[i] = read_scalar(block + i * element, f.type, f.size);
    }
  }
  return out;
}

std::string encode_pcd(const Eigen::Matrix3Xf& points, const Eigen::Matrix3Xf& normals,
                       const Eigen::Vector3f& sensor_origin, int width) {
  const bool with_normals = normals.cols() == points.cols() && points.cols() > 0;
  const auto n = static_cast<std::size_t>(points.cols());
  std::ostringstream header;
  header.precision(9);
  header << "# .PCD v0.7 - Point Cloud Data file format (written by graspd)\nVERSION 0.7\n"
         << (with_normals ? "FIELDS x y z normal_x normal_y normal_z\nSIZE 4 4 4 4 4 4\n"
                            "TYPE F F F F F F\nCOUNT 1 1 1 1 1 1\n"
                          : "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n")
         << "WIDTH " << (width > 0 ? static_cast<std::size_t>(width) : n) << "\nHEIGHT "
         << (width > 0 ? n / static_cast<std::size_t>(width) : 1) << "\nVIEWPOINT "
         << sensor_origin.x() << ' ' << sensor_origin.y() << ' ' << sensor_origin.z()
         << " 1 0 0 0\nPOINTS " << n << "\nDATA binary\n";
  std::string out = header.str();
  const std::size_t floats = with_normals ? 6 : 3;
  const std::size_t start = out.size();
  out.resize(start + n * floats * sizeof(float));
  char* p = out.data() + start;
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<Eigen::Index>(i);
    std::memcpy(p, points.col(c).data(), 3 * sizeof(float));
    p += 3 * sizeof(float);
    if (with_normals) {
      std::memcpy(p, normals.col(c).data(), 3 * sizeof(float));
      p += 3 * sizeof(float);
    }
  }
  return out;
}

}  // namespace graspd::cloud_formats
