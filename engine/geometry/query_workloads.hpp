// Query points for tests and benchmarks, deterministic for a seed:
// - random points within a distance band of a mesh's surface;
// - a haptic trajectory: a point gliding over the surface at a set step per
//   query, its height above the surface varying smoothly (inside and
//   outside), optionally with jumps to random places (what makes a coherent
//   query fall back to a wide search).
// [any thread] (allocates; not for the haptic thread).
#pragma once

#include <cstdint>
#include <vector>

#include "geometry/closest_mesh.hpp"

namespace vfix::geometry {

// Points at a uniformly random signed offset in [-max_offset, max_offset]
// along the face normal of a random point of a random triangle (chosen by
// area), so each is at most max_offset from the surface.
std::vector<Vec3> random_points_near_surface(const ClosestMesh& mesh, size_t count, double max_offset,
                                             uint64_t seed);

struct TrajectorySpec {
  size_t count = 10000;
  double step = 0.001;              // m per query along the surface
  double height_mean = 0.0015;      // m above the surface (negative: inside)
  double height_amplitude = 0.002;  // m, the height oscillates by this
  double height_period = 157;       // queries per oscillation
  double turn_rate = 0.15;          // rad per query, the heading's random walk
  size_t jump_every = 0;            // 0: never; else every k-th point is a random one
  double jump_max_offset = 0.010;   // m, offset band of jump points
  uint64_t seed = 1;
};

// The glide is computed with `query` (any exact backend): each step moves
// the surface point along the heading, re-projects it onto the surface and
// lifts it by the height along the pseudonormal there.
std::vector<Vec3> surface_trajectory(const ClosestMesh& mesh, const ClosestPointQuery& query,
                                     const TrajectorySpec& spec);

}  // namespace vfix::geometry
