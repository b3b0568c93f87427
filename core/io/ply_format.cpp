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

}  // namespace

DecodedColumns decode_ply(const std::string& bytes, std::size_t max_points) {
  if (bytes.compare(0, 3, "ply") != 0) fail("not a PLY file (no 'ply' magic)");
  std::string format;
  std::vector<Element> elements;
  std::size_t pos = 0;
  for (bool header_done = false; !header_done;) {
    const std::size_t end = bytes.find('\n', pos);
    if (end == std::string::npos) fail("the header has no end_header line");
    std::string line = bytes.substr(pos, end - pos);
    pos = end + 1;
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
      elements.push_back(e);
    } else if (key == "property") {
      if (elements.empty()) fail("property before any element");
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
      elements.back().properties.push_back(p);
    } else if (key == "end_header") {
      header_done = true;
    }  // ply, comment, obj_info: nothing to do
  }
  const bool ascii = format == "ascii";
  const bool big = format == "binary_big_endian";
  if (!ascii && !big && format != "binary_little_endian")
    fail("unknown PLY format '" + format + "'");
  const bool swap = big == (std::endian::native == std::endian::little);

  DecodedColumns out;
  const char* p = bytes.data() + pos;
  const char* const end = bytes.data() + bytes.size();
  auto next_ascii = [&]() -> double {
    while (p < end && std::isspace(static_cast<unsigned char>(*p))) ++p;
    const char* token_end = p;
    while (token_end < end && !std::isspace(static_cast<unsigned char>(*token_end))) ++token_end;
    if (p == token_end) fail("ascii data ends early");
    double v = 0.0;
    const auto r = std::from_chars(p, token_end, v);
    if (r.ec != std::errc() || r.ptr != token_end) {
      const std::string token(p, token_end);
      if (token != "nan" && token != "NaN" && token != "-nan") fail("bad number '" + token + "'");
      v = std::numeric_limits<double>::quiet_NaN();
    }
    p = token_end;
    return v;
  };
  auto next_binary = [&](int size, char kind) -> double {
    if (end - p < size) fail("binary data ends early");
    const double v = read_binary_number(p, kind, size, swap);
    p += size;
    return v;
  };
  auto next = [&](int size, char kind) { return ascii ? next_ascii() : next_binary(size, kind); };

  for (const Element& e : elements) {
    const bool vertex = e.name == "vertex";
    std::vector<std::vector<float>*> target(e.properties.size(), nullptr);
    std::vector<int> other(e.properties.size(), -1);  // index into out.other_fields
    std::vector<std::size_t> other_offset(e.properties.size(), 0);
    std::size_t other_record = 0;
    if (vertex) {
      out.points = e.count;
      bool has_n[3] = {false, false, false};
      for (std::size_t i = 0; i < e.properties.size(); ++i) {
        const std::string& n = e.properties[i].name;
        if (n == "x") target[i] = &out.x;
        if (n == "y") target[i] = &out.y;
        if (n == "z") target[i] = &out.z;
        if (n == "nx" || n == "normal_x") {
          target[i] = &out.nx;
          has_n[0] = true;
        }
        if (n == "ny" || n == "normal_y") {
          target[i] = &out.ny;
          has_n[1] = true;
        }
        if (n == "nz" || n == "normal_z") {
          target[i] = &out.nz;
          has_n[2] = true;
        }
        if (target[i] && e.properties[i].is_list) fail("vertex property '" + n + "' is a list");
      }
      if (std::count(target.begin(), target.end(), &out.x) == 0 ||
          std::count(target.begin(), target.end(), &out.y) == 0 ||
          std::count(target.begin(), target.end(), &out.z) == 0)
        fail("the vertex element has no x/y/z properties");
      const bool normals = has_n[0] && has_n[1] && has_n[2];
      if (!normals)
        for (auto& t : target)
          if (t == &out.nx || t == &out.ny || t == &out.nz) t = nullptr;
      // Every other scalar property (red, green, blue, intensity…) is carried as it is.
      for (std::size_t i = 0; i < e.properties.size(); ++i)
        if (!target[i] && !e.properties[i].is_list) {
          other[i] = static_cast<int>(out.other_fields.size());
          out.other_fields.push_back(
              {e.properties[i].name, e.properties[i].kind, e.properties[i].size, 1});
        }
      // The least a vertex takes: each scalar's bytes (one character and a separator in
      // ascii), each list's length field.
      std::size_t min_record = 0;
      for (const Property& prop : e.properties)
        min_record +=
            ascii ? 2 : static_cast<std::size_t>(prop.is_list ? prop.count_size : prop.size);
      check_declared_points(e.count, max_points, min_record,
                            static_cast<std::size_t>(end - p) + (ascii ? 1 : 0));
      for (auto* c : {&out.x, &out.y, &out.z}) c->resize(e.count);
      if (normals)
        for (auto* c : {&out.nx, &out.ny, &out.nz}) c->resize(e.count);
      other_record = other_record_bytes(out.other_fields);
      out.other_values.resize(e.count * other_record);
      std::size_t offset = 0;
      for (const int o : other)
        if (o >= 0) {
          other_offset[static_cast<std::size_t>(o)] = offset;
          offset += static_cast<std::size_t>(out.other_fields[static_cast<std::size_t>(o)].size);
        }
    }
    // An element without properties takes no bytes, whatever its count (a declared count near
    // 2^64 would otherwise spin here: found by tests/fuzz/fuzz_mesh_reader).
    if (e.properties.empty()) continue;
    for (std::size_t row = 0; row < e.count; ++row)
      for (std::size_t i = 0; i < e.properties.size(); ++i) {
        const Property& prop = e.properties[i];
        if (prop.is_list) {
          const double length = next(prop.count_size, prop.count_kind);
          if (!(length >= 0.0) || length > 1e6) fail("bad list length in element '" + e.name + "'");
          for (int k = 0; k < static_cast<int>(length); ++k) next(prop.size, prop.kind);
          continue;
        }
        const double v = next(prop.size, prop.kind);
        if (target[i]) (*target[i])[row] = static_cast<float>(v);
        if (other[i] >= 0)
          write_binary_number(v, prop.kind, prop.size,
                              out.other_values.data() + row * other_record +
                                  other_offset[static_cast<std::size_t>(other[i])]);
      }
    if (vertex) return out;  // everything after the vertices is of no use here
  }
  fail("the file has no vertex element");
}

}  // namespace graspd::cloud_formats
