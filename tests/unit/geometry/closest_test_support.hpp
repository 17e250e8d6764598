// Shared by the closest-point tests: how two answers are compared, and an
// independent inside/outside oracle (the generalised winding number).
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "geometry/brute_force_closest.hpp"
#include "geometry/cgal_aabb_closest.hpp"
#include "geometry/closest_mesh.hpp"
#include "geometry/coherent_closest.hpp"
#include "geometry/embree_closest.hpp"
#include "geometry/embree_coherent_closest.hpp"

#include <memory>
#include <vector>

namespace vfix::geometry::test {

// Two backends agree: distance to 1e-9 relative (with a 1e-15 m floor for
// points on the surface), point to 1e-9 relative of the distance plus 1e-12 m,
// and side. The triangle may differ (ties); nothing else may.
inline ::testing::AssertionResult same_answer(const ClosestPoint& a, const ClosestPoint& b) {
  if (a.valid() != b.valid()) return ::testing::AssertionFailure() << "validity differs";
  if (!a.valid()) return ::testing::AssertionSuccess();
  const double d_tol = 1e-9 * std::max(a.distance, b.distance) + 1e-15;
  if (!(std::abs(a.distance - b.distance) <= d_tol)) {
    return ::testing::AssertionFailure() << "distance " << a.distance << " vs " << b.distance << " (tri "
                                         << a.triangle << " vs " << b.triangle << ")";
  }
  const double p_tol = 1e-9 * std::max(a.distance, b.distance) + 1e-12;
  if (!((a.point - b.point).norm() <= p_tol)) {
    return ::testing::AssertionFailure() << "point differs by " << (a.point - b.point).norm() << " (tri "
                                         << a.triangle << " vs " << b.triangle << ", d " << a.distance << ")";
  }
  if (a.distance > 1e-12 && (a.signed_distance < 0) != (b.signed_distance < 0)) {
    return ::testing::AssertionFailure() << "side differs: " << a.signed_distance << " vs " << b.signed_distance;
  }
  return ::testing::AssertionSuccess();
}

// Generalised winding number / (4 pi): 1 inside a closed outward mesh, 0
// outside (van Oosterom & Strackee's solid angle per triangle). Independent
// of the pseudonormals it checks.
inline double winding_number(const ClosestMesh& m, const Vec3& q) {
  double w = 0;
  for (uint32_t t = 0; t < m.triangle_count(); ++t) {
    const auto& c = m.corners(t);
    const Vec3 a = c.v[0] - q, b = c.v[1] - q, d = c.v[2] - q;
    const double la = a.norm(), lb = b.norm(), ld = d.norm();
    const double num = a.dot(b.cross(d));
    const double den = la * lb * ld + a.dot(b) * ld + b.dot(d) * la + d.dot(a) * lb;
    w += 2 * std::atan2(num, den);
  }
  return w / (4 * std::numbers::pi);
}

// Every backend over one mesh; `with_brute` off for large meshes.
struct Backends {
  std::shared_ptr<const ClosestMesh> mesh;
  std::shared_ptr<const EmbreeScene> scene;  // MEDIUM
  std::vector<std::unique_ptr<ClosestPointQuery>> all;
  const ClosestPointQuery* brute = nullptr;
  const ClosestPointQuery* embree = nullptr;
  const ClosestPointQuery* coherent = nullptr;
  const ClosestPointQuery* cgal = nullptr;

  explicit Backends(const TriangleMesh& m, bool with_brute = true, bool all_qualities = true)
      : mesh(ClosestMesh::build(m)), scene(std::make_shared<EmbreeScene>(mesh, EmbreeQuality::kMedium)) {
    if (with_brute) brute = add(std::make_unique<BruteForceClosest>(mesh));
    embree = add(std::make_unique<EmbreeClosest>(scene));
    coherent = add(std::make_unique<CoherentClosest>(mesh));
    cgal = add(std::make_unique<CgalAabbClosest>(mesh));
    add(std::make_unique<EmbreeCoherentClosest>(scene));
    if (all_qualities) {
      for (EmbreeQuality q : {EmbreeQuality::kLow, EmbreeQuality::kHigh}) {
        auto s = std::make_shared<EmbreeScene>(mesh, q);
        add(std::make_unique<EmbreeClosest>(s));
        add(std::make_unique<EmbreeCoherentClosest>(s));
      }
    }
  }
  const ClosestPointQuery* add(std::unique_ptr<ClosestPointQuery> q) {
    all.push_back(std::move(q));
    return all.back().get();
  }
};

}  // namespace vfix::geometry::test
