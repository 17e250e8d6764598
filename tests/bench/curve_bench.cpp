// Closest point on a curve, per query: the coherent search along a
// trajectory (what curve_following does each tick) and the global search
// from random points (a jump), on a trefoil fitted to 0.2 um (thousands of
// segments, passing near itself). The speed target of the timing suite's
// sanity bound (tests/timing/curve_timing_test.cpp) lives here.
//
//   vfix_curve_bench [google benchmark flags]
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "geometry/curve.hpp"

#include "../unit/geometry/curve_test_support.hpp"

namespace {

using namespace vfix::geometry;
using vfix::geometry::Vec3;

const Curve& trefoil() {
  static const Curve c = [] {
    CurveOptions o;
    o.tolerance = 0.2e-6;
    return Curve::from_fit(std::make_shared<test::Trefoil>(0.03), o);
  }();
  return c;
}

void BM_CurveClosestCoherentTrajectory(benchmark::State& state) {
  const Curve& c = trefoil();
  std::vector<Vec3> trajectory;
  for (int i = 0; i < 20000; ++i)
    trajectory.push_back(c.point(c.length() * i / 20000.0) + Vec3(0.002, 0.001, 0));
  CurveQueryState q;
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(c.closest(trajectory[k], q).distance);
    k = k + 1 == trajectory.size() ? 0 : k + 1;
  }
  state.counters["segments"] = static_cast<double>(c.segment_count());
}
BENCHMARK(BM_CurveClosestCoherentTrajectory);

void BM_CurveClosestGlobalRandom(benchmark::State& state) {
  const Curve& c = trefoil();
  test::Rng rng(8);
  std::vector<Vec3> jumps;
  for (int i = 0; i < 20000; ++i) jumps.push_back(rng.in_box(Vec3::Constant(-0.04), Vec3::Constant(0.04)));
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(c.closest(jumps[k]).distance);
    k = k + 1 == jumps.size() ? 0 : k + 1;
  }
}
BENCHMARK(BM_CurveClosestGlobalRandom);

}  // namespace

BENCHMARK_MAIN();
