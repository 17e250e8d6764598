#include "geometry/closest_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace vfix::geometry {

std::shared_ptr<const ClosestMesh> ClosestMesh::build(const TriangleMesh& mesh) {
  std::shared_ptr<ClosestMesh> m(new ClosestMesh());
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    if (!mesh.vertices[i].allFinite()) {
      throw std::invalid_argument("closest-point mesh: vertex " + std::to_string(i) +
                                  " is not finite");
    }
    m->max_abs_ = std::max(m->max_abs_, mesh.vertices[i].cwiseAbs().maxCoeff());
  }
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (uint32_t v : mesh.triangles[t]) {
      if (v >= mesh.vertices.size()) {
        throw std::invalid_argument("closest-point mesh: triangle " + std::to_string(t) +
                                    " uses vertex " + std::to_string(v) + " of " +
                                    std::to_string(mesh.vertices.size()));
      }
    }
  }
  if (mesh.triangles.size() >= UINT32_MAX) {
    throw std::invalid_argument("closest-point mesh: more than 2^32 - 2 triangles");
  }
  m->vertices_ = mesh.vertices;
  m->triangles_ = mesh.triangles;
  m->corners_.reserve(mesh.triangles.size());
  for (const Triangle& t : mesh.triangles) {
    m->corners_.push_back(make_triangle_record(mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]));
  }
  m->topology_ = build_topology(m->vertices_.size(), m->triangles_);
  m->normals_ = compute_pseudonormals(m->vertices_, m->triangles_, m->topology_);
  return m;
}

ClosestPoint ClosestMesh::finish(const Vec3& p, uint32_t t, const PointTriangleResult& r) const noexcept {
  ClosestPoint out;
  out.triangle = t;
  out.feature = r.feature;
  out.feature_index = r.index;
  for (int i = 0; i < 3; ++i) out.bary[i] = r.bary[i];
  const Triangle& tri = triangles_[t];
  const Vec3& face_n = normals_.face[t];
  Vec3 n = face_n;
  switch (r.feature) {
    case Feature::kVertex: {
      const uint32_t v = tri[r.index];
      out.point = vertices_[v];
      n = normals_.vertex[v];
      break;
    }
    case Feature::kEdge: {
      const uint32_t i = r.index, j = (r.index + 1) % 3u;
      // Lower vertex index first: both faces of the edge compute the same bits.
      const bool forward = tri[i] < tri[j];
      const Vec3& a = vertices_[forward ? tri[i] : tri[j]];
      const Vec3& b = vertices_[forward ? tri[j] : tri[i]];
      const Vec3 d = b - a;
      const double len2 = d.squaredNorm();
      const double s = len2 > 0 ? std::clamp(d.dot(p - a) / len2, 0.0, 1.0) : 0.0;
      out.point = a + s * d;
      out.bary[0] = out.bary[1] = out.bary[2] = 0;
      out.bary[i] = forward ? 1 - s : s;
      out.bary[j] = forward ? s : 1 - s;
      n = normals_.edge[topology_.triangle_edges[t][i]];
      break;
    }
    default:
      out.point = r.point;
      break;
  }
  if (n.isZero()) n = face_n;  // the pseudonormal's sum vanished: see pseudonormals.hpp
  out.normal = n;
  const Vec3 d = p - out.point;
  out.distance = d.norm();
  out.signed_distance = d.dot(n) < 0 ? -out.distance : out.distance;
  return out;
}

}  // namespace vfix::geometry
