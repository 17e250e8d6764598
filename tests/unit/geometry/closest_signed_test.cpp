// Signed distance at faces, edges and vertices of closed meshes (a cube, an
// icosphere, a torus, a spike), inside and outside, by every backend,
// against an independent oracle (the winding number); the cube also against
// its analytic signed distance. And the documented side rules of open and
// non-manifold meshes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "../concurrency/sanitizer_build.hpp"
#include "closest_test_support.hpp"
#include "geometry/shape_generators.hpp"

namespace vfix::geometry {
namespace {

using test::Backends;

// Query points near every vertex, edge midpoint and face centroid, in
// random directions, at two radii: both sides, all three feature kinds.
std::vector<Vec3> feature_probes(const ClosestMesh& m, double size, uint64_t seed, int per_feature) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0, 1);
  std::vector<Vec3> anchors = m.vertices();
  for (const auto& e : m.topology().edge_vertices) anchors.push_back(0.5 * (m.vertices()[e[0]] + m.vertices()[e[1]]));
  for (uint32_t t = 0; t < m.triangle_count(); ++t) {
    const auto& c = m.corners(t);
    anchors.push_back((c.v[0] + c.v[1] + c.v[2]) / 3);
  }
  std::vector<Vec3> q;
  for (const Vec3& a : anchors) {
    for (int k = 0; k < per_feature; ++k) {
      const Vec3 d = Vec3(g(rng), g(rng), g(rng)).normalized();
      q.push_back(a + (k % 2 ? 1e-4 : 2e-2) * size * d);
    }
  }
  return q;
}

struct SideCount {
  size_t queries = 0, inside = 0, outside = 0;
  size_t by_feature[4] = {0, 0, 0, 0};
};

SideCount check_sides(const TriangleMesh& shape, double size, uint64_t seed, int per_feature = 6) {
  if (vfix::test::kSanitized) per_feature = std::max(2, per_feature / 4);
  Backends b(shape);
  SideCount n;
  for (const Vec3& q : feature_probes(*b.mesh, size, seed, per_feature)) {
    const bool inside = test::winding_number(*b.mesh, q) > 0.5;
    ++n.queries;
    ++(inside ? n.inside : n.outside);
    const ClosestPoint ref = b.brute->closest(q);
    ++n.by_feature[static_cast<int>(ref.feature)];
    for (const auto& backend : b.all) {
      const ClosestPoint r = backend->closest(q);
      EXPECT_TRUE(test::same_answer(r, ref)) << backend->name() << " at " << q.transpose();
      EXPECT_EQ(r.signed_distance < 0, inside)
          << backend->name() << " at " << q.transpose() << " feature " << static_cast<int>(r.feature)
          << " sd " << r.signed_distance;
    }
  }
  // The probes must have met every kind of feature on both sides.
  EXPECT_GT(n.inside, n.queries / 10);
  EXPECT_GT(n.outside, n.queries / 10);
  EXPECT_GT(n.by_feature[static_cast<int>(Feature::kFace)], 0u);
  EXPECT_GT(n.by_feature[static_cast<int>(Feature::kEdge)], 0u);
  EXPECT_GT(n.by_feature[static_cast<int>(Feature::kVertex)], 0u);
  return n;
}

TEST(ClosestSigned, CubeEdgesAndVertices) { check_sides(make_cube(0.02, 1), 0.04, 1); }
TEST(ClosestSigned, SubdividedCubeEdgesAndVertices) { check_sides(make_cube(0.02, 3), 0.04, 2); }
TEST(ClosestSigned, IcosphereEdgesAndVertices) { check_sides(make_icosphere(0.03, 2), 0.06, 3); }
TEST(ClosestSigned, TorusEdgesAndVertices) { check_sides(make_torus(0.02, 0.008, 16, 10), 0.056, 4); }

// A tall thin pyramid: near its apex the face normals point almost
// sideways, so the nearest face's own normal gives the wrong side for many
// points; the pseudonormal must not. (Also shows the probes can fail.)
TriangleMesh spike() {
  TriangleMesh m;
  m.vertices = {{-0.002, -0.002, 0}, {0.002, -0.002, 0}, {0.002, 0.002, 0}, {-0.002, 0.002, 0}, {0, 0, 0.05}};
  m.triangles = {{0, 2, 1}, {0, 3, 2}, {0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};
  return m;
}

TEST(ClosestSigned, SpikeApexWhereFaceNormalsFail) {
  const TriangleMesh m = spike();
  check_sides(m, 0.05, 5, 40);
  Backends b(m);
  size_t face_normal_wrong = 0;
  for (const Vec3& q : feature_probes(*b.mesh, 0.05, 6, 40)) {
    const ClosestPoint r = b.brute->closest(q);
    const bool inside = test::winding_number(*b.mesh, q) > 0.5;
    const bool face_says_inside = (q - r.point).dot(b.mesh->normals().face[r.triangle]) < 0;
    face_normal_wrong += face_says_inside != inside;
  }
  EXPECT_GT(face_normal_wrong, 10u) << "the probes exercise what pseudonormals fix";
}

TEST(ClosestSigned, CubeMatchesItsAnalyticSignedDistance) {
  const double h = 0.02;
  Backends b(make_cube(h, 2));
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-2 * h, 2 * h);
  for (int i = 0; i < 3000; ++i) {
    const Vec3 q(u(rng), u(rng), u(rng));
    const Vec3 d = q.cwiseAbs() - Vec3::Constant(h);
    const double sdf = d.cwiseMax(0.0).norm() + std::min(d.maxCoeff(), 0.0);
    for (const auto& backend : b.all) {
      EXPECT_NEAR(backend->closest(q).signed_distance, sdf, 1e-15) << backend->name() << " " << q.transpose();
    }
  }
}

// Open mesh: a single square (two triangles) in z = 0, normal +z. A
// boundary edge takes its face's normal and a boundary vertex its
// angle-weighted faces: the side is that of the plane, everywhere.
TEST(ClosestSigned, OpenSheetSideIsThePlaneSide) {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  Backends b(m);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 2);
  for (int i = 0; i < 2000; ++i) {
    const Vec3 q(u(rng), u(rng), u(rng) - 0.5);
    for (const auto& backend : b.all) {
      const ClosestPoint r = backend->closest(q);
      EXPECT_EQ(r.signed_distance < 0, q.z() < 0) << backend->name() << " " << q.transpose();
      EXPECT_TRUE(test::same_answer(r, b.brute->closest(q)));
    }
  }
}

// Non-manifold edge: three pages of a book on one spine (the x axis), at
// 0, 30 and 60 degrees. Away from the pages lies a 120-degree wedge whose
// nearest feature is the spine itself: there the side is decided by the
// normalised sum of the three pages' normals, and all backends agree.
// (A fin on a closed edge would not do: with no gap over 180 degrees between
// the faces around an edge, the edge is never the nearest feature.)
TEST(ClosestSigned, NonManifoldEdgeTakesTheSumOfItsFaces) {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}};
  for (double deg : {0.0, 30.0, 60.0}) {
    const double phi = deg * std::numbers::pi / 180;
    m.vertices.emplace_back(0.5, std::cos(phi), std::sin(phi));
    m.triangles.push_back({0, 1, static_cast<uint32_t>(m.vertices.size() - 1)});
  }
  Backends b(m);
  const MeshTopology& topo = b.mesh->topology();
  ASSERT_EQ(topo.nonmanifold_edges, 1u);
  const uint32_t e = topo.triangle_edges[0][0];
  Vec3 sum = Vec3::Zero();
  for (uint32_t f : topo.faces_of_edge(e)) sum += b.mesh->normals().face[f];
  std::mt19937_64 rng(4);
  std::normal_distribution<double> g(0, 1);
  size_t at_edge = 0, inside = 0;
  for (int i = 0; i < 3000; ++i) {
    const Vec3 q = Vec3(0.5, 0, 0) + 0.1 * Vec3(0, g(rng), g(rng)).normalized() + Vec3(0.3 * g(rng), 0, 0);
    const ClosestPoint ref = b.brute->closest(q);
    for (const auto& backend : b.all) EXPECT_TRUE(test::same_answer(backend->closest(q), ref)) << backend->name();
    if (ref.feature == Feature::kEdge && topo.triangle_edges[ref.triangle][ref.feature_index] == e) {
      ++at_edge;
      EXPECT_LT((ref.normal - sum.normalized()).norm(), 1e-15);
      EXPECT_EQ(ref.signed_distance < 0, (q - ref.point).dot(sum) < 0);
      inside += ref.signed_distance < 0;
    }
  }
  EXPECT_GT(at_edge, 300u);
  EXPECT_GT(inside, 50u) << "both sides of the spine's plane occur";
  EXPECT_LT(inside, at_edge - 50);
}

}  // namespace
}  // namespace vfix::geometry
