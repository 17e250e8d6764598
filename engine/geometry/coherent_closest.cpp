#include "geometry/coherent_closest.hpp"

#include <cmath>
#include <limits>

namespace vfix::geometry {

namespace {

// Moves (t, r) to a strictly nearer triangle across the closest feature
// while there is one. Strict decrease of a distance over a finite set ends;
// the step cap bounds the time on pathological meshes.
int walk(const ClosestMesh& m, const Vec3& p, uint32_t& t, PointTriangleResult& r) noexcept {
  const MeshTopology& topo = m.topology();
  int steps = 0;
  while (steps < CoherentClosest::kMaxWalkSteps) {
    uint32_t best_t = t;
    PointTriangleResult best = r;
    if (r.feature == Feature::kEdge) {
      const uint32_t n = topo.neighbors[t][r.index];
      if (n != kNoNeighbor) {
        const PointTriangleResult c = m.test(n, p);
        if (c.dist2 < best.dist2) {
          best = c;
          best_t = n;
        }
      } else {
        for (uint32_t f : topo.faces_of_edge(topo.triangle_edges[t][r.index])) {
          if (f == t) continue;
          const PointTriangleResult c = m.test(f, p);
          if (c.dist2 < best.dist2) {
            best = c;
            best_t = f;
          }
        }
      }
    } else if (r.feature == Feature::kVertex) {
      for (uint32_t f : topo.faces_of_vertex(m.triangles()[t][r.index])) {
        if (f == t) continue;
        const PointTriangleResult c = m.test(f, p);
        if (c.dist2 < best.dist2) {
          best = c;
          best_t = f;
        }
      }
    }
    if (best_t == t) break;
    t = best_t;
    r = best;
    ++steps;
  }
  return steps;
}

}  // namespace

ClosestPoint CoherentClosest::find(const Vec3& p) const noexcept {
  QueryState s;
  return find_coherent(p, s);
}

ClosestPoint CoherentClosest::find_coherent(const Vec3& p, QueryState& state) const noexcept {
  const ClosestMesh& m = scene_->mesh();
  if (m.empty() || !query_in_range(p)) return {};
  ++state.calls;
  uint32_t t = UINT32_MAX;
  PointTriangleResult r{};
  r.dist2 = std::numeric_limits<double>::infinity();
  if (state.primed && state.owner == this && state.last.triangle < m.triangle_count()) {
    t = state.last.triangle;
    r = m.test(t, p);
    state.walk_steps += static_cast<uint64_t>(walk(m, p, t, r));
    const uint32_t walked = t;
    scene_->nearest(p, std::sqrt(r.dist2), t, r);
    if (t != walked) ++state.corrections;
  } else {
    ++state.fallbacks;
    scene_->nearest(p, std::numeric_limits<double>::infinity(), t, r);
  }
  if (t == UINT32_MAX) return {};
  const ClosestPoint out = m.finish(p, t, r);
  state.last = out;
  state.last_query = p;
  state.owner = this;
  state.primed = true;
  return out;
}

}  // namespace vfix::geometry
