// obj_parts.cpp — see obj_parts.h. Only "v", "f", "o" and "g" lines matter; texture and normal
// indices in faces ("f 1/2/3") are read past, negative indices count from the last vertex.
#include "physics/objects/obj_parts.h"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

namespace graspd {

std::vector<Eigen::Matrix3Xf> read_obj_parts(const std::string& path,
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

}  // namespace graspd
