#include "geometry/embree_closest.hpp"

#include <limits>

namespace vfix::geometry {

ClosestPoint EmbreeClosest::find(const Vec3& p) const noexcept {
  const ClosestMesh& m = scene_->mesh();
  if (m.empty() || !query_in_range(p)) return {};
  uint32_t t = UINT32_MAX;
  PointTriangleResult r{};
  r.dist2 = std::numeric_limits<double>::infinity();
  scene_->nearest(p, std::numeric_limits<double>::infinity(), t, r);
  if (t == UINT32_MAX) return {};
  return m.finish(p, t, r);
}

}  // namespace vfix::geometry
