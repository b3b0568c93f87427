// primitives.h — closed triangle meshes of the primitive shapes (box, cylinder, sphere), centred
// at the origin, outward-facing (counter-clockwise seen from outside). Cylinders run along z.
// Dimensions in metres; each throws std::invalid_argument unless they are positive and finite.
#pragma once

#include "physics/objects/triangle_mesh.h"

namespace graspd {

TriangleMesh box_mesh(const Eigen::Vector3f& size_m);
TriangleMesh cylinder_mesh(float radius_m, float length_m, int segments = 48);
TriangleMesh sphere_mesh(float radius_m, int subdivisions = 3);  // subdivided icosahedron

}  // namespace graspd
