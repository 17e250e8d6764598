// The first coherent design, kept for comparison (docs/benchmarks.md): the
// walk of coherent_walk.hpp certified by a bounded rtcPointQuery. It is
// exact, but barely faster than plain Embree: even with the exact distance
// as its radius, Embree's axis-aligned boxes let ~100 triangles per query
// through at 1M triangles (see obb_tree.hpp). CoherentClosest replaces the
// certifier with vfix's OBB tree.
// [main/modeler] to build; closest(p) [thread-safe]; closest(p, state)
// [one thread per state, real-time safe].
#pragma once

#include <memory>

#include "geometry/embree_scene.hpp"

namespace vfix::geometry {

class EmbreeCoherentClosest final : public ClosestPointQuery {
 public:
  static constexpr int kMaxWalkSteps = 64;

  explicit EmbreeCoherentClosest(std::shared_ptr<const EmbreeScene> scene);
  const char* name() const noexcept override { return "embree-coherent"; }

 private:
  ClosestPoint find(const Vec3& p) const noexcept override;
  ClosestPoint find_coherent(const Vec3& p, QueryState& state) const noexcept override;
  std::shared_ptr<const EmbreeScene> scene_;
  double walk_reach_;
};

}  // namespace vfix::geometry
