// The haptic thread's closest-point query (coherent_walk.hpp): from the
// previous answer, (1) the previous triangle's exact distance to the new
// point bounds the answer; (2) a walk over the adjacency, moving to
// whichever face across the current closest feature is strictly nearer,
// tightens the bound to a local minimum; (3) a search of vfix's OBB tree
// bounded by that distance (obb_tree.hpp) certifies it or finds the nearer
// triangle elsewhere. Step (3) makes the answer exactly the global one
// whatever the walk did; the walk makes step (3) cheap, because a tight
// radius and boxes that are thin along the surface normal prune nearly the
// whole tree. A state that is not primed (first query, or primed by another
// query object) gets a search from scratch.
// [main/modeler] to build; closest(p) [thread-safe]; closest(p, state)
// [one thread per state, real-time safe]: no allocation, lock or throw.
#pragma once

#include <memory>

#include "geometry/obb_tree.hpp"

namespace vfix::geometry {

class CoherentClosest final : public ClosestPointQuery {
 public:
  // Walks longer than this stop where they are (the tree still certifies);
  // a query that moved more than kMaxWalkSteps / 4 mean edge lengths skips
  // the walk.
  static constexpr int kMaxWalkSteps = 64;

  // [main/modeler] Builds the tree.
  explicit CoherentClosest(std::shared_ptr<const ClosestMesh> mesh);
  explicit CoherentClosest(std::shared_ptr<const ObbTree> tree);
  const char* name() const noexcept override { return "coherent"; }
  const ObbTree& tree() const noexcept { return *tree_; }

 private:
  ClosestPoint find(const Vec3& p) const noexcept override;
  ClosestPoint find_coherent(const Vec3& p, QueryState& state) const noexcept override;
  std::shared_ptr<const ObbTree> tree_;
  double walk_reach_;
};

}  // namespace vfix::geometry
