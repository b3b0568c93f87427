// triangle_mesh.h — an indexed triangle mesh and the measurements the simulation needs.
//
// Vertices are a 3 × n float matrix in metres, in the object's model frame (z up, as Gazebo
// shows the model); triangles are a 3 × m matrix of vertex indices, counter-clockwise seen from
// outside when the mesh is closed. A value type; share read-only between threads.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <cstdint>

namespace graspd {

using TriangleIndices = Eigen::Matrix<std::uint32_t, 3, Eigen::Dynamic>;

struct TriangleMesh {
  Eigen::Matrix3Xf vertices;
  TriangleIndices triangles;
  [[nodiscard]] std::size_t vertex_count() const {
    return static_cast<std::size_t>(vertices.cols());
  }
  [[nodiscard]] std::size_t triangle_count() const {
    return static_cast<std::size_t>(triangles.cols());
  }
};

struct AxisAlignedBox {
  Eigen::Vector3f min, max;
  [[nodiscard]] Eigen::Vector3f size() const { return max - min; }
};

struct MeshMeasurements {
  AxisAlignedBox bounds;
  std::size_t components = 0;          // connected sets of triangles (sharing vertices)
  std::size_t boundary_edges = 0;      // edges used by one triangle
  std::size_t non_manifold_edges = 0;  // edges used by more than two triangles
  bool closed = false;                 // every edge shared by exactly two triangles
  double volume_m3 = 0.0;              // divergence theorem; meaningful only when closed
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  // of the enclosed volume, when closed
};

MeshMeasurements measure(const TriangleMesh& mesh);

// mesh transformed by a rigid pose (rotation then translation) and/or a uniform scale.
TriangleMesh transformed(const TriangleMesh& mesh, const Eigen::Matrix3f& rotation,
                         const Eigen::Vector3f& translation, float scale = 1.0f);

// The parts as one mesh (vertices appended in order, triangle indices shifted).
TriangleMesh concatenated(const std::vector<TriangleMesh>& parts);

}  // namespace graspd
