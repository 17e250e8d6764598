// The haptic thread's closest-point query. It starts from the previous
// answer: (1) the previous triangle's exact distance to the new point bounds
// the answer from above; (2) a walk over the adjacency from that triangle,
// moving to whichever neighbour across the current closest feature (the
// other face of an edge, the faces around a vertex) is strictly nearer,
// tightens the bound to a local minimum; (3) a bounded search of the BVH
// (radius = that local minimum, padded for float) certifies it or finds the
// nearer triangle elsewhere. Step (3) makes the answer exactly the global
// one whatever the walk did; the walk only makes the certifying search
// cheap, because a tight radius culls almost the whole tree.
// A state that is not primed (first query, or primed by another query
// object) gets a search from scratch.
// [main/modeler] to build; closest(p) [thread-safe]; closest(p, state)
// [one thread per state, real-time safe]: no allocation, lock or throw.
#pragma once

#include <memory>

#include "geometry/embree_scene.hpp"

namespace vfix::geometry {

class CoherentClosest final : public ClosestPointQuery {
 public:
  // Walks longer than this give up on the walk (the search still certifies).
  static constexpr int kMaxWalkSteps = 256;

  explicit CoherentClosest(std::shared_ptr<const EmbreeScene> scene) : scene_(std::move(scene)) {}
  const char* name() const noexcept override { return "coherent"; }

 private:
  ClosestPoint find(const Vec3& p) const noexcept override;
  ClosestPoint find_coherent(const Vec3& p, QueryState& state) const noexcept override;
  std::shared_ptr<const EmbreeScene> scene_;
};

}  // namespace vfix::geometry
