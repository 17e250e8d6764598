// How long a curve closest-point query takes, against the haptic thread's
// budget (~1 ms a tick at 1 kHz). A sanity bound, not a benchmark (that is
// vfix_curve_bench): generous enough for a loaded 2-core machine, far below
// what a regression to a brute-force search or an allocating query costs.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <vector>

#include "geometry/curve.hpp"

#include "../unit/geometry/curve_test_support.hpp"
#include "timing_support.hpp"

namespace vfix::timing {
namespace {

using namespace vfix::geometry;

TEST(CurveTiming, QueryTimeIsSmallAndBounded) {
  VFIX_TIMING_NEEDS_OPTIMISED_BUILD();
  CurveOptions o;
  o.tolerance = 0.2e-6;
  const Curve c = Curve::from_fit(std::make_shared<geometry::test::Trefoil>(0.03), o);
  geometry::test::Rng rng(8);
  std::vector<Vec3> trajectory, jumps;
  for (int i = 0; i < 20000; ++i)
    trajectory.push_back(c.point(c.length() * i / 20000.0) + Vec3(0.002, 0.001, 0));
  for (int i = 0; i < 20000; ++i)
    jumps.push_back(rng.in_box(Vec3::Constant(-0.04), Vec3::Constant(0.04)));
  CurveQueryState state;
  double sink = 0;
  // The median of five passes: a preemption lands in one pass, not in all.
  auto per_query_us = [&](const std::vector<Vec3>& ps, bool coherent) {
    std::vector<double> passes;
    for (int pass = 0; pass < 5; ++pass) {
      const auto t0 = std::chrono::steady_clock::now();
      for (const Vec3& p : ps) sink += (coherent ? c.closest(p, state) : c.closest(p)).distance;
      passes.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() /
                       static_cast<double>(ps.size()));
    }
    std::sort(passes.begin(), passes.end());
    return passes[2];
  };
  const double coherent_us = per_query_us(trajectory, true);
  const double global_us = per_query_us(jumps, false);
  std::printf("[ measure  ] %zu segments: coherent trajectory %.2f us/query, random global %.2f us/query\n",
              c.segment_count(), coherent_us, global_us);
  EXPECT_GT(sink, 0);
  // Measured 1.2 us coherent and 3.8 us global on the shared 2-core machine
  // with other builds running (vfix_curve_bench has the unloaded figures);
  // testing all 2048 segments (the brute force) costs some 60x the
  // coherent query's 35.
  EXPECT_LT(coherent_us, 20.0);
  EXPECT_LT(global_us, 100.0);
}

}  // namespace
}  // namespace vfix::timing
