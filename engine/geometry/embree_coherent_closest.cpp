#include "geometry/embree_coherent_closest.hpp"

#include "geometry/coherent_walk.hpp"

namespace vfix::geometry {

EmbreeCoherentClosest::EmbreeCoherentClosest(std::shared_ptr<const EmbreeScene> scene)
    : scene_(std::move(scene)), walk_reach_(kMaxWalkSteps / 4 * mean_edge_length(scene_->mesh())) {}

ClosestPoint EmbreeCoherentClosest::find(const Vec3& p) const noexcept {
  QueryState s;
  return find_coherent(p, s);
}

ClosestPoint EmbreeCoherentClosest::find_coherent(const Vec3& p, QueryState& state) const noexcept {
  return coherent_closest(*scene_, scene_->mesh(), this, walk_reach_, kMaxWalkSteps, p, state);
}

}  // namespace vfix::geometry
