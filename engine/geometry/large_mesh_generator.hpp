// Large closed meshes for tests and benchmarks, generated on demand (never
// committed): a sphere of radius 30 mm (60 mm across, the silicone
// phantom's scale) built from a subdivided cube, each face an n x n grid of
// quads, so 12 n^2 triangles of nearly equal size. Optionally bumpy: the
// radius varies smoothly with direction (+-2 mm), so the surface has
// concave dents as well as convex bumps, as a phantom does; it stays
// star-shaped, hence closed, manifold, consistently oriented and free of
// self-intersections.
// Deterministic (no randomness at all). [any thread] (allocates).
#pragma once

#include <cstddef>

#include "geometry/mesh.hpp"

namespace vfix::geometry {

enum class SurfaceKind { kSmooth, kBumpy };

struct LargeMeshSpec {
  size_t target_triangles = 100000;  // achieved: 12 n^2 with n = round(sqrt(target / 12))
  SurfaceKind kind = SurfaceKind::kSmooth;
  double radius = 0.030;            // m
  double bump_amplitude = 0.002;    // m, kBumpy only
  double bump_frequency = 9;        // bumps per radian of direction, kBumpy only
};

TriangleMesh make_large_mesh(const LargeMeshSpec& spec);

// The surface's radius in unit direction d (what make_large_mesh samples).
double large_mesh_radius(const LargeMeshSpec& spec, const Vec3& d);

}  // namespace vfix::geometry
