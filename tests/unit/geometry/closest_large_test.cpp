// 100k triangles (20k under sanitizers, where -O0 CGAL alone takes minutes
// at 100k): Embree (three build qualities), coherent and CGAL agree on
// random and trajectory queries (with jumps), brute force on a sample.
#include <gtest/gtest.h>

#include "../concurrency/sanitizer_build.hpp"
#include "closest_test_support.hpp"
#include "geometry/large_mesh_generator.hpp"
#include "geometry/query_workloads.hpp"

namespace vfix::geometry {
namespace {

using test::Backends;
using test::same_answer;

class ClosestLarge : public ::testing::TestWithParam<SurfaceKind> {};

TEST_P(ClosestLarge, HundredThousandTrianglesAllBackendsAgree) {
  const size_t target = vfix::test::kSanitized ? 20000 : 100000;
  const TriangleMesh m = make_large_mesh({.target_triangles = target, .kind = GetParam()});
  ASSERT_GT(m.triangles.size(), target * 99 / 100);
  Backends b(m, /*with_brute=*/false);
  BruteForceClosest brute(b.mesh);
  const size_t n = vfix::test::kSanitized ? 150 : 2000;
  const std::vector<Vec3> random = random_points_near_surface(*b.mesh, n, 0.010, 21);
  for (size_t i = 0; i < random.size(); ++i) {
    const Vec3& p = random[i];
    const ClosestPoint ref = b.embree->closest(p);
    ASSERT_TRUE(ref.valid());
    for (const auto& backend : b.all) ASSERT_TRUE(same_answer(backend->closest(p), ref)) << backend->name();
    if (i % 40 == 0) {
      ASSERT_TRUE(same_answer(brute.closest(p), ref)) << "brute force at " << p.transpose();
    }
  }
  TrajectorySpec spec;
  spec.count = vfix::test::kSanitized ? 300 : 5000;
  spec.jump_every = 97;
  const std::vector<Vec3> path = surface_trajectory(*b.mesh, *b.embree, spec);
  ASSERT_EQ(path.size(), spec.count);
  // One state per coherent backend (three qualities), as on the haptic thread.
  std::vector<QueryState> states(b.all.size());
  for (size_t k = 0; k < path.size(); ++k) {
    const Vec3& p = path[k];
    const ClosestPoint ref = b.cgal->closest(p);
    for (size_t j = 0; j < b.all.size(); ++j) {
      ASSERT_TRUE(same_answer(b.all[j]->closest(p, states[j]), ref)) << b.all[j]->name() << " step " << k;
    }
    if (k % 100 == 0) {
      ASSERT_TRUE(same_answer(brute.closest(p), ref)) << "brute force step " << k;
    }
  }
  size_t coherent = 0;
  while (b.all[coherent].get() != b.coherent) ++coherent;
  const QueryState& s = states[coherent];
  EXPECT_EQ(s.fallbacks, 1u);
  EXPECT_GT(s.corrections, 0u);
}

INSTANTIATE_TEST_SUITE_P(Surfaces, ClosestLarge, ::testing::Values(SurfaceKind::kSmooth, SurfaceKind::kBumpy),
                         [](const auto& i) { return i.param == SurfaceKind::kSmooth ? "Smooth" : "Bumpy"; });

}  // namespace
}  // namespace vfix::geometry
