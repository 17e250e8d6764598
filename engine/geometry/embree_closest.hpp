// Plain Embree backend: one rtcPointQuery from an unbounded radius per query,
// shrinking as exact candidates come in (embree_scene.hpp). No memory of
// the previous query: the baseline the coherent query is measured against.
// [main/modeler] to build; queries [thread-safe, real-time safe].
#pragma once

#include <memory>

#include "geometry/embree_scene.hpp"

namespace vfix::geometry {

class EmbreeClosest final : public ClosestPointQuery {
 public:
  explicit EmbreeClosest(std::shared_ptr<const EmbreeScene> scene) : scene_(std::move(scene)) {}
  const char* name() const noexcept override { return "embree"; }

 private:
  ClosestPoint find(const Vec3& p) const noexcept override;
  std::shared_ptr<const EmbreeScene> scene_;
};

}  // namespace vfix::geometry
