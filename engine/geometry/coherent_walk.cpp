#include "geometry/coherent_walk.hpp"

namespace vfix::geometry {

int walk_to_local_minimum(const ClosestMesh& m, const Vec3& p, uint32_t& t, PointTriangleResult& r,
                          int max_steps) noexcept {
  const MeshTopology& topo = m.topology();
  int steps = 0;
  while (steps < max_steps) {
    uint32_t best_t = t;
    PointTriangleResult best = r;
    auto consider = [&](uint32_t f) {
      if (f == t) return;
      const PointTriangleResult c = m.test(f, p);
      if (c.dist2 < best.dist2) {
        best = c;
        best_t = f;
      }
    };
    if (r.feature == Feature::kEdge) {
      const uint32_t n = topo.neighbors[t][r.index];
      if (n != kNoNeighbor) {
        consider(n);
      } else {
        for (uint32_t f : topo.faces_of_edge(topo.triangle_edges[t][r.index])) consider(f);
      }
    } else if (r.feature == Feature::kVertex) {
      for (uint32_t f : topo.faces_of_vertex(m.triangles()[t][r.index])) consider(f);
    }
    if (best_t == t) break;
    t = best_t;
    r = best;
    ++steps;
  }
  return steps;
}

double mean_edge_length(const ClosestMesh& m) noexcept {
  const auto& e = m.topology().edge_vertices;
  if (e.empty()) return 0;
  double s = 0;
  for (const auto& v : e) s += (m.vertices()[v[0]] - m.vertices()[v[1]]).norm();
  return s / static_cast<double>(e.size());
}

}  // namespace vfix::geometry
