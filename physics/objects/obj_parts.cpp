// obj_parts.cpp — see obj_parts.h. Only "v", "f", "o" and "g" lines matter; texture and normal
// indices in faces ("f 1/2/3") are read past, negative indices count from the last vertex.
#include "physics/objects/obj_parts.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "core/common/child_process.h"
#include "physics/objects/mesh_io.h"

namespace graspd {
namespace {

std::vector<Eigen::Matrix3Xf> parse_obj_parts(const std::string& path,
                                              const Eigen::Vector3f& scale) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read '" + path + "'");
  std::vector<Eigen::Vector3f> vertices;
  std::vector<std::set<std::size_t>> parts(1);  // the vertices each part's faces use
  std::size_t line_number = 0;
  auto fail = [&](const std::string& what) {
    throw std::runtime_error(path + ":" + std::to_string(line_number) + ": " + what);
  };
  for (std::string line; std::getline(in, line);) {
    ++line_number;
    std::istringstream fields(line);
    std::string key;
    fields >> key;
    if (key == "v") {
      Eigen::Vector3f v;
      if (!(fields >> v.x() >> v.y() >> v.z()) || !v.allFinite()) fail("bad vertex");
      vertices.push_back(v.cwiseProduct(scale));
    } else if (key == "o" || key == "g") {
      if (!parts.back().empty()) parts.emplace_back();
    } else if (key == "f") {
      int corners = 0;
      for (std::string corner; fields >> corner; ++corners) {
        long long index = 0;
        try {
          index = std::stoll(corner.substr(0, corner.find('/')));
        } catch (const std::exception&) {
          fail("bad face corner '" + corner + "'");
        }
        const long long count = static_cast<long long>(vertices.size());
        const long long zero_based = index < 0 ? count + index : index - 1;
        if (index == 0 || zero_based < 0 || zero_based >= count)
          fail("face names vertex " + std::to_string(index) + " of " + std::to_string(count));
        parts.back().insert(static_cast<std::size_t>(zero_based));
      }
      if (corners < 3) fail("a face needs at least 3 corners");
    }
  }
  std::vector<Eigen::Matrix3Xf> out;
  for (const auto& used : parts) {
    if (used.empty()) continue;
    Eigen::Matrix3Xf points(3, static_cast<Eigen::Index>(used.size()));
    Eigen::Index column = 0;
    for (const std::size_t v : used) points.col(column++) = vertices[v];
    out.push_back(std::move(points));
  }
  if (out.empty()) throw std::runtime_error("'" + path + "' has no faces");
  return out;
}

// The parts through the child's pipe: a count, then each part's column count and floats.
std::string to_bytes(const std::vector<Eigen::Matrix3Xf>& parts) {
  std::string bytes;
  const auto append = [&](const void* data, std::size_t size) {
    bytes.append(static_cast<const char*>(data), size);
  };
  const std::uint64_t count = parts.size();
  append(&count, sizeof count);
  for (const Eigen::Matrix3Xf& part : parts) {
    const std::uint64_t columns = static_cast<std::uint64_t>(part.cols());
    append(&columns, sizeof columns);
    append(part.data(), sizeof(float) * static_cast<std::size_t>(part.size()));
  }
  return bytes;
}

std::vector<Eigen::Matrix3Xf> from_bytes(const std::string& bytes) {
  std::size_t at = 0;
  const auto take = [&](void* data, std::size_t size) {
    if (bytes.size() - at < size) throw std::runtime_error("malformed reply from the OBJ reader");
    std::memcpy(data, bytes.data() + at, size);
    at += size;
  };
  std::uint64_t count = 0;
  take(&count, sizeof count);
  if (count > bytes.size()) throw std::runtime_error("malformed reply from the OBJ reader");
  std::vector<Eigen::Matrix3Xf> parts;
  for (std::uint64_t p = 0; p < count; ++p) {
    std::uint64_t columns = 0;
    take(&columns, sizeof columns);
    if (columns > bytes.size() / (3 * sizeof(float)))
      throw std::runtime_error("malformed reply from the OBJ reader");
    Eigen::Matrix3Xf part(3, static_cast<Eigen::Index>(columns));
    take(part.data(), sizeof(float) * static_cast<std::size_t>(part.size()));
    parts.push_back(std::move(part));
  }
  if (at != bytes.size()) throw std::runtime_error("malformed reply from the OBJ reader");
  return parts;
}

}  // namespace

std::vector<Eigen::Matrix3Xf> read_obj_parts(const std::string& path,
                                             const Eigen::Vector3f& scale) {
  try {
    return from_bytes(run_in_child(
        [&] {
          try {
            return to_bytes(parse_obj_parts(path, scale));
          } catch (const std::bad_alloc&) {
            throw std::runtime_error("cannot read '" + path + "': it needs more than " +
                                     std::to_string(kMeshImportMemoryBytes >> 20) + " MB");
          }
        },
        kMeshImportTimeoutS, kMeshImportMemoryBytes));
  } catch (const ChildProcessFailed& e) {
    throw std::runtime_error("cannot read '" + path + "': " + e.what());
  }
}

}  // namespace graspd
