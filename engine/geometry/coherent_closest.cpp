#include "geometry/coherent_closest.hpp"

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
  return coherent_closest(*tree_, tree_->mesh(), this, walk_reach_, kMaxWalkSteps, p, state);
}

}  // namespace vfix::geometry
