// The haptic thread's closest-point query. From the previous answer:
// (1) the previous triangle's exact distance to the new point bounds the
// answer; (2) a walk over the adjacency towards the new point's foot
// (ObbTree::refine) tightens the bound to about the answer; (3) a search of
// vfix's OBB tree bounded by that distance (obb_tree.hpp), bottom-up from
// where the walk stopped, certifies it or finds the nearer triangle
// elsewhere. Step (3) makes the answer exactly the global one whatever the
// walk did; the walk makes step (3) cheap, because a tight radius and boxes
// that are thin along the surface normal prune nearly the whole tree.
// A query that jumped further than the walk's reach (kMaxWalkSteps / 4 mean
// edge lengths) skips (2) and (3) for a nearest-first descent of the tree
// bounded by the old triangle. A state that is not primed (first query, or
// primed by another query object) gets a search from scratch.
// [main/modeler] to build; closest(p) [thread-safe]; closest(p, state)
// [one thread per state, real-time safe]: no allocation, lock or throw.
#pragma once

#include <memory>

#include "geometry/obb_tree.hpp"

namespace vfix::geometry {

class CoherentClosest final : public ClosestPointQuery {
 public:
  // Walks longer than this stop where they are (the tree still certifies).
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
