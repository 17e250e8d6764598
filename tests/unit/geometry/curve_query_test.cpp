// The query curve: sampling and evaluation against analytic curves, and the
// closest point (global and coherent) against brute force.
#include "geometry/curve.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>

#include "curve_test_support.hpp"
#include "geometry/smoothing_spline.hpp"

namespace {

using namespace vfix::geometry;
using vfix::geometry::test::Arc;
using vfix::geometry::test::kLighten;
using vfix::geometry::test::Rng;
using vfix::geometry::test::Trefoil;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Equal answers: the same distance to the last bit and, unless two parts of
// the curve tie, the same point and s.
void expect_same(const CurveClosest& got, const CurveClosest& ref, const char* what, int i) {
  ASSERT_TRUE(got.valid()) << what << " query " << i;
  EXPECT_EQ(got.distance, ref.distance) << what << " query " << i;
  EXPECT_LT((got.point - ref.point).norm(), 1e-15) << what << " query " << i;
  EXPECT_NEAR(got.s, ref.s, 1e-14) << what << " query " << i;
}

TEST(CurveQuery, AnArcIsSampledWithinToleranceAndByArcLength) {
  const double r = 0.03, angle = 2.5;
  auto arc = std::make_shared<Arc>(r, angle);
  CurveOptions o;
  o.tolerance = 1e-6;
  const Curve c = Curve::from_fit(arc, o);
  EXPECT_NEAR(c.length(), r * angle, 1e-13);
  EXPECT_LE(c.deviation(), o.tolerance);
  // Sag of a chord of length l on radius r is l^2 / 8r: every segment obeys
  // the tolerance, and none is far shorter than needed.
  const double l_max = std::sqrt(8 * r * o.tolerance);
  for (std::size_t k = 0; k + 1 < c.vertices().size(); ++k) {
    const double l = (c.vertices()[k + 1] - c.vertices()[k]).norm();
    EXPECT_LE(l, l_max * 1.0001);
    EXPECT_GE(l, l_max * 0.45);
  }
  for (double s = 0; s <= c.length(); s += c.length() / 97) {
    const double a = s / r;
    EXPECT_LT((c.point(s) - arc->point(a)).norm(), o.tolerance) << s;
    const Vec3 t = c.tangent(s);
    EXPECT_NEAR(t.norm(), 1.0, 1e-14);
    EXPECT_LT((t - arc->derivative(a) / r).norm(), 1e-3) << s;  // within the chord's turning angle
    EXPECT_NEAR(c.fit_parameter(s), a, 1e-4);
  }
  EXPECT_EQ(c.point(-1), c.vertices().front());
  EXPECT_EQ(c.point(1), c.vertices().back());
}

TEST(CurveQuery, RefineOnFitLandsOnTheArc) {
  const double r = 0.03;
  const Curve c = Curve::from_fit(std::make_shared<Arc>(r, 2.5));
  Rng rng(4);
  for (int i = 0; i < 200; ++i) {
    const double a = rng.uniform(0.05, 2.45);
    const Vec3 p = (r + rng.uniform(-0.01, 0.01)) * Vec3(std::cos(a), std::sin(a), 0) + Vec3(0, 0, rng.uniform(-0.01, 0.01));
    const CurveClosest fine = c.refine_on_fit(p, c.closest(p));
    const double exact = std::hypot(std::hypot(p.x(), p.y()) - r, p.z());
    EXPECT_NEAR(fine.distance, exact, 1e-15) << i;
    EXPECT_NEAR(fine.point.norm(), r, 1e-15) << i;
    EXPECT_NEAR(fine.s, a * r, 1e-12) << i;
    EXPECT_LT((fine.tangent - Vec3(-std::sin(a), std::cos(a), 0)).norm(), 1e-12) << i;
  }
}

// A curve that comes near itself, sampled densely: thousands of segments.
Curve trefoil() {
  CurveOptions o;
  o.tolerance = 0.2e-6;
  return Curve::from_fit(std::make_shared<Trefoil>(0.03), o);
}

TEST(CurveQuery, GlobalAndCoherentEqualBruteForceOnRandomQueries) {
  const Curve c = trefoil();
  ASSERT_GT(c.segment_count(), 2000u);
  Rng rng(5);
  CurveQueryState state;
  for (int i = 0; i < 4000 / kLighten; ++i) {
    const Vec3 p = rng.in_box(Vec3::Constant(-0.04), Vec3::Constant(0.04));
    const CurveClosest ref = c.closest_brute_force(p);
    expect_same(c.closest(p), ref, "global", i);
    expect_same(c.closest(p, state), ref, "coherent", i);  // every query a jump
  }
}

TEST(CurveQuery, CoherentEqualsBruteForceAlongTrajectoriesAndAfterJumps) {
  const Curve c = trefoil();
  Rng rng(6);
  CurveQueryState state;
  uint64_t brute_segments = 0;
  // A tool moving along the curve at 1 kHz, wandering a few mm off it, and
  // every 500 ticks teleported anywhere (a re-registration, a lost device).
  Vec3 offset = Vec3::Zero();
  double s = 0;
  for (int i = 0; i < 6000 / kLighten; ++i) {
    if (i % 500 == 499) {
      s = rng.uniform(0, c.length());
      offset = rng.in_box(Vec3::Constant(-0.01), Vec3::Constant(0.01));
    }
    s = std::fmod(s + 3e-5 + c.length(), c.length());  // 30 mm/s
    for (int k = 0; k < 3; ++k) offset[k] = std::clamp(offset[k] + rng.gaussian(2e-5), -0.006, 0.006);
    const Vec3 p = c.point(s) + offset;
    expect_same(c.closest(p, state), c.closest_brute_force(p), "trajectory", i);
    brute_segments += c.segment_count();
  }
  std::printf("[ measure  ] coherent on %zu segments: %.1f segments and %.1f nodes tested per query (brute force %zu)\n",
              c.segment_count(), static_cast<double>(state.segments) / static_cast<double>(state.calls),
              static_cast<double>(state.nodes) / static_cast<double>(state.calls), c.segment_count());
  EXPECT_LT(state.segments * 20, brute_segments) << "the certification prunes most of the curve";
}

TEST(CurveQuery, TangentIsUnitAndPointsAlongIncreasingS) {
  const Curve c = trefoil();
  Rng rng(7);
  for (int i = 0; i < 2000 / kLighten; ++i) {
    const CurveClosest q = c.closest(rng.in_box(Vec3::Constant(-0.04), Vec3::Constant(0.04)));
    EXPECT_NEAR(q.tangent.norm(), 1.0, 1e-14);
    const Vec3 ahead = c.point(std::min(q.s + 1e-5, c.length())) - c.point(std::max(q.s - 1e-5, 0.0));
    EXPECT_GT(q.tangent.dot(ahead.normalized()), 0.999) << i;
    EXPECT_LT((q.tangent - c.tangent(q.s)).norm(), 1e-9) << "closest and tangent(s) agree";
  }
}

TEST(CurveQuery, NonFiniteInputGivesACleanInvalidAnswerAndKeepsTheState) {
  const Curve c = trefoil();
  CurveQueryState state;
  const CurveClosest first = c.closest(Vec3(0.01, 0.0, 0.0), state);
  ASSERT_TRUE(first.valid());
  const uint32_t kept = state.last_segment;
  for (const Vec3& bad : {Vec3(kNaN, 0, 0), Vec3(0, kInf, 0), Vec3(0, 0, -kInf)}) {
    for (const CurveClosest& q : {c.closest(bad), c.closest(bad, state), c.closest_brute_force(bad)}) {
      EXPECT_FALSE(q.valid());
      EXPECT_EQ(q.distance, kInf);
      EXPECT_EQ(q.point, Vec3::Zero());
      EXPECT_EQ(q.tangent, Vec3::Zero());
    }
    EXPECT_EQ(state.last_segment, kept);
    EXPECT_TRUE(state.primed);
  }
  EXPECT_EQ(c.point(kNaN), Vec3::Zero());
  EXPECT_FALSE(Curve().closest(Vec3::Zero()).valid());
  CurveQueryState fresh;
  EXPECT_FALSE(Curve().closest(Vec3::Zero(), fresh).valid());
  // A stale state from another curve is harmless.
  CurveQueryState stale;
  stale.primed = true;
  stale.last_segment = 1u << 30;
  EXPECT_TRUE(c.closest(Vec3::Zero(), stale).valid());
}

TEST(CurveQuery, PolylineCurvesUseChordLength) {
  const std::vector<Vec3> pts = {{0, 0, 0}, {0.01, 0, 0}, {0.01, 0, 0}, {0.01, 0.02, 0}};
  const Curve c = Curve::from_polyline(pts);
  EXPECT_EQ(c.segment_count(), 2u);  // the duplicate dropped
  EXPECT_DOUBLE_EQ(c.length(), 0.03);
  EXPECT_EQ(c.fit(), nullptr);
  const CurveClosest q = c.closest(Vec3(0.02, 0.005, 0));
  EXPECT_EQ(q.point, Vec3(0.01, 0.005, 0));
  EXPECT_DOUBLE_EQ(q.s, 0.015);
  EXPECT_EQ(c.refine_on_fit(Vec3(0.02, 0.005, 0), q).point, q.point);
  // The corner's tangent bisects its segments.
  EXPECT_LT((c.tangent(0.01) - Vec3(1, 1, 0).normalized()).norm(), 1e-15);
  EXPECT_THROW(Curve::from_polyline(std::vector<Vec3>{Vec3::Zero(), Vec3::Zero()}), std::invalid_argument);
  EXPECT_THROW(Curve::from_polyline(std::vector<Vec3>{Vec3::Zero(), Vec3(kNaN, 0, 0)}), std::invalid_argument);
  const std::vector<Vec3> s = c.sample(0.004);
  ASSERT_EQ(s.size(), 9u);  // 30 mm in 8 steps of 3.75 mm
  EXPECT_EQ(s.front(), pts.front());
  EXPECT_EQ(s.back(), pts.back());
}

TEST(CurveQuery, BadOptionsAndTooFineTolerancesAreRefused) {
  auto arc = std::make_shared<Arc>(0.03, 2.5);
  CurveOptions o;
  o.tolerance = 0;
  EXPECT_THROW(Curve::from_fit(arc, o), std::invalid_argument);
  o.tolerance = 1e-9;
  o.max_vertices = 1000;
  EXPECT_THROW(Curve::from_fit(arc, o), std::length_error);
  EXPECT_THROW(Curve::from_fit(nullptr), std::invalid_argument);
}

// How long a query takes is a timing bound: tests/timing/curve_timing_test.cpp
// (alone on the machine), and its cost per query a benchmark
// (vfix_curve_bench).

TEST(CurveQuery, WorksOnASmoothingSplineFit) {
  Rng rng(9);
  std::vector<Vec3> pts;
  for (int i = 0; i < 150; ++i) {
    const double a = 0.05 * i;
    pts.push_back(Vec3(0.02 * std::cos(a), 0.02 * std::sin(a), 0.001 * a) + Vec3(rng.gaussian(1e-4), rng.gaussian(1e-4), 0));
  }
  const SmoothingSplineFit fit = fit_smoothing_spline(pts);
  CurveQueryState state;
  for (int i = 0; i < 2000 / kLighten; ++i) {
    const Vec3 p = rng.in_box(Vec3(-0.03, -0.03, -0.01), Vec3(0.03, 0.03, 0.02));
    expect_same(fit.curve.closest(p, state), fit.curve.closest_brute_force(p), "spline", i);
  }
}

}  // namespace
