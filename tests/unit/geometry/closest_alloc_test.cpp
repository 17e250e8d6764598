// Linked with vfix_rtguard: the haptic thread's closest-point queries
// (coherent with a state and without, the Embree-certified coherent design,
// plain Embree, invalid queries among them) make no
// allocation, lock or throw over thousands of queries; and the guard does
// see the CGAL backend's allocations (so a zero here means something).
#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "../concurrency/sanitizer_build.hpp"
#include "closest_test_support.hpp"
#include "core/rt_guard.hpp"
#include "geometry/large_mesh_generator.hpp"
#include "geometry/query_workloads.hpp"

namespace vfix::geometry {
namespace {

TEST(ClosestRtGuard, CoherentAndEmbreeQueriesAllocateNothing) {
  ASSERT_TRUE(rt::available()) << "vfix_rtguard is linked into this test";
  test::Backends b(make_large_mesh({.target_triangles = vfix::test::kSanitized ? 5000 : 20000,
                                    .kind = SurfaceKind::kBumpy}),
                   /*with_brute=*/false, /*all_qualities=*/false);
  TrajectorySpec spec;
  spec.count = 5000;
  spec.jump_every = 200;
  const std::vector<Vec3> path = surface_trajectory(*b.mesh, *b.embree, spec);
  std::vector<ClosestPoint> out(path.size());  // preallocated, as the haptic thread's buffers are
  QueryState state, embree_state;
  const ClosestPointQuery* embree_coherent = nullptr;
  for (const auto& q : b.all) {
    if (std::string(q->name()) == "embree-coherent") embree_coherent = q.get();
  }
  ASSERT_NE(embree_coherent, nullptr);
  const Vec3 nan(std::numeric_limits<double>::quiet_NaN(), 0, 0);
  double checksum = 0;

  rt::reset();
  {
    rt::ScopedArm arm;
    for (size_t k = 0; k < path.size(); ++k) {
      out[k] = b.coherent->closest(path[k], state);
      if (k % 10 == 0) checksum += b.embree->closest(path[k]).distance;
      if (k % 10 == 5) checksum += b.coherent->closest(path[k]).distance;  // stateless: a full tree search
      checksum += embree_coherent->closest(path[k], embree_state).distance;
      if (k % 100 == 0) checksum += b.coherent->closest(nan, state).valid() ? 1 : 0;
    }
  }
  const rt::Counts c = rt::counts();
  EXPECT_EQ(c.allocations, 0u);
  EXPECT_EQ(c.frees, 0u);
  if (rt::features().locks) {
    EXPECT_EQ(c.locks, 0u);
  }
  if (rt::features().throws) {
    EXPECT_EQ(c.throws, 0u);
  }
  EXPECT_EQ(rt::features().locks, !vfix::test::kSanitized);

  // The answers were real.
  EXPECT_EQ(state.calls, path.size());
  EXPECT_GT(checksum, 0);
  for (size_t k = 0; k < path.size(); k += 250) EXPECT_TRUE(test::same_answer(out[k], b.cgal->closest(path[k])));
}

TEST(ClosestRtGuard, TheGuardSeesCgalHintSearchAllocate) {
  ASSERT_TRUE(rt::available());
  test::Backends b(make_large_mesh({.target_triangles = 2000}), false, false);
  const Vec3 p(0.01, 0.02, 0.03);
  (void)b.cgal->closest(p);  // any one-time lazy work happens outside the armed window
  rt::reset();
  {
    rt::ScopedArm arm;
    for (int i = 0; i < 100; ++i) (void)b.cgal->closest(p);
  }
  EXPECT_GE(rt::counts().allocations, 100u) << "CGAL's k-d tree hint search allocates per query";
}

}  // namespace
}  // namespace vfix::geometry
