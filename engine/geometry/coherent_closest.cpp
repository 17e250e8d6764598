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
  const ObbTree& tree = *tree_;
  return coherent_query(tree, tree.mesh(), this, p, state, [&](uint32_t& t, PointTriangleResult& r, double moved2) {
    if (moved2 <= walk_reach_ * walk_reach_) {
      const ObbTree::Refined how = tree.refine(p, t, r, kMaxWalkSteps);
      state.walk_steps += static_cast<uint64_t>(how.walk_steps);
      state.corrections += how.corrected ? 1 : 0;
    } else {
      // A jump: the walk would be long, and a climb from the old place
      // would search its surroundings first. The tree's nearest-first
      // descent, bounded by the old triangle's distance, finds it faster.
      r = tree.test(t, p);
      const uint32_t before = t;
      tree.nearest(p, std::numeric_limits<double>::infinity(), t, r);
      state.corrections += t != before ? 1 : 0;
    }
  });
}

}  // namespace vfix::geometry
