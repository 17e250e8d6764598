// CGAL backend: CGAL's AABB tree (Simple_cartesian<double>) finds the
// nearest triangle (closest_point_and_primitive, hinted by CGAL's own k-d
// tree of reference points, as CGAL does by default); the exact routine on
// that triangle then gives the feature, pseudonormal and sign, as for every
// backend. A reference to compare with, not a haptic-thread query: CGAL's
// hint search allocates (its k-d tree search keeps a small heap).
// [main/modeler] to build (tree and k-d tree built eagerly, so queries
// never build lazily); queries [thread-safe], not real-time safe.
#pragma once

#include <memory>

#include "geometry/closest_mesh.hpp"

namespace vfix::geometry {

class CgalAabbClosest final : public ClosestPointQuery {
 public:
  explicit CgalAabbClosest(std::shared_ptr<const ClosestMesh> mesh);
  ~CgalAabbClosest() override;
  const char* name() const noexcept override { return "cgal-aabb"; }

 private:
  ClosestPoint find(const Vec3& p) const noexcept override;
  struct Impl;
  std::shared_ptr<const ClosestMesh> mesh_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vfix::geometry
