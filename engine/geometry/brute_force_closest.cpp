#include "geometry/brute_force_closest.hpp"

#include <limits>

namespace vfix::geometry {

ClosestPoint BruteForceClosest::find(const Vec3& p) const noexcept {
  if (mesh_->empty() || !query_in_range(p)) return {};
  uint32_t best_t = 0;
  PointTriangleResult best = mesh_->test(0, p);
  const auto n = static_cast<uint32_t>(mesh_->triangle_count());
  for (uint32_t t = 1; t < n; ++t) {
    const PointTriangleResult r = mesh_->test(t, p);
    if (r.dist2 < best.dist2) {
      best = r;
      best_t = t;
    }
  }
  return mesh_->finish(p, best_t, best);
}

}  // namespace vfix::geometry
