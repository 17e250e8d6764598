// An Embree 3 BVH over a ClosestMesh, and the one traversal every Embree
// backend uses: the exact nearest triangle within a radius.
//
// Embree's BVH is float; our answer is double. The traversal therefore asks
// Embree for a radius padded so that no triangle within the exact radius can
// be culled (padded_radius() gives the argument), and computes each
// candidate's distance exactly (ClosestMesh::test). Padding only makes
// Embree visit a few more candidates; the exact comparison decides.
//
// [main/modeler] to build (Embree builds with its own worker threads);
// queries [thread-safe, real-time safe]: rtcPointQuery neither allocates
// nor locks, and the callback is noexcept.
#pragma once

#include <cmath>
#include <memory>

#include "geometry/closest_mesh.hpp"

namespace vfix::geometry {

// Embree's BVH build quality. HIGH adds spatial splits (a triangle may sit
// in several leaves); which is fastest for point queries is measured in
// docs/benchmarks.md.
enum class EmbreeQuality { kLow, kMedium, kHigh };
const char* to_string(EmbreeQuality q) noexcept;

class EmbreeScene {
 public:
  // [main/modeler] Throws std::runtime_error naming Embree's error.
  EmbreeScene(std::shared_ptr<const ClosestMesh> mesh, EmbreeQuality quality);
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  const ClosestMesh& mesh() const noexcept { return *mesh_; }
  const std::shared_ptr<const ClosestMesh>& mesh_ptr() const noexcept { return mesh_; }
  EmbreeQuality quality() const noexcept { return quality_; }

  // [thread-safe, real-time safe] Improves (best_t, best) to the nearest
  // triangle to p, searching every triangle whose exact distance to p is at
  // most min(radius, current best) (and any nearer-than-best one it happens
  // to meet beyond the radius). best_t == UINT32_MAX with best.dist2 =
  // +inf means "nothing yet". Returns the number of triangles tested.
  uint32_t nearest(const Vec3& p, double radius, uint32_t& best_t,
                   PointTriangleResult& best) const noexcept;

  // [thread-safe, real-time safe] nearest() bounded by the candidate
  // best_t already holds (the coherent queries' certifying search).
  uint32_t search_from(const Vec3& p, uint32_t& best_t, PointTriangleResult& best) const noexcept {
    return nearest(p, std::sqrt(best.dist2), best_t, best);
  }

  // [thread-safe, real-time safe]
  PointTriangleResult test(uint32_t t, const Vec3& p) const noexcept { return mesh_->test(t, p); }

  // [thread-safe] The float radius Embree must search so that every
  // triangle within exact distance r of p is visited. Why it is enough:
  // - each float vertex is within u*M of its double vertex per coordinate
  //   (u = 2^-24, M = max_abs_coordinate), so every point of the double
  //   triangle is within sqrt(3)*u*M of the float triangle Embree bounds;
  // - Embree's boxes hold the float triangles: min/max are exact, and the
  //   clipped boxes of spatial splits (HIGH) err by a few float ulps of M;
  // - the float query point is within sqrt(3)*u*|p|inf of p;
  // - Embree's sphere-box test (clamp, subtract, square, sum, compare with
  //   radius*radius) rounds by at most ~4u relative.
  // Padding by 2^-18 * (M + |p|inf) absolute (64u, over ten times the sum
  // of the above) and 2^-18 relative, rounded up to float, covers them all.
  float padded_radius(double r, const Vec3& p) const noexcept;

 private:
  struct Impl;
  std::shared_ptr<const ClosestMesh> mesh_;
  EmbreeQuality quality_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vfix::geometry
