// Small closed test shapes with known inside and outside: a cube, an
// icosphere and a torus. Closed, consistently oriented (counter-clockwise
// seen from outside), in metres. Deterministic. [any thread] (they allocate).
#pragma once

#include "geometry/mesh.hpp"

namespace vfix::geometry {

// Axis-aligned cube [-h, h]^3, each face split into n x n quads (12 n^2
// triangles); n = 1 gives the 12-triangle cube.
TriangleMesh make_cube(double half_size, int n = 1);

// Icosahedron subdivided `level` times, projected onto the sphere:
// 20 * 4^level triangles.
TriangleMesh make_icosphere(double radius, int level);

// Torus around z: tube radius r about a circle of radius R > r, nu segments
// around z and nv around the tube (2 nu nv triangles).
TriangleMesh make_torus(double R, double r, int nu, int nv);

}  // namespace vfix::geometry
