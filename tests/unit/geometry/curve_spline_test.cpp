// The Reinsch smoothing spline: against a dense solve of its defining
// equations, its limits (interpolation, straight line), and its smoothing
// rules on data with known noise.
#include "geometry/smoothing_spline.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <cmath>
#include <cstdio>

#include "curve_test_support.hpp"
#include "geometry/curve_parametric.hpp"

namespace {

using namespace vfix::geometry;
using vfix::geometry::test::noisy_arc;
using vfix::geometry::test::Rng;

// Green & Silverman's equations, dense, in the chord-length parameter
// itself: (R + lambda Q'Q) gamma = Q'Y, ghat = Y - lambda Q gamma,
// dof = trace(I - lambda Q (R + lambda Q'Q)^-1 Q').
struct Dense {
  Eigen::MatrixXd ghat;
  double dof;
};
Dense dense_reinsch(const std::vector<Vec3>& pts, double lambda) {
  const std::vector<double> t = chord_lengths(pts);
  const int n = static_cast<int>(pts.size());
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(n, n - 2), R = Eigen::MatrixXd::Zero(n - 2, n - 2);
  for (int j = 1; j + 1 < n; ++j) {
    const double h0 = t[j] - t[j - 1], h1 = t[j + 1] - t[j];
    Q(j - 1, j - 1) = 1 / h0;
    Q(j, j - 1) = -1 / h0 - 1 / h1;
    Q(j + 1, j - 1) = 1 / h1;
    R(j - 1, j - 1) = (h0 + h1) / 3;
    if (j + 1 < n - 1) R(j - 1, j) = R(j, j - 1) = h1 / 6;
  }
  Eigen::MatrixXd Y(n, 3);
  for (int i = 0; i < n; ++i) Y.row(i) = pts[i].transpose();
  const Eigen::MatrixXd B = R + lambda * Q.transpose() * Q;
  const Eigen::MatrixXd gamma = B.ldlt().solve(Q.transpose() * Y);
  const Eigen::MatrixXd hat = Eigen::MatrixXd::Identity(n, n) - lambda * Q * B.ldlt().solve(Q.transpose());
  return {Y - lambda * Q * gamma, hat.trace()};
}

std::vector<Vec3> random_walk(std::size_t n, uint64_t seed) {
  Rng rng(seed);
  std::vector<Vec3> pts{Vec3::Zero()};
  for (std::size_t i = 1; i < n; ++i) {
    pts.push_back(pts.back() + Vec3(rng.uniform(0.2e-3, 2e-3), rng.uniform(-1e-3, 1e-3), rng.uniform(-1e-3, 1e-3)));
  }
  return pts;
}

TEST(SmoothingSpline, MatchesTheDenseReinschSolve) {
  const std::vector<Vec3> pts = random_walk(25, 7);
  for (double lambda : {1e-12, 1e-9, 1e-7, 1e-5}) {  // m^3: from nearly interpolating to nearly straight
    const SmoothingSplineFit fit = fit_smoothing_spline(pts, SmoothingRule::fixed(lambda), Parametrisation::chord_length());
    const Dense ref = dense_reinsch(pts, lambda);
    ASSERT_EQ(fit.spline->values().size(), pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i) {
      EXPECT_LT((fit.spline->values()[i] - ref.ghat.row(static_cast<int>(i)).transpose()).norm(), 1e-12)
          << "lambda " << lambda << " point " << i;
    }
    EXPECT_NEAR(fit.effective_dof, ref.dof, 1e-8 * ref.dof) << "lambda " << lambda;
    EXPECT_DOUBLE_EQ(fit.lambda, lambda);
  }
}

TEST(SmoothingSpline, ZeroLambdaInterpolatesWithNaturalEnds) {
  const std::vector<Vec3> pts = random_walk(15, 3);
  const SmoothingSplineFit fit = fit_smoothing_spline(pts, SmoothingRule::fixed(0), Parametrisation::chord_length());
  const std::vector<double> t = chord_lengths(pts);
  for (std::size_t i = 0; i < pts.size(); ++i) EXPECT_LT((fit.spline->point(t[i]) - pts[i]).norm(), 1e-15);
  EXPECT_LT(fit.residual_rms, 1e-15);
  EXPECT_NEAR(fit.effective_dof, 15.0, 1e-9);
  EXPECT_LT(fit.spline->second_derivative(t.front()).norm(), 1e-12);
  EXPECT_LT(fit.spline->second_derivative(t.back()).norm(), 1e-12);
  EXPECT_LT(fit.rms_error, 1e-9);
}

TEST(SmoothingSpline, DerivativesMatchFiniteDifferences) {
  const std::vector<Vec3> pts = random_walk(20, 5);
  const SmoothingSplineFit fit = fit_smoothing_spline(pts, SmoothingRule::fixed(1e-8));
  const SmoothingSpline& s = *fit.spline;
  const double h = 1e-7;
  for (double f : {0.13, 0.5, 0.77}) {
    const double t = s.u_begin() + f * (s.u_end() - s.u_begin());
    const Vec3 d1 = (s.point(t + h) - s.point(t - h)) / (2 * h);
    const Vec3 d2 = (s.derivative(t + h) - s.derivative(t - h)) / (2 * h);
    EXPECT_LT((s.derivative(t) - d1).norm(), 1e-6 * (1 + d1.norm()));
    EXPECT_LT((s.second_derivative(t) - d2).norm(), 1e-4 * (1 + d2.norm()));
  }
}

TEST(SmoothingSpline, AStraightLineIsKeptForAnyLambda) {
  Rng rng(11);
  std::vector<Vec3> pts;
  double u = 0;
  for (int i = 0; i < 40; ++i, u += rng.uniform(0.1, 1.0)) pts.push_back(Vec3(1, 2, 3) * 1e-3 * u + Vec3(0.01, 0, 0));
  for (double lambda : {0.0, 1e-9, 1e-3}) {
    const SmoothingSplineFit fit = fit_smoothing_spline(pts, SmoothingRule::fixed(lambda));
    EXPECT_LT(fit.residual_rms, 1e-13) << lambda;
    EXPECT_LT(fit.max_error, 1e-12) << lambda;
  }
}

TEST(SmoothingSpline, LargeLambdaTendsToTheLineFit) {
  const std::vector<Vec3> pts = noisy_arc(0.03, 0.5, 50, 1e-4, 2);
  const SmoothingSplineFit fit = fit_smoothing_spline(pts, SmoothingRule::fixed(1e3 * std::pow(0.015, 3)));
  EXPECT_LT(fit.effective_dof, 2.2);
  EXPECT_GT(fit.effective_dof, 2.0);
}

TEST(SmoothingSpline, GcvOnANoisyArcGivesRmsNearSigma) {
  // 120 degrees of a 30 mm radius, noise perpendicular to the arc: the
  // distance of each point to the true arc is its noise.
  const double r = 0.03, sigma = 0.1e-3;
  const std::size_t n = 600;
  const std::vector<Vec3> pts = noisy_arc(r, 2.0944, n, sigma, 42);
  const SmoothingSplineFit fit = fit_smoothing_spline(pts);
  std::printf("[ measure  ] spline GCV arc: n=%zu sigma=%.3f mm -> rms %.4f mm, residual %.4f mm, dof %.1f, lambda %.3g m^3\n",
              n, sigma * 1e3, fit.rms_error * 1e3, fit.residual_rms * 1e3, fit.effective_dof, fit.lambda);
  // Sample RMS of n normal draws: relative spread 1/sqrt(2n) = 3 %; the
  // fit absorbs dof of the n (a further 1-2 %).
  EXPECT_NEAR(fit.rms_error / sigma, 1.0, 0.08);
  EXPECT_GT(fit.effective_dof, 4);
  EXPECT_LT(fit.effective_dof, 40);
  // And the fit is the arc, well inside the noise.
  double worst = 0, sum = 0;
  for (const Vec3& v : fit.curve.vertices()) {
    const double d = std::hypot(std::hypot(v.x(), v.y()) - r, v.z());
    worst = std::max(worst, d);
    sum += d * d;
  }
  EXPECT_LT(std::sqrt(sum / static_cast<double>(fit.curve.vertices().size())), 0.3 * sigma);
  EXPECT_LT(worst, sigma);
}

TEST(SmoothingSpline, PlainChordLengthOnDenseNoisyDataIsFooledAsDocumented) {
  // Spacing (0.1 mm) no larger than the noise: each chord is mostly noise,
  // GCV then follows it. This is why the default parametrisation smooths
  // and corrects (curve_parametrisation.hpp); if this ever passes with a
  // sane dof, the default may be simplified.
  const std::vector<Vec3> pts = noisy_arc(0.03, 2.0944, 600, 0.1e-3, 42);
  const SmoothingSplineFit plain =
      fit_smoothing_spline(pts, SmoothingRule::cross_validation(), Parametrisation::chord_length());
  EXPECT_GT(plain.effective_dof, 300);
  EXPECT_LT(plain.rms_error, 0.5e-4);
}

TEST(SmoothingSpline, IsotropicNoiseGivesSigmaTimesRootTwo) {
  // Of three noise components, the two across the curve make the distance.
  const double sigma = 0.1e-3;
  const std::vector<Vec3> pts = noisy_arc(0.03, 2.0944, 600, sigma, 43, true);
  const SmoothingSplineFit fit = fit_smoothing_spline(pts);
  std::printf("[ measure  ] spline GCV arc, isotropic noise: rms %.4f mm (sigma*sqrt2 = %.4f mm)\n",
              fit.rms_error * 1e3, sigma * std::sqrt(2.0) * 1e3);
  EXPECT_NEAR(fit.rms_error / (sigma * std::sqrt(2.0)), 1.0, 0.1);
}

TEST(SmoothingSpline, TargetRuleHitsTheTargetResidual) {
  const std::vector<Vec3> pts = noisy_arc(0.03, 2.0944, 300, 0.1e-3, 44);
  for (double target : {0.05e-3, 0.1e-3, 0.2e-3}) {
    const SmoothingSplineFit fit = fit_smoothing_spline(pts, SmoothingRule::target(target));
    EXPECT_NEAR(fit.residual_rms, target, 1e-4 * target);
  }
  // More smoothing than a straight line can give is refused, with numbers.
  try {
    fit_smoothing_spline(pts, SmoothingRule::target(0.1));
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("target RMS 100 mm is beyond the smoothest fit"), std::string::npos) << e.what();
  }
}

TEST(SmoothingSpline, RefusesWhatItCannotFit) {
  const std::vector<Vec3> two = {Vec3::Zero(), Vec3::UnitX()};
  EXPECT_THROW(fit_smoothing_spline(two), std::invalid_argument);
  const std::vector<Vec3> dup = {Vec3::Zero(), Vec3::UnitX(), Vec3::UnitX(), Vec3::UnitY()};
  try {
    fit_smoothing_spline(dup);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "fit_smoothing_spline: points 1 and 2 coincide (drop consecutive duplicates first)");
  }
  const std::vector<Vec3> three = {Vec3::Zero(), Vec3::UnitX(), Vec3::UnitY()};
  EXPECT_THROW(fit_smoothing_spline(three, SmoothingRule::fixed(-1)), std::invalid_argument);
  EXPECT_THROW(fit_smoothing_spline(three, SmoothingRule::target(0)), std::invalid_argument);
  EXPECT_NO_THROW(fit_smoothing_spline(three));
}

}  // namespace
