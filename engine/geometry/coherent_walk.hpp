// The coherent queries' shared parts: coherent_query(), the skeleton every
// coherent backend runs (state handling, search from scratch, the answer
// stored back) around its own step from the previous answer; and the walk
// over the mesh's own adjacency across closest features with
// coherent_closest() around it, for a tree with search_from(p, best_t, best)
// (every triangle nearer than best, exactly), nearest() and test(t, p).
// EmbreeCoherentClosest is coherent_closest(); CoherentClosest is
// coherent_query() around the OBB tree's own walk and search in the tree's
// order (ObbTree::refine), where a walk through the mesh-ordered topology
// cost cache misses. [one thread per state, real-time safe].
#pragma once

#include <cmath>
#include <limits>

#include "geometry/closest_mesh.hpp"

namespace vfix::geometry {

// Moves (t, r) to a strictly nearer triangle across the closest feature
// (the other faces of an edge, the faces around a vertex) while there is
// one, at most max_steps times. Strict decrease over a finite set ends;
// the cap bounds the time on pathological meshes. Returns the steps taken.
// `test(f, p)` is the exact point-triangle test of face f (ClosestMesh's,
// or the tree's copy of the same records).
template <class Test>
int walk_to_local_minimum(const ClosestMesh& m, const Test& test, const Vec3& p, uint32_t& t,
                          PointTriangleResult& r, int max_steps) noexcept {
  const MeshTopology& topo = m.topology();
  int steps = 0;
  while (steps < max_steps) {
    uint32_t best_t = t;
    PointTriangleResult best = r;
    auto consider = [&](uint32_t f) {
      if (f == t) return;
      const PointTriangleResult c = test(f, p);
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

// Mean edge length of a mesh (m): the walk's unit of progress.
double mean_edge_length(const ClosestMesh& m) noexcept;

// The skeleton every coherent query shares: the range check, the state
// (primed by this owner, on a triangle of this mesh), the search from
// scratch when it is not, and the answer stored back. `primed(t, r, moved2)`
// improves (t, r), entered with t = the previous triangle, r unset and
// moved2 = |p - previous query|^2, to the exact nearest triangle, counting
// what it did in `state`; `tree.nearest(p, radius, t, r)` is the search
// from scratch. An invalid query leaves the state as it was.
template <class Tree, class Primed>
ClosestPoint coherent_query(const Tree& tree, const ClosestMesh& m, const void* owner, const Vec3& p,
                            QueryState& state, Primed&& primed) noexcept {
  if (m.empty() || !query_in_range(p)) return {};
  ++state.calls;
  uint32_t t = UINT32_MAX;
  PointTriangleResult r{};
  r.dist2 = std::numeric_limits<double>::infinity();
  if (state.primed && state.owner == owner && state.last.triangle < m.triangle_count()) {
    t = state.last.triangle;
    primed(t, r, (p - state.last_query).squaredNorm());
  } else {
    ++state.fallbacks;
    tree.nearest(p, std::numeric_limits<double>::infinity(), t, r);
  }
  if (t == UINT32_MAX) return {};
  const ClosestPoint out = m.finish(p, t, r);
  state.last = out;
  state.last_query = p;
  state.owner = owner;
  state.primed = true;
  return out;
}

// The coherent query over the mesh's adjacency: the previous triangle
// bounds the answer; when the query moved less than walk_reach, the walk
// tightens the bound to a local minimum; the tree's bounded search then
// makes it the global answer. A query that moved further goes straight to
// the tree with the previous triangle's bound (the walk would be long and
// the bound loose anyway).
template <class Tree>
ClosestPoint coherent_closest(const Tree& tree, const ClosestMesh& m, const void* owner, double walk_reach,
                              int max_steps, const Vec3& p, QueryState& state) noexcept {
  return coherent_query(tree, m, owner, p, state, [&](uint32_t& t, PointTriangleResult& r, double moved2) {
    auto test = [&tree](uint32_t f, const Vec3& q) { return tree.test(f, q); };
    r = test(t, p);
    if (moved2 <= walk_reach * walk_reach) {
      state.walk_steps += static_cast<uint64_t>(walk_to_local_minimum(m, test, p, t, r, max_steps));
    }
    const uint32_t walked = t;
    tree.search_from(p, t, r);
    if (t != walked) ++state.corrections;
  });
}

}  // namespace vfix::geometry
