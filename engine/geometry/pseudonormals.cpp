#include "geometry/pseudonormals.hpp"

#include <Eigen/Geometry>

#include <cmath>

namespace vfix::geometry {

namespace {

Vec3 normalised_or_zero(const Vec3& v) {
  const double n = v.norm();
  return n > 0 && std::isfinite(n) ? Vec3(v / n) : Vec3(Vec3::Zero());
}

// Interior angle between u and v; atan2 stays accurate near 0 and pi, where
// acos of a normalised dot product does not.
double angle(const Vec3& u, const Vec3& v) { return std::atan2(u.cross(v).norm(), u.dot(v)); }

}  // namespace

Pseudonormals compute_pseudonormals(const std::vector<Vec3>& x, const std::vector<Triangle>& tris,
                                    const MeshTopology& topo) {
  Pseudonormals n;
  n.face.resize(tris.size());
  n.vertex.assign(x.size(), Vec3::Zero());
  for (size_t f = 0; f < tris.size(); ++f) {
    const Triangle& t = tris[f];
    const Vec3 e0 = x[t[1]] - x[t[0]], e1 = x[t[2]] - x[t[1]], e2 = x[t[0]] - x[t[2]];
    // The cross product of the two longest edges is the best conditioned.
    const double l0 = e0.squaredNorm(), l1 = e1.squaredNorm(), l2 = e2.squaredNorm();
    Vec3 c;
    if (l0 <= l1 && l0 <= l2) c = e1.cross(e2);
    else if (l1 <= l0 && l1 <= l2) c = e2.cross(e0);
    else c = e0.cross(e1);
    n.face[f] = normalised_or_zero(c);
    if (n.face[f].isZero()) continue;
    // Angles at each corner: between the two edges leaving it.
    n.vertex[t[0]] += angle(e0, -e2) * n.face[f];
    n.vertex[t[1]] += angle(e1, -e0) * n.face[f];
    n.vertex[t[2]] += angle(e2, -e1) * n.face[f];
  }
  for (Vec3& v : n.vertex) v = normalised_or_zero(v);
  n.edge.resize(topo.edge_vertices.size());
  for (size_t e = 0; e < n.edge.size(); ++e) {
    Vec3 s = Vec3::Zero();
    for (uint32_t f : topo.faces_of_edge(static_cast<uint32_t>(e))) s += n.face[f];
    n.edge[e] = normalised_or_zero(s);
  }
  return n;
}

}  // namespace vfix::geometry
