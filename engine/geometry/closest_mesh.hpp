// The immutable mesh every closest-point backend queries: vertices in
// double, each triangle's corners and Gram matrix stored together (two
// cache lines per test instead of three scattered vertex loads), the
// topology and the pseudonormals. A backend finds which triangle is nearest; this turns that
// triangle into the full answer, identically for every backend.
// [main/modeler] to build; then [thread-safe] and shared (shared_ptr) by
// the backends built from it.
#pragma once

#include <memory>
#include <vector>

#include "geometry/closest_point.hpp"
#include "geometry/mesh_topology.hpp"
#include "geometry/point_triangle.hpp"
#include "geometry/pseudonormals.hpp"

namespace vfix::geometry {

class ClosestMesh {
 public:
  using Corners = TriangleRecord;

  // [main/modeler] Throws std::invalid_argument for a vertex index out of
  // range or a non-finite vertex, naming the triangle or vertex.
  static std::shared_ptr<const ClosestMesh> build(const TriangleMesh& mesh);

  size_t triangle_count() const noexcept { return triangles_.size(); }
  size_t vertex_count() const noexcept { return vertices_.size(); }
  bool empty() const noexcept { return triangles_.empty(); }
  const std::vector<Vec3>& vertices() const noexcept { return vertices_; }
  const std::vector<Triangle>& triangles() const noexcept { return triangles_; }
  const MeshTopology& topology() const noexcept { return topology_; }
  const Pseudonormals& normals() const noexcept { return normals_; }
  // Largest |coordinate| of any vertex (m): the scale of float rounding.
  double max_abs_coordinate() const noexcept { return max_abs_; }

  // [thread-safe, real-time safe] The exact closest point of triangle t.
  PointTriangleResult test(uint32_t t, const Vec3& p) const noexcept {
    return closest_on_triangle(p, corners_[t]);
  }
  const Corners& corners(uint32_t t) const noexcept { return corners_[t]; }

  // [thread-safe, real-time safe] The answer for query p whose nearest
  // triangle is t, with r = test(t, p): edge and vertex points recomputed
  // from the shared vertices in a canonical order (so that the two faces of
  // an edge give the same bits), the pseudonormal, the signed distance.
  ClosestPoint finish(const Vec3& p, uint32_t t, const PointTriangleResult& r) const noexcept;

 private:
  ClosestMesh() = default;
  std::vector<Vec3> vertices_;
  std::vector<Triangle> triangles_;
  std::vector<Corners> corners_;
  MeshTopology topology_;
  Pseudonormals normals_;
  double max_abs_ = 0;
};

}  // namespace vfix::geometry
