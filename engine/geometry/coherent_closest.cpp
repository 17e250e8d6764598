#include "geometry/coherent_closest.hpp"

#include <limits>

#include "geometry/coherent_walk.hpp"

namespace vfix::geometry {

CoherentClosest::CoherentClosest(std::shared_ptr<const ClosestMesh> mesh)
    : CoherentClosest(std::make_shared<const ObbTree>(std::move(mesh))) {}

CoherentClosest::CoherentClosest(std::shared_ptr<const ObbTree> tree)
    : tree_(std::move(tree)), walk_reach_(kMaxWalkSteps / 4 * mean_edge_length(tree_->mesh())) {}

ClosestPoint CoherentClosest::find(const Vec3& p) const noexcept {
  QueryState s;
  return find_coherent(p, s);
}

ClosestPoint CoherentClosest::find_coherent(const Vec3& p, QueryState& state) const noexcept {
  const ClosestMesh& m = tree_->mesh();
  if (m.empty() || !query_in_range(p)) return {};
  ++state.calls;
  uint32_t t = UINT32_MAX;
  PointTriangleResult r{};
  r.dist2 = std::numeric_limits<double>::infinity();
  if (state.primed && state.owner == this && state.last.triangle < m.triangle_count()) {
    t = state.last.triangle;
    if ((p - state.last_query).squaredNorm() <= walk_reach_ * walk_reach_) {
      const ObbTree::Refined how = tree_->refine(p, t, r, kMaxWalkSteps);
      state.walk_steps += static_cast<uint64_t>(how.walk_steps);
      state.corrections += how.corrected ? 1 : 0;
    } else {
      // A jump: the walk would be long, and a climb from the old place
      // would search its surroundings first. The tree's nearest-first
      // descent, bounded by the old triangle's distance, finds it faster.
      r = tree_->test(t, p);
      const uint32_t before = t;
      tree_->nearest(p, std::numeric_limits<double>::infinity(), t, r);
      state.corrections += t != before ? 1 : 0;
    }
  } else {
    ++state.fallbacks;
    tree_->nearest(p, std::numeric_limits<double>::infinity(), t, r);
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
