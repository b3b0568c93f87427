// mesh_cleaning.h — repairs that real model meshes need before collision shapes are built:
// welding coincident vertices, dropping doubled faces (the Gazebo hammer has a reversed-winding
// twin for 1291 of its faces), degenerate triangles, and tiny disconnected slivers (the Gazebo
// drill has a 4-triangle one under 0.1 mm). Pure function; thread-safe.
#pragma once

#include <cstddef>

#include "physics/objects/triangle_mesh.h"

namespace graspd {

struct MeshCleaningParams {
  float weld_tolerance_m = 1e-7f;        // vertices closer than this (per axis) become one
  double min_triangle_area_m2 = 1e-14;   // smaller triangles are degenerate
  float min_component_extent_m = 1e-3f;  // components with a smaller bounding-box diagonal go
};

struct MeshCleaningReport {
  std::size_t welded_vertices = 0;     // vertices merged into another
  std::size_t duplicate_faces = 0;     // same three vertices as an earlier face, either winding
  std::size_t degenerate_faces = 0;    // repeated vertex or (near) zero area
  std::size_t dropped_components = 0;  // slivers below min_component_extent_m
  std::size_t dropped_component_faces = 0;
};

// Throws std::invalid_argument on non-positive tolerances and std::runtime_error when nothing
// is left of the mesh.
TriangleMesh clean_mesh(const TriangleMesh& mesh, const MeshCleaningParams& params = {},
                        MeshCleaningReport* report = nullptr);

}  // namespace graspd
