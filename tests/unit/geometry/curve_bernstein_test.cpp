// The Bernstein polynomial: its basis, exact recovery of a polynomial, and
// the least-squares fit on noisy data.
#include "geometry/bernstein.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "curve_test_support.hpp"

namespace {

using namespace vfix::geometry;
using vfix::geometry::test::noisy_arc;
using vfix::geometry::test::Rng;

double binomial(int n, int k) {
  double c = 1;
  for (int i = 1; i <= k; ++i) c = c * (n - k + i) / i;
  return c;
}

TEST(Bernstein, BasisIsTheBinomialFormAndSumsToOne) {
  double b[BernsteinCurve::kMaxDegree + 1];
  for (int n : {1, 3, 10, 30}) {
    for (double u : {0.0, 0.1, 0.5, 0.93, 1.0}) {
      bernstein_basis(n, u, b);
      double sum = 0;
      for (int j = 0; j <= n; ++j) {
        EXPECT_NEAR(b[j], binomial(n, j) * std::pow(u, j) * std::pow(1 - u, n - j), 1e-14) << n << " " << j << " " << u;
        sum += b[j];
      }
      EXPECT_NEAR(sum, 1.0, 1e-14);
    }
  }
}

TEST(Bernstein, EvaluationAndDerivativesMatchTheBasis) {
  Rng rng(1);
  std::vector<Vec3> ctrl(11);
  for (Vec3& c : ctrl) c = rng.in_box(Vec3::Constant(-0.01), Vec3::Constant(0.01));
  const BernsteinCurve c(ctrl);
  double b[BernsteinCurve::kMaxDegree + 1];
  const double h = 1e-6;
  for (double u : {0.0, 0.2, 0.5, 0.81, 1.0}) {
    bernstein_basis(10, u, b);
    Vec3 expect = Vec3::Zero();
    for (int j = 0; j <= 10; ++j) expect += b[j] * ctrl[static_cast<std::size_t>(j)];
    EXPECT_LT((c.point(u) - expect).norm(), 1e-16);
    if (u > 0 && u < 1) {
      EXPECT_LT((c.derivative(u) - (c.point(u + h) - c.point(u - h)) / (2 * h)).norm(), 1e-7);
      EXPECT_LT((c.second_derivative(u) - (c.derivative(u + h) - c.derivative(u - h)) / (2 * h)).norm(), 1e-5);
    }
  }
}

TEST(Bernstein, AnExactPolynomialIsRecovered) {
  // Degree 7 with its own parameters: a degree-7 fit gives back the control
  // points, a degree-10 fit the same curve (its degree elevation).
  Rng rng(2);
  std::vector<Vec3> ctrl(8);
  for (Vec3& c : ctrl) c = rng.in_box(Vec3::Constant(-0.03), Vec3::Constant(0.03));
  const BernsteinCurve truth(ctrl);
  std::vector<double> u;
  std::vector<Vec3> pts;
  for (int i = 0; i < 200; ++i) {
    u.push_back(rng.uniform(0, 1));
    pts.push_back(truth.point(u.back()));
  }
  const BernsteinFit same = fit_bernstein(pts, u, 7);
  for (std::size_t j = 0; j < ctrl.size(); ++j) EXPECT_LT((same.bernstein->control()[j] - ctrl[j]).norm(), 1e-13) << j;
  EXPECT_LT(same.residual_rms, 1e-15);
  const BernsteinFit higher = fit_bernstein(pts, u, 10);
  for (double x = 0; x <= 1.0; x += 0.05) EXPECT_LT((higher.bernstein->point(x) - truth.point(x)).norm(), 1e-13) << x;
  EXPECT_LT(higher.rms_error, 1e-12);
  // One degree short cannot.
  EXPECT_GT(fit_bernstein(pts, u, 6).residual_rms, 1e-6);
}

TEST(Bernstein, ChordLengthFitOfALineIsExact) {
  Rng rng(3);
  std::vector<Vec3> pts;
  double s = 0;
  for (int i = 0; i < 30; ++i, s += rng.uniform(0.1e-3, 2e-3)) pts.push_back(Vec3(0.01, 0.02, 0.0) + s * Vec3(0.6, 0.0, 0.8));
  for (int degree : {1, 10}) {
    const BernsteinFit fit = fit_bernstein(pts, degree, Parametrisation::chord_length());
    EXPECT_LT(fit.residual_rms, 1e-15) << degree;
    EXPECT_LT(fit.rms_error, 1e-15) << degree;
    EXPECT_EQ(fit.parameters.front(), 0.0);
    EXPECT_EQ(fit.parameters.back(), 1.0);
    EXPECT_NEAR(fit.parameters[7], (pts[7] - pts[0]).norm() / (pts.back() - pts[0]).norm(), 1e-15);
    // The default (smoothed, corrected) parameter changes nothing on a line.
    EXPECT_LT(fit_bernstein(pts, degree).rms_error, 1e-15) << degree;
  }
}

TEST(Bernstein, OrderTenOnANoisyArcGivesRmsNearSigma) {
  const double sigma = 0.1e-3;
  const std::vector<Vec3> pts = noisy_arc(0.03, 2.0944, 600, sigma, 45);
  const BernsteinFit fit = fit_bernstein(pts, 10);
  std::printf("[ measure  ] Bernstein 10 arc: sigma=%.3f mm -> rms %.4f mm, residual %.4f mm\n", sigma * 1e3,
              fit.rms_error * 1e3, fit.residual_rms * 1e3);
  EXPECT_NEAR(fit.rms_error / sigma, 1.0, 0.08);
  // The fit is the arc, well inside the noise: its own spread is about
  // sigma * sqrt(11 / 600), larger towards the ends.
  double worst = 0, sum = 0;
  for (const Vec3& v : fit.curve.vertices()) {
    const double d = std::hypot(std::hypot(v.x(), v.y()) - 0.03, v.z());
    worst = std::max(worst, d);
    sum += d * d;
  }
  EXPECT_LT(std::sqrt(sum / static_cast<double>(fit.curve.vertices().size())), 0.3 * sigma);
  EXPECT_LT(worst, sigma);
}

TEST(Bernstein, RefusesWhatItCannotFit) {
  std::vector<Vec3> pts;
  for (int i = 0; i < 10; ++i) pts.push_back(Vec3(i, i * i, 0) * 1e-3);
  try {
    fit_bernstein(pts, 10);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "fit_bernstein: degree 10 needs at least 11 points, found 10");
  }
  EXPECT_THROW(fit_bernstein(pts, 0), std::invalid_argument);
  EXPECT_THROW(fit_bernstein(pts, 31), std::invalid_argument);
  const std::vector<double> same_u(10, 0.5);
  try {
    fit_bernstein(pts, same_u, 3);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "fit_bernstein: the design is rank deficient (rank 1 < 4): too few distinct parameters for degree 3");
  }
  std::vector<double> bad_u(10, 0.5);
  bad_u[3] = 1.5;
  EXPECT_THROW(fit_bernstein(pts, bad_u, 3), std::invalid_argument);
  EXPECT_THROW(BernsteinCurve(std::vector<Vec3>(1)), std::invalid_argument);
}

}  // namespace
