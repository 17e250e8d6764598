// A triangle mesh in SI units (metres), the currency of the geometry room:
// loaders produce it, cleaning repairs it, closest-point scenes are built
// from it, generators write it. Plain data; [main/modeler] only: the haptic
// thread sees meshes through immutable query structures built from them.
#pragma once

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <vector>

namespace vfix::geometry {

using Vec3 = Eigen::Vector3d;
using Triangle = std::array<uint32_t, 3>;  // counter-clockwise seen from outside

struct TriangleMesh {
  std::vector<Vec3> vertices;      // m
  std::vector<Triangle> triangles; // indices into vertices
  // Optional per-triangle annotation (e.g. tissue stiffness, N/m); empty or
  // one value per triangle.
  std::vector<double> triangle_stiffness;
};

}  // namespace vfix::geometry
