// The phantom's target path and its "digitised" version, and the paper's
// two fits of it (section 4.1: a thin spline, RMS 0.73 mm; section 5: a
// 10th-order Bernstein polynomial).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "geometry/bernstein.hpp"
#include "geometry/curve_fit_error.hpp"
#include "geometry/phantom_generator.hpp"
#include "geometry/smoothing_spline.hpp"

namespace {

using namespace vfix::geometry;

TEST(PhantomCurve, PointsLieOnTheSurface) {
  const PhantomParams p;
  PhantomPath path;
  const std::vector<Vec3> analytic = make_phantom_curve(p, path);
  ASSERT_EQ(analytic.size(), 200u);
  for (const Vec3& q : analytic) EXPECT_EQ(q.z(), phantom_height(p, q.x(), q.y()));
  path.on_mesh = true;
  const std::vector<Vec3> on_mesh = make_phantom_curve(p, path);
  double worst = 0;
  for (std::size_t i = 0; i < on_mesh.size(); ++i) {
    EXPECT_EQ(on_mesh[i].z(), phantom_mesh_height(p, on_mesh[i].x(), on_mesh[i].y()));
    worst = std::max(worst, std::abs(on_mesh[i].z() - analytic[i].z()));
  }
  // The triangulation's own error at 1 mm cells: about h^2 / 8 times the
  // height's curvature (a / sigma^2 = 0.11 / mm for the sharpest bump), in
  // two directions.
  EXPECT_LT(worst, 30e-6);
  EXPECT_EQ(analytic.front().x(), path.x_begin);
  EXPECT_EQ(analytic.back().x(), path.x_end);
  // The S climbs: the path's height range is the bumps', not just the base.
  double zlo = 1, zhi = 0;
  for (const Vec3& q : analytic) {
    zlo = std::min(zlo, q.z());
    zhi = std::max(zhi, q.z());
  }
  EXPECT_GT(zhi - zlo, 0.003);
}

TEST(PhantomCurve, DigitisedIsSeededNoiseOfTheGivenSigma) {
  const PhantomParams p;
  PhantomPath path;
  path.points = 3000;
  PhantomDigitiser d;
  d.spacing_jitter = 0;  // on the exact samples, so the difference is the noise
  const std::vector<Vec3> exact = make_phantom_curve(p, path);
  const std::vector<Vec3> noisy = digitise_phantom_curve(p, path, d);
  EXPECT_EQ(noisy, digitise_phantom_curve(p, path, d)) << "the same seed, the same points";
  d.seed = 2;
  EXPECT_NE(noisy, digitise_phantom_curve(p, path, d));
  Vec3 mean = Vec3::Zero(), sq = Vec3::Zero();
  for (std::size_t i = 0; i < exact.size(); ++i) {
    const Vec3 e = noisy[i] - exact[i];
    mean += e;
    sq += e.cwiseProduct(e);
  }
  mean /= 3000.0;
  sq /= 3000.0;
  for (int c = 0; c < 3; ++c) {
    EXPECT_LT(std::abs(mean[c]), 4 * 0.5e-3 / std::sqrt(3000.0)) << c;
    EXPECT_NEAR(std::sqrt(sq[c]) / 0.5e-3, 1.0, 0.05) << c;
  }
}

TEST(PhantomCurve, JitterKeepsOrderAndEnds) {
  const PhantomParams p;
  const std::vector<Vec3> noisy = digitise_phantom_curve(p, PhantomPath{}, PhantomDigitiser{0.0, 0.9, 3});
  for (std::size_t i = 1; i < noisy.size(); ++i) EXPECT_GT(noisy[i].x(), noisy[i - 1].x()) << i;
  EXPECT_EQ(noisy.front().x(), PhantomPath{}.x_begin);
  EXPECT_THROW(digitise_phantom_curve(p, PhantomPath{}, PhantomDigitiser{0.0, 1.0, 3}), std::invalid_argument);
  PhantomPath off;
  off.y_amplitude = 0.04;  // leaves the top
  EXPECT_THROW(make_phantom_curve(p, off), std::invalid_argument);
}

// The paper's situation: ~100-200 hand-digitised points, sub-millimetre
// noise; both fits should give an RMS near the noise (the paper: 0.73 mm)
// and follow the true path more closely than the points do.
TEST(PhantomCurve, PaperLikeFitsGiveSubMillimetreRms) {
  const PhantomParams p;
  PhantomPath path;
  path.points = 150;
  const std::vector<Vec3> digitised = digitise_phantom_curve(p, path);
  const std::vector<Vec3> truth = make_phantom_curve(p, [] {
    PhantomPath dense;
    dense.points = 2000;
    return dense;
  }());

  const SmoothingSplineFit spline = fit_smoothing_spline(digitised);
  const BernsteinFit bernstein = fit_bernstein(digitised, 10);
  const FitError spline_truth = measure_fit_error(spline.curve, truth);
  const FitError bernstein_truth = measure_fit_error(bernstein.curve, truth);
  std::printf("[ measure  ] digitised phantom path (%zu points, sigma 0.5 mm/axis):\n"
              "[ measure  ]   spline GCV:   rms %.3f mm, max %.3f mm, dof %.1f; true path within rms %.3f mm\n"
              "[ measure  ]   Bernstein 10: rms %.3f mm, max %.3f mm; true path within rms %.3f mm, max %.3f mm\n",
              digitised.size(), spline.rms_error * 1e3, spline.max_error * 1e3, spline.effective_dof,
              spline_truth.rms * 1e3, bernstein.rms_error * 1e3, bernstein.max_error * 1e3,
              bernstein_truth.rms * 1e3, bernstein_truth.max * 1e3);
  for (double rms : {spline.rms_error, bernstein.rms_error}) {
    EXPECT_LT(rms, 1e-3);
    EXPECT_GT(rms, 0.5e-3);  // a fit cannot beat the noise by much: it would be fitting it
  }
  // The fits' own spread, sigma * sqrt(2 dof / n) = 0.23 mm for the spline;
  // the polynomial adds its bias (0.09 mm RMS on the exact path).
  EXPECT_LT(spline_truth.rms, 0.3e-3);
  EXPECT_LT(bernstein_truth.rms, 0.35e-3);
}

}  // namespace
