// What the coherent queries share: the walk over the adjacency from the
// previous answer, and the query skeleton around it (state handling, when
// to walk, the certifying search). The certifying search is the caller's
// tree: anything with nearest(p, radius, best_t, best) that searches every
// triangle within the radius exactly (ObbTree, EmbreeScene).
// [one thread per state, real-time safe].
#pragma once

#include <cmath>
#include <limits>

#include "geometry/closest_mesh.hpp"

namespace vfix::geometry {

// Moves (t, r) to a strictly nearer triangle across the closest feature
// (the other faces of an edge, the faces around a vertex) while there is
// one, at most max_steps times. Strict decrease over a finite set ends;
// the cap bounds the time on pathological meshes. Returns the steps taken.
int walk_to_local_minimum(const ClosestMesh& m, const Vec3& p, uint32_t& t, PointTriangleResult& r,
                          int max_steps) noexcept;

// Mean edge length of a mesh (m): the walk's unit of progress.
double mean_edge_length(const ClosestMesh& m) noexcept;

// The coherent query: the previous triangle bounds the answer; when the
// query moved less than walk_reach, the walk tightens the bound to a local
// minimum; the tree's bounded search then makes it the global answer.
// A query that moved further goes straight to the tree with the previous
// triangle's bound (the walk would be long and the bound loose anyway).
template <class Tree>
ClosestPoint coherent_closest(const Tree& tree, const ClosestMesh& m, const void* owner, double walk_reach,
                              int max_steps, const Vec3& p, QueryState& state) noexcept {
  if (m.empty() || !query_in_range(p)) return {};
  ++state.calls;
  uint32_t t = UINT32_MAX;
  PointTriangleResult r{};
  r.dist2 = std::numeric_limits<double>::infinity();
  if (state.primed && state.owner == owner && state.last.triangle < m.triangle_count()) {
    t = state.last.triangle;
    r = m.test(t, p);
    if ((p - state.last_query).squaredNorm() <= walk_reach * walk_reach) {
      state.walk_steps += static_cast<uint64_t>(walk_to_local_minimum(m, p, t, r, max_steps));
    }
    const uint32_t walked = t;
    tree.search_from(p, t, r);
    if (t != walked) ++state.corrections;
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

}  // namespace vfix::geometry
