// mesh_io.h — loading triangle meshes from Collada (.dae), STL, OBJ and PLY files (assimp).
//
// Units follow Gazebo: a Collada file's <unit meter="…"> is applied, its <up_axis> is ignored
// (Gazebo-classic ignores it too, so the stock models stand as Gazebo shows them), and STL/OBJ/
// PLY coordinates are taken as metres. All node transforms are applied and every mesh of the
// file is merged into one. Throws std::runtime_error naming the file on a missing, unreadable
// or empty file, a file without triangles, or non-finite coordinates. assimp runs in a child
// process (core/common/child_process.h), so a file that crashes it or makes it loop is an error
// too, and a PLY file must first pass graspd's own PLY reader (core/io). Thread-safe.
#pragma once

#include <cstddef>
#include <string>

#include "physics/objects/triangle_mesh.h"

namespace graspd {

// What one mesh import (assimp's, or obj_parts.h's reader) may cost in its child process: the
// stock models take under a second and a few tens of MB.
inline constexpr double kMeshImportTimeoutS = 120.0;
inline constexpr std::size_t kMeshImportMemoryBytes = std::size_t{2} << 30;

TriangleMesh load_mesh(const std::string& path);

}  // namespace graspd
