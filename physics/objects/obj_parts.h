// obj_parts.h — the parts of a Wavefront OBJ file, as the convex pieces of a collision shape.
//
// A collision mesh made for PyBullet (V-HACD output, as in the YCB object sets) is one OBJ file
// whose objects ("o") or groups ("g") are convex parts; PyBullet gives each its own convex hull.
// This reader keeps them apart (assimp's import merges them): for every part, the vertices its
// faces use, in the file's units (metres for URDF meshes), scaled per axis by `scale`. Faces
// before any "o"/"g" line form a part of their own. Throws std::runtime_error naming the file
// and line on a malformed face or vertex, an index out of range, or a file without faces. The
// file is read in a child process with mesh_io.h's time and memory bounds, as assimp's imports
// are: a huge or hostile file costs an error, never the caller's memory.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace graspd {

std::vector<Eigen::Matrix3Xf> read_obj_parts(
    const std::string& path, const Eigen::Vector3f& scale = Eigen::Vector3f::Ones());

}  // namespace graspd
