// Closest point on a triangle mesh: the engine's hottest query. One
// interface, several backends (brute force, CGAL AABB tree, Embree, Embree
// coherent), which the tests hold to the same exact answer.
//
// Threads: a backend is immutable after construction and may be queried from
// any number of threads at once [thread-safe]. A coherent query carries its
// own state (QueryState), one per caller; the haptic thread keeps its state
// across ticks. No query allocates, locks or throws.
#pragma once

#include <cstdint>

#include "geometry/mesh.hpp"

namespace vfix::geometry {

// Which feature of the triangle the closest point lies on.
enum class Feature : uint8_t { kNone = 0, kFace, kEdge, kVertex };

struct ClosestPoint {
  Vec3 point = Vec3::Zero();     // m, on the mesh
  double distance = 0;           // m, >= 0
  uint32_t triangle = UINT32_MAX;
  double bary[3] = {0, 0, 0};    // barycentric coordinates of `point` in `triangle`
  Feature feature = Feature::kNone;
  uint8_t feature_index = 0;     // edge i = (v_i, v_(i+1)%3) or vertex i of the triangle
  // Angle-weighted pseudonormal at the feature (Baerentzen & Aanaes 2005):
  // outward, unit. On a closed, consistently oriented mesh
  // sign((query - point) . normal) is the side: + outside, - inside.
  Vec3 normal = Vec3::Zero();
  double signed_distance = 0;    // m, distance with that sign
  bool valid() const noexcept { return triangle != UINT32_MAX; }
};

// What a coherent query remembers between calls (the previous answer).
struct QueryState {
  Vec3 last_query = Vec3::Zero();
  ClosestPoint last;
  bool primed = false;
  uint64_t calls = 0, fallbacks = 0;  // diagnostics
};

class ClosestPointQuery {
 public:
  virtual ~ClosestPointQuery() = default;
  // [thread-safe] Exact closest point to p; invalid only for an empty mesh or
  // a non-finite p.
  virtual ClosestPoint closest(const Vec3& p) const noexcept = 0;
  // [one thread per state] Same answer as closest(), using and updating
  // `state`. The default ignores the state.
  virtual ClosestPoint closest(const Vec3& p, QueryState& state) const noexcept {
    (void)state;
    return closest(p);
  }
  virtual const char* name() const noexcept = 0;
};

}  // namespace vfix::geometry
