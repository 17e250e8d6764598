// Linked with vfix_rtguard: the haptic-thread side of a Curve (coherent and
// global closest point, refinement on the fit, evaluation) makes no
// allocation, lock or throw over thousands of queries; and the same
// measurement does see an allocation when there is one.
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "core/rt_guard.hpp"
#include "curve_test_support.hpp"
#include "geometry/bernstein.hpp"
#include "geometry/curve.hpp"
#include "geometry/smoothing_spline.hpp"

namespace {

using namespace vfix::geometry;
using vfix::geometry::test::Rng;

struct Armed {
  vfix::rt::Counts counts;
  template <class F>
  explicit Armed(F&& body) {
    vfix::rt::reset();
    {
      vfix::rt::ScopedArm arm;
      body();
    }
    counts = vfix::rt::counts();
  }
};

void expect_clean(const vfix::rt::Counts& c) {
  EXPECT_EQ(c.allocations, 0u);
  EXPECT_EQ(c.frees, 0u);
  if (vfix::rt::features().locks) {
    EXPECT_EQ(c.locks, 0u);
  }
  if (vfix::rt::features().throws) {
    EXPECT_EQ(c.throws, 0u);
  }
}

TEST(CurveQueryRtGuard, ThousandsOfQueriesAllocateNothing) {
  ASSERT_TRUE(vfix::rt::available()) << "vfix_rtguard is linked into this test";
  // Off the haptic thread: the fits and their curves (these allocate).
  Rng rng(1);
  std::vector<Vec3> pts;
  for (int i = 0; i < 200; ++i) {
    const double a = 0.03 * i;
    pts.push_back(Vec3(0.02 * std::cos(a), 0.02 * std::sin(a), 0.002 * a) + Vec3(rng.gaussian(2e-4), rng.gaussian(2e-4), 0));
  }
  const SmoothingSplineFit spline = fit_smoothing_spline(pts);
  const BernsteinFit bernstein = fit_bernstein(pts, 10);
  const Curve polyline = Curve::from_polyline(pts);
  std::vector<Vec3> queries;
  for (int i = 0; i < 5000; ++i) {
    queries.push_back(i % 100 == 0 ? rng.in_box(Vec3::Constant(-0.03), Vec3::Constant(0.03))  // jumps
                                   : spline.curve.point(spline.curve.length() * i / 5000.0) + Vec3(0.001, 0, 0.0005));
  }
  queries.push_back(Vec3(std::numeric_limits<double>::quiet_NaN(), 0, 0));

  double sink = 0;
  for (const Curve* c : {&spline.curve, &bernstein.curve, &polyline}) {
    CurveQueryState state;
    const Armed run([&] {
      for (const Vec3& p : queries) {
        const CurveClosest q = c->closest(p, state);
        const CurveClosest fine = c->refine_on_fit(p, q);
        sink += q.distance + fine.distance + c->closest(p).s;
        sink += c->point(q.s).x() + c->tangent(q.s).y() + c->fit_parameter(q.s);
      }
    });
    expect_clean(run.counts);
    EXPECT_GT(state.calls, 4999u);
  }
  EXPECT_NE(sink, 0);
}

TEST(CurveQueryRtGuard, TheMeasurementSeesAnAllocation) {
  ASSERT_TRUE(vfix::rt::available());
  const Curve c = Curve::from_polyline(std::vector<Vec3>{Vec3::Zero(), Vec3::UnitX()});
  std::size_t n = 0;
  const Armed run([&] {
    // The mistake this guards against: building a curve (or sampling one)
    // on the haptic thread.
    n = c.sample(0.1).size();
  });
  EXPECT_EQ(n, 11u);
  EXPECT_GE(run.counts.allocations, 1u);
}

}  // namespace
