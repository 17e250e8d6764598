// The reference backend: every triangle, every query. O(n) per query, for
// tests on small meshes and as the definition the fast backends must meet.
// [main/modeler] to build; queries [thread-safe, real-time safe].
#pragma once

#include <memory>

#include "geometry/closest_mesh.hpp"

namespace vfix::geometry {

class BruteForceClosest final : public ClosestPointQuery {
 public:
  explicit BruteForceClosest(std::shared_ptr<const ClosestMesh> mesh) : mesh_(std::move(mesh)) {}
  const char* name() const noexcept override { return "brute-force"; }

 private:
  ClosestPoint find(const Vec3& p) const noexcept override;
  std::shared_ptr<const ClosestMesh> mesh_;
};

}  // namespace vfix::geometry
