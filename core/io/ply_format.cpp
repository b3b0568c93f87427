// ply_format.cpp — the PLY format's "vertex" element: ascii and binary (either byte order).
// Elements before "vertex" are skipped; faces and other elements after it are ignored. The
// vertex's other scalar properties are carried, little-endian, like a PCD's other fields.
#include <algorithm>
#include <bit>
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

[[noreturn]] void fail(const std::string& what) {
  throw std::runtime_error(what);
}

struct Property {
  std::string name;
  int size = 4;     // bytes (binary)
  char kind = 'F';  // F float, I signed, U unsigned
  bool is_list = false;
  int count_size = 1;  // list length type
  char count_kind = 'U';
};

struct Element {
  std::string name;
  std::size_t count = 0;
  std::vector<Property> properties;
};

bool scalar_type(const std::string& t, int& size, char& kind) {
  static const struct {
    const char* name;
    int size;
    char kind;
  } types[] = {{"char", 1, 'I'},  {"int8", 1, 'I'},    {"uchar", 1, 'U'},  {"uint8", 1, 'U'},
               {"short", 2, 'I'}, {"int16", 2, 'I'},   {"ushort", 2, 'U'}, {"uint16", 2, 'U'},
               {"int", 4, 'I'},   {"int32", 4, 'I'},   {"uint", 4, 'U'},   {"uint32", 4, 'U'},
               {"float", 4, 'F'}, {"float32", 4, 'F'}, {"double", 8, 'F'}, {"float64", 8, 'F'}};
  for (const auto& type : types)
    if (t == type.name) {
      size = type.size;
      kind = type.kind;
      return true;
    }
  return false;
}

// The header: the body's format, its elements and properties, and where the body starts.
struct PlyHeader {
  bool ascii = false;
  bool swap = false;  // binary numbers are in the other byte order
  std::vector<Element> elements;
  std::size_t body = 0;
};

Property parse_property(std::istringstream& in, const std::string& line) {
  Property p;
  std::string type;
  in >> type;
  if (type == "list") {
    std::string count_type, item_type;
    in >> count_type >> item_type >> p.name;
    p.is_list = true;
    if (!scalar_type(count_type, p.count_size, p.count_kind) ||
        !scalar_type(item_type, p.size, p.kind))
      fail("unknown list type in '" + line + "'");
  } else {
    in >> p.name;
    if (!scalar_type(type, p.size, p.kind)) fail("unknown property type '" + type + "'");
  }
  return p;
}

PlyHeader parse_header(std::string_view bytes) {
  if (bytes.compare(0, 3, "ply") != 0) fail("not a PLY file (no 'ply' magic)");
  PlyHeader header;
  std::string format;
  for (bool done = false; !done;) {
    const std::size_t end = bytes.find('\n', header.body);
    if (end == std::string::npos) fail("the header has no end_header line");
    std::string line(bytes.substr(header.body, end - header.body));
    header.body = end + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream in(line);
    std::string key;
    in >> key;
    if (key == "format") {
      in >> format;
    } else if (key == "element") {
      Element e;
      long long count = -1;
      in >> e.name >> count;
      if (count < 0) fail("bad element line '" + line + "'");
      e.count = static_cast<std::size_t>(count);
      header.elements.push_back(e);
    } else if (key == "property") {
      if (header.elements.empty()) fail("property before any element");
      header.elements.back().properties.push_back(parse_property(in, line));
    } else if (key == "end_header") {
      done = true;
    }  // ply, comment, obj_info: nothing to do
  }
  header.ascii = format == "ascii";
  const bool big = format == "binary_big_endian";
  if (!header.ascii && !big && format != "binary_little_endian")
    fail("unknown PLY format '" + format + "'");
  header.swap = big == (std::endian::native == std::endian::little);
  return header;
}

// The body's numbers one after another: whitespace-separated text (nan allowed) or binary.
class BodyReader {
 public:
  BodyReader(std::string_view bytes, const PlyHeader& header)
      : p_(bytes.data() + header.body),
        end_(bytes.data() + bytes.size()),
        ascii_(header.ascii),
        swap_(header.swap) {}
  double next(int size, char kind) { return ascii_ ? next_ascii() : next_binary(size, kind); }
  [[nodiscard]] std::size_t remaining() const { return static_cast<std::size_t>(end_ - p_); }

 private:
  double next_ascii() {
    while (p_ < end_ && std::isspace(static_cast<unsigned char>(*p_))) ++p_;
    const char* token_end = p_;
    while (token_end < end_ && !std::isspace(static_cast<unsigned char>(*token_end))) ++token_end;
    if (p_ == token_end) fail("ascii data ends early");
    double v = 0.0;
    const auto r = std::from_chars(p_, token_end, v);
    if (r.ec != std::errc() || r.ptr != token_end) {
      const std::string token(p_, token_end);
      if (token != "nan" && token != "NaN" && token != "-nan") fail("bad number '" + token + "'");
      v = std::numeric_limits<double>::quiet_NaN();
    }
    p_ = token_end;
    return v;
  }
  double next_binary(int size, char kind) {
    if (end_ - p_ < size) fail("binary data ends early");
    const double v = read_binary_number(p_, kind, size, swap_);
    p_ += size;
    return v;
  }

  const char* p_;
  const char* const end_;
  bool ascii_, swap_;
};

// Where each of an element's properties goes: a coordinate of the output (0–2 positions' x, y,
// z, 3–5 normals'), one of its other fields (with the byte offset in a record), or nowhere.
struct PropertyTargets {
  std::vector<int> coordinate;  // -1: none
  std::vector<int> other;       // index into DecodedColumns::other_fields, or -1
  std::vector<std::size_t> other_offset;
  std::size_t other_record = 0;
  explicit PropertyTargets(std::size_t n) : coordinate(n, -1), other(n, -1), other_offset(n, 0) {}
};

// The vertex element's targets: x, y, z, the normals when all three are there, and every other
// scalar property (red, green, blue, intensity…) carried as it is. Sizes `out` for the count,
// once that is checked against what the body can hold.
PropertyTargets vertex_targets(const Element& e, const PlyHeader& header, std::size_t body_bytes,
                               std::size_t max_points, DecodedColumns& out) {
  PropertyTargets t(e.properties.size());
  out.points = e.count;
  bool has_n[3] = {false, false, false};
  for (std::size_t i = 0; i < e.properties.size(); ++i) {
    const std::string& n = e.properties[i].name;
    if (n == "x") t.coordinate[i] = 0;
    if (n == "y") t.coordinate[i] = 1;
    if (n == "z") t.coordinate[i] = 2;
    if (n == "nx" || n == "normal_x") t.coordinate[i] = 3, has_n[0] = true;
    if (n == "ny" || n == "normal_y") t.coordinate[i] = 4, has_n[1] = true;
    if (n == "nz" || n == "normal_z") t.coordinate[i] = 5, has_n[2] = true;
    if (t.coordinate[i] >= 0 && e.properties[i].is_list)
      fail("vertex property '" + n + "' is a list");
  }
  for (int axis = 0; axis < 3; ++axis)
    if (std::count(t.coordinate.begin(), t.coordinate.end(), axis) == 0)
      fail("the vertex element has no x/y/z properties");
  const bool normals = has_n[0] && has_n[1] && has_n[2];
  if (!normals)
    for (int& c : t.coordinate)
      if (c >= 3) c = -1;
  for (std::size_t i = 0; i < e.properties.size(); ++i)
    if (t.coordinate[i] < 0 && !e.properties[i].is_list) {
      t.other[i] = static_cast<int>(out.other_fields.size());
      out.other_fields.push_back(
          {e.properties[i].name, e.properties[i].kind, e.properties[i].size, 1});
    }
  // The least a vertex takes: each scalar's bytes (one character and a separator in ascii),
  // each list's length field.
  std::size_t min_record = 0;
  for (const Property& prop : e.properties)
    min_record +=
        header.ascii ? 2 : static_cast<std::size_t>(prop.is_list ? prop.count_size : prop.size);
  check_declared_points(e.count, max_points, min_record, body_bytes + (header.ascii ? 1 : 0));
  out.positions.resize(3, static_cast<Eigen::Index>(e.count));
  if (normals) out.normals.resize(3, static_cast<Eigen::Index>(e.count));
  t.other_record = other_record_bytes(out.other_fields);
  out.other_values.resize(e.count * t.other_record);
  std::size_t offset = 0;
  for (std::size_t i = 0; i < e.properties.size(); ++i)
    if (t.other[i] >= 0) {
      t.other_offset[i] = offset;
      offset += static_cast<std::size_t>(e.properties[i].size);
    }
  return t;
}

// Every row of `e` through `body`, each value into its target (lists are read past).
void read_rows(const Element& e, BodyReader& body, const PropertyTargets& t, DecodedColumns& out) {
  for (std::size_t row = 0; row < e.count; ++row)
    for (std::size_t i = 0; i < e.properties.size(); ++i) {
      const Property& prop = e.properties[i];
      if (prop.is_list) {
        const double length = body.next(prop.count_size, prop.count_kind);
        if (!(length >= 0.0) || length > 1e6) fail("bad list length in element '" + e.name + "'");
        for (int k = 0; k < static_cast<int>(length); ++k) body.next(prop.size, prop.kind);
        continue;
      }
      const double v = body.next(prop.size, prop.kind);
      if (const int c = t.coordinate[i]; c >= 0)
        (c < 3 ? out.positions : out.normals)(c % 3, static_cast<Eigen::Index>(row)) =
            static_cast<float>(v);
      if (t.other[i] >= 0)
        write_binary_number(v, prop.kind, prop.size,
                            out.other_values.data() + row * t.other_record + t.other_offset[i]);
    }
}

}  // namespace

DecodedColumns decode_ply(std::string_view bytes, std::size_t max_points) {
  const PlyHeader header = parse_header(bytes);
  BodyReader body(bytes, header);
  DecodedColumns out;
  for (const Element& e : header.elements) {
    // An element without properties takes no bytes, whatever its count (a declared count near
    // 2^64 would otherwise spin here: found by tests/fuzz/fuzz_mesh_reader).
    if (e.name != "vertex") {
      if (!e.properties.empty()) read_rows(e, body, PropertyTargets(e.properties.size()), out);
      continue;
    }
    const PropertyTargets targets = vertex_targets(e, header, body.remaining(), max_points, out);
    if (!e.properties.empty()) read_rows(e, body, targets, out);
    return out;  // everything after the vertices is of no use here
  }
  fail("the file has no vertex element");
}

}  // namespace graspd::cloud_formats
