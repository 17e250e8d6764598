// Closest point on a triangle mesh: the engine's hottest query. One
// interface, several backends, which the tests hold to the same exact
// answer: every backend ends in the same double-precision point-triangle
// routine (point_triangle.hpp) and the same pseudonormals (closest_mesh.hpp).
//   BruteForceClosest      the definition (tests, small meshes)
//   CgalAabbClosest        CGAL's AABB tree (reference; allocates)
//   EmbreeClosest          plain rtcPointQuery (embree_scene.hpp)
//   EmbreeCoherentClosest  walk + bounded rtcPointQuery (kept for comparison)
//   CoherentClosest        the haptic thread's: walk + vfix's OBB tree
// Measured side by side in docs/benchmarks.md.
//
// Threads. A backend is built on the main or modeler thread [main/modeler]
// and is immutable afterwards: closest(p) may be called from any number of
// threads at once [thread-safe]. closest(p, state) is [one thread per state]:
// the haptic thread owns its QueryState and keeps it across ticks. Except
// where a backend says otherwise (CGAL's hint search allocates), no query
// allocates, locks or throws.
//
// Ties. When two triangles are equally close (the closest point on a shared
// edge or vertex), backends may report different triangles, but the point,
// distance, feature's pseudonormal and sign agree: edge and vertex points are
// computed from the shared vertices in a canonical order. On the medial axis
// (two distinct points equally near, as on the bisector plane of two faces)
// the point may differ too; the distance and the side do not.
//
// Exactness is that of double: distances agree to rounding, ~1e-16 of
// |p - point|, so two candidates closer in distance than that are ties.
#pragma once

#include <cstdint>

#include "geometry/mesh.hpp"

namespace vfix::geometry {

// Which feature of the triangle the closest point lies on.
enum class Feature : uint8_t { kNone = 0, kFace, kEdge, kVertex };

// Queries with a coordinate beyond this (m) are refused (invalid result):
// squared distances must stay finite in double.
inline constexpr double kMaxQueryCoordinate = 1e100;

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
  // Open and non-manifold meshes: see pseudonormals.hpp.
  Vec3 normal = Vec3::Zero();
  double signed_distance = 0;    // m, distance with that sign (0 counts as outside)
  bool valid() const noexcept { return triangle != UINT32_MAX; }
};

// What a coherent query remembers between calls: the previous answer, and
// which query object it belongs to (a state handed to another backend or
// mesh starts afresh instead of reading a foreign triangle index). Plain
// data, no allocation: the haptic thread keeps one per query it makes.
struct QueryState {
  Vec3 last_query = Vec3::Zero();
  ClosestPoint last;
  const void* owner = nullptr;
  bool primed = false;
  // Diagnostics, cumulative.
  uint64_t calls = 0;
  uint64_t fallbacks = 0;   // queries answered by a search from scratch
  uint64_t walk_steps = 0;  // triangles moved to by the adjacency walk
  uint64_t corrections = 0; // queries where the certifying search beat the walk

  void reset() noexcept {
    owner = nullptr;
    primed = false;
    last = ClosestPoint{};
  }
};

class ClosestPointQuery {
 public:
  virtual ~ClosestPointQuery() = default;
  // [thread-safe] Exact closest point to p; invalid only for an empty mesh or
  // a non-finite (or beyond kMaxQueryCoordinate) p.
  ClosestPoint closest(const Vec3& p) const noexcept { return find(p); }
  // [one thread per state] Same answer as closest(), using and updating
  // `state`. An invalid query leaves the state as it was.
  ClosestPoint closest(const Vec3& p, QueryState& state) const noexcept { return find_coherent(p, state); }
  // [thread-safe]
  virtual const char* name() const noexcept = 0;

 protected:
  // What a backend implements (distinct names: no hidden overloads). The
  // stateful one defaults to ignoring the state.
  virtual ClosestPoint find(const Vec3& p) const noexcept = 0;
  virtual ClosestPoint find_coherent(const Vec3& p, QueryState& state) const noexcept {
    (void)state;
    return find(p);
  }
};

// [thread-safe] The query is one a backend can answer.
inline bool query_in_range(const Vec3& p) noexcept {
  // Written so that NaN fails every comparison.
  return p.x() >= -kMaxQueryCoordinate && p.x() <= kMaxQueryCoordinate &&
         p.y() >= -kMaxQueryCoordinate && p.y() <= kMaxQueryCoordinate &&
         p.z() >= -kMaxQueryCoordinate && p.z() <= kMaxQueryCoordinate;
}

}  // namespace vfix::geometry
