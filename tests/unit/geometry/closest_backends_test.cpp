// Every backend gives the same exact answer as brute force on small
// meshes, for random, far, on-surface and trajectory queries; and the edge
// cases: empty mesh, non-finite queries, a state moved between queries,
// invalid meshes.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>

#include "../concurrency/sanitizer_build.hpp"
#include "closest_test_support.hpp"
#include "geometry/large_mesh_generator.hpp"
#include "geometry/query_workloads.hpp"
#include "geometry/shape_generators.hpp"

namespace vfix::geometry {
namespace {

using test::Backends;
using test::same_answer;

void agree_on(const TriangleMesh& shape, size_t n, uint64_t seed) {
  if (vfix::test::kSanitized) n = std::min<size_t>(n, 100);
  Backends b(shape);
  std::vector<Vec3> q = random_points_near_surface(*b.mesh, n, 0.010, seed);
  // Far away, and exactly on vertices and on the surface.
  q.emplace_back(1, 2, 3);
  q.emplace_back(-5, 0.001, 0);
  const size_t every = vfix::test::kSanitized ? 97 : 7;
  for (size_t v = 0; v < b.mesh->vertex_count(); v += every) q.push_back(b.mesh->vertices()[v]);
  for (const Vec3& p : random_points_near_surface(*b.mesh, 50, 0.0, seed + 1)) q.push_back(p);
  QueryState state;
  for (const Vec3& p : q) {
    const ClosestPoint ref = b.brute->closest(p);
    ASSERT_TRUE(ref.valid());
    for (const auto& backend : b.all) {
      ASSERT_TRUE(same_answer(backend->closest(p), ref)) << backend->name() << " at " << p.transpose();
    }
    ASSERT_TRUE(same_answer(b.coherent->closest(p, state), ref)) << "coherent with state at " << p.transpose();
  }
}

TEST(ClosestBackends, AgreeWithBruteForceOnACube) { agree_on(make_cube(0.02, 4), 400, 1); }
TEST(ClosestBackends, AgreeWithBruteForceOnAnIcosphere) { agree_on(make_icosphere(0.03, 3), 400, 2); }
TEST(ClosestBackends, AgreeWithBruteForceOnATorus) { agree_on(make_torus(0.02, 0.008, 40, 20), 400, 3); }
TEST(ClosestBackends, AgreeWithBruteForceOnABumpySphere) {
  agree_on(make_large_mesh({.target_triangles = 10000, .kind = SurfaceKind::kBumpy}),
           vfix::test::kSanitized ? 40 : 1500, 4);
}

TEST(ClosestBackends, TrajectoryWithJumpsAgreesAndExercisesTheFallback) {
  Backends b(make_large_mesh({.target_triangles = 10000, .kind = SurfaceKind::kBumpy}));
  TrajectorySpec spec;
  spec.count = vfix::test::kSanitized ? 300 : 3000;
  spec.jump_every = 50;
  const std::vector<Vec3> path = surface_trajectory(*b.mesh, *b.embree, spec);
  ASSERT_EQ(path.size(), spec.count);
  QueryState state;
  for (const Vec3& p : path) {
    const ClosestPoint ref = b.brute->closest(p);
    ASSERT_TRUE(same_answer(b.coherent->closest(p, state), ref)) << p.transpose();
  }
  EXPECT_EQ(state.calls, spec.count);
  EXPECT_EQ(state.fallbacks, 1u) << "only the first query searches from scratch";
  EXPECT_GT(state.walk_steps, spec.count) << "the walk moves along the path";
  EXPECT_GT(state.corrections, 0u) << "jumps leave the walk at the wrong place; the search corrects it";
}

TEST(ClosestBackends, EmptyMeshGivesInvalidAnswers) {
  Backends b(TriangleMesh{});
  QueryState state;
  for (const auto& backend : b.all) {
    EXPECT_FALSE(backend->closest(Vec3(0, 0, 0)).valid()) << backend->name();
    EXPECT_FALSE(backend->closest(Vec3(1, 2, 3), state).valid()) << backend->name();
  }
  EXPECT_FALSE(state.primed);
}

TEST(ClosestBackends, NonFiniteOrHugeQueriesGiveInvalidAnswersAndKeepTheState) {
  Backends b(make_icosphere(0.03, 2));
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  const Vec3 bad[] = {{nan, 0, 0}, {0, inf, 0}, {0, 0, -inf}, {1e200, 0, 0}, {nan, nan, nan}};
  QueryState state;
  const Vec3 good(0.031, 0.001, 0.002);
  const ClosestPoint first = b.coherent->closest(good, state);
  ASSERT_TRUE(first.valid());
  for (const Vec3& p : bad) {
    for (const auto& backend : b.all) {
      EXPECT_FALSE(backend->closest(p).valid()) << backend->name();
      EXPECT_FALSE(backend->closest(p, state).valid()) << backend->name();
    }
  }
  EXPECT_TRUE(state.primed);
  EXPECT_TRUE(same_answer(b.coherent->closest(good + Vec3(0, 0.0005, 0), state),
                          b.brute->closest(good + Vec3(0, 0.0005, 0))));
  // Far (a kilometre) but resolvable: still exact. (Far beyond
  // |p| * 1e-16 ~ feature size the nearest vertex is not resolvable in double.)
  const Vec3 far(1e3, -3e2, 5);
  EXPECT_TRUE(same_answer(b.coherent->closest(far, state), b.brute->closest(far)));
  EXPECT_TRUE(same_answer(b.embree->closest(far), b.brute->closest(far)));
}

TEST(ClosestBackends, AStateFromAnotherQueryStartsAfresh) {
  Backends small(make_icosphere(0.03, 1));
  Backends big(make_large_mesh({.target_triangles = 5000, .kind = SurfaceKind::kBumpy}));
  QueryState state;
  const Vec3 p(0.01, 0.02, 0.025);
  ASSERT_TRUE(big.coherent->closest(p, state).valid());
  ASSERT_GT(state.last.triangle, small.mesh->triangle_count()) << "the foreign index would be out of range";
  const uint64_t before = state.fallbacks;
  EXPECT_TRUE(same_answer(small.coherent->closest(p, state), small.brute->closest(p)));
  EXPECT_EQ(state.fallbacks, before + 1);
}

TEST(ClosestBackends, InvalidMeshesAreRefusedWithAReason) {
  TriangleMesh m = make_cube(1, 1);
  m.triangles.push_back({0, 1, 99});
  try {
    ClosestMesh::build(m);
    FAIL() << "expected a refusal";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("triangle 12 uses vertex 99"), std::string::npos) << e.what();
  }
  TriangleMesh n = make_cube(1, 1);
  n.vertices[3].x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(ClosestMesh::build(n), std::invalid_argument);
}

TEST(ClosestBackends, DegenerateTrianglesInTheMesh) {
  TriangleMesh m = make_cube(0.02, 2);
  // Zero-area triangles: a repeated vertex, and three collinear vertices.
  const uint32_t a = m.triangles[0][0], b0 = m.triangles[0][1];
  m.triangles.push_back({a, a, b0});
  m.vertices.push_back(0.5 * (m.vertices[a] + m.vertices[b0]));
  m.triangles.push_back({a, b0, static_cast<uint32_t>(m.vertices.size() - 1)});
  Backends b(m);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0, 0.01);
  for (int i = 0; i < 500; ++i) {
    const Vec3 p = m.vertices[a] + Vec3(g(rng), g(rng), g(rng));
    const ClosestPoint ref = b.brute->closest(p);
    for (const auto& backend : b.all) EXPECT_TRUE(same_answer(backend->closest(p), ref)) << backend->name();
  }
}

TEST(ClosestBackends, ComparisonCanFail) {
  // same_answer is the bar for every test here: it must see a 1e-8 change.
  ClosestPoint a;
  a.triangle = 0;
  a.distance = 0.01;
  a.signed_distance = 0.01;
  ClosestPoint b = a;
  b.distance *= 1 + 1e-8;
  EXPECT_FALSE(same_answer(a, b));
  b = a;
  b.point.x() += 1e-9;
  EXPECT_FALSE(same_answer(a, b));
  b = a;
  b.signed_distance = -b.signed_distance;
  EXPECT_FALSE(same_answer(a, b));
}

}  // namespace
}  // namespace vfix::geometry
