// The pieces under coherent point drift, each against the plain computation
// it replaces: the KD-tree, the truncated E-step, the
// Nystrom kernel, the per-centroid mixture weights.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/Geometry>

#include "../concurrency/sanitizer_build.hpp"
#include "cpd_test_data.hpp"
#include "register/cpd.hpp"
#include "register/gauss_sum.hpp"
#include "register/gaussian_kernel.hpp"
#include "register/kd_tree.hpp"
#include "register/low_rank_kernel.hpp"

namespace vfix::reg {
namespace {

TEST(KdTree, RadiusAndNearestMatchBruteForce) {
  const Points p = testdata::sample_phantom(700, 3);
  const Points q = testdata::sample_phantom(50, 4);
  const KdTree tree(p, 8);
  std::vector<Neighbour> nb;
  for (Eigen::Index i = 0; i < q.rows(); ++i) {
    const Vec3 x = q.row(i).transpose();
    const double r2 = 0.004 * 0.004;
    nb.clear();
    tree.radius(x, r2, nb);
    size_t expected = 0;
    Eigen::Index best = 0;
    double best_d2 = 1e300;
    for (Eigen::Index j = 0; j < p.rows(); ++j) {
      const double d2 = (p.row(j).transpose() - x).squaredNorm();
      expected += d2 <= r2 ? 1 : 0;
      if (d2 < best_d2) {
        best_d2 = d2;
        best = j;
      }
    }
    EXPECT_EQ(nb.size(), expected);
    for (const Neighbour& e : nb) EXPECT_LE(e.d2, r2);
    const Neighbour n = tree.nearest(x);
    EXPECT_EQ(n.index, best);
    EXPECT_DOUBLE_EQ(n.d2, best_d2);
  }
}

// The truncated E-step against the direct one, at a sigma where the cutoff
// drops most pairs, with and without outliers.
TEST(GaussSum, TruncatedAgreesWithDirect) {
  const Points x = testdata::sample_phantom(600, 5) / 0.02;
  const Points t = testdata::sample_phantom(500, 6) / 0.02;
  for (const double w : {0.0, 0.1}) {
    for (const double sigma2 : {0.01, 0.1}) {
      const GaussSumParams p{sigma2, w, 2, 1e-10};
      Posterior d, tr;
      posterior_direct(x, t, p, d);
      posterior_truncated(x, t, p, tr);
      if (sigma2 < 0.05) {
        EXPECT_LT(truncated_pair_share(x, t, p), 0.5);
      }
      EXPECT_LT((d.p1 - tr.p1).cwiseAbs().maxCoeff(), 1e-8);
      EXPECT_LT((d.pt1 - tr.pt1).cwiseAbs().maxCoeff(), 1e-8);
      EXPECT_LT((d.px - tr.px).cwiseAbs().maxCoeff(), 1e-7);
      EXPECT_NEAR(d.log_sum, tr.log_sum, 1e-6 * std::abs(d.log_sum));
      // Each x_n's posteriors sum to at most 1 (exactly 1 without outliers).
      EXPECT_NEAR(d.np(), w == 0 ? 600.0 : d.pt1.sum(), 1e-9);
      if (w == 0) {
        EXPECT_NEAR(d.pt1.minCoeff(), 1.0, 1e-12);
      }
    }
  }
}

// The binned E-step at a large sigma (where automatic uses it): P1 and PX
// within 2 % of the direct sums (measured 0.5 % at worst), the likelihood
// within 0.1 %.
TEST(GaussSum, BinnedIsCloseToDirectAtLargeSigma) {
  const Points x = testdata::sample_phantom(800, 8) / 0.025;
  const Points t = testdata::sample_phantom(700, 9) / 0.025;
  for (const double sigma2 : {0.05, 0.5}) {
    const GaussSumParams p{sigma2, 0.0, 2, 1e-10};
    Posterior d, b;
    posterior_direct(x, t, p, d);
    posterior_binned(x, t, p, b);
    EXPECT_LT(((d.p1 - b.p1).array().abs() / d.p1.array()).maxCoeff(), 0.02) << sigma2;
    EXPECT_LT((d.px - b.px).cwiseAbs().maxCoeff(), 0.01 * d.px.cwiseAbs().maxCoeff()) << sigma2;
    EXPECT_NEAR(d.log_sum, b.log_sum, 1e-3 * std::abs(d.log_sum)) << sigma2;
    EXPECT_LT((d.pt1 - b.pt1).cwiseAbs().maxCoeff(), 1e-12);  // w = 0: all 1
  }
}

// Far from every t_m (all kernels underflow) the posteriors stay finite and
// go to the nearest t_m without outliers.
TEST(GaussSum, FarPointsDoNotUnderflow) {
  Points x(1, 3), t(2, 3);
  x << 100, 0, 0;
  t << 0, 0, 0, 1, 0, 0;
  Posterior d, tr;
  posterior_direct(x, t, {1e-4, 0.0, 1, 1e-10}, d);
  posterior_truncated(x, t, {1e-4, 0.0, 1, 1e-10}, tr);
  EXPECT_NEAR(d.p1[1], 1.0, 1e-12);
  EXPECT_NEAR(tr.p1[1], 1.0, 1e-12);
  EXPECT_TRUE(std::isfinite(d.log_sum));
  EXPECT_NEAR(d.log_sum, tr.log_sum, 1e-9);
}

// Weights all 1 are the plain E-step: the same P1, Pt1, PX and likelihood
// from each of the three sums (multiplying by 1 is exact, so only a change
// of the summation would show).
TEST(GaussSum, UnitWeightsGiveThePlainPosteriors) {
  const Points x = testdata::sample_phantom(600, 11) / 0.02;
  const Points t = testdata::sample_phantom(500, 12) / 0.02;
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(t.rows());
  using Step = void (*)(const Points&, const Points&, const GaussSumParams&, Posterior&);
  for (const Step step : {Step(&posterior_direct), Step(&posterior_truncated), Step(&posterior_binned)}) {
    for (const double w : {0.0, 0.1}) {
      for (const double sigma2 : {0.02, 0.5}) {
        GaussSumParams p{sigma2, w, 2, 1e-10};
        Posterior plain, weighted;
        step(x, t, p, plain);
        p.weights = &ones;
        step(x, t, p, weighted);
        EXPECT_LE((plain.p1 - weighted.p1).cwiseAbs().maxCoeff(), 1e-15 * std::max(1.0, plain.p1.cwiseAbs().maxCoeff()));
        EXPECT_LE((plain.pt1 - weighted.pt1).cwiseAbs().maxCoeff(), 1e-15);
        EXPECT_LE((plain.px - weighted.px).cwiseAbs().maxCoeff(), 1e-15 * std::max(1.0, plain.px.cwiseAbs().maxCoeff()));
        EXPECT_LE(std::abs(plain.log_sum - weighted.log_sum), 1e-15 * std::max(1.0, std::abs(plain.log_sum)));
      }
    }
  }
}

// Unequal weights: each sum is P(m | x_n) = w_m k_mn / (sum_j w_j k_jn + c),
// against a plain computation of it.
TEST(GaussSum, WeightsScaleEachCentroidsKernel) {
  const Points x = testdata::sample_phantom(300, 13) / 0.02;
  const Points t = testdata::sample_phantom(200, 14) / 0.02;
  Eigen::VectorXd omega(t.rows());
  for (Eigen::Index m = 0; m < t.rows(); ++m) omega[m] = 0.05 + 1.9 * static_cast<double>((m * 37) % 101) / 100.0;
  omega *= static_cast<double>(t.rows()) / omega.sum();
  for (const double sigma2 : {0.02, 0.5}) {
    const double w = 0.1;
    const double c = std::pow(2 * M_PI * sigma2, 1.5) * w / (1 - w) * static_cast<double>(t.rows()) /
                     static_cast<double>(x.rows());
    Eigen::VectorXd p1 = Eigen::VectorXd::Zero(t.rows()), pt1(x.rows());
    Points px = Points::Zero(t.rows(), 3);
    for (Eigen::Index n = 0; n < x.rows(); ++n) {
      const Eigen::VectorXd k =
          (-(t.rowwise() - x.row(n)).rowwise().squaredNorm().array() / (2 * sigma2)).exp().matrix().cwiseProduct(omega);
      const double sp = k.sum() + c;
      p1 += k / sp;
      px += (k / sp) * x.row(n);
      pt1[n] = k.sum() / sp;
    }
    GaussSumParams p{sigma2, w, 2, 1e-10};
    p.weights = &omega;
    Posterior d, tr, b;
    posterior_direct(x, t, p, d);
    posterior_truncated(x, t, p, tr);
    posterior_binned(x, t, p, b);
    EXPECT_LT((d.p1 - p1).cwiseAbs().maxCoeff(), 1e-10) << sigma2;
    EXPECT_LT((d.pt1 - pt1).cwiseAbs().maxCoeff(), 1e-10) << sigma2;
    EXPECT_LT((d.px - px).cwiseAbs().maxCoeff(), 1e-9) << sigma2;
    EXPECT_LT((tr.p1 - p1).cwiseAbs().maxCoeff(), 1e-8) << sigma2;
    EXPECT_LT((tr.px - px).cwiseAbs().maxCoeff(), 1e-7) << sigma2;
    if (sigma2 > 0.1) {  // where the binned sum is meant to run
      EXPECT_LT(((b.p1 - p1).array().abs() / p1.array()).maxCoeff(), 0.02) << sigma2;
      EXPECT_LT((b.px - px).cwiseAbs().maxCoeff(), 0.01 * px.cwiseAbs().maxCoeff()) << sigma2;
    }
  }
}

// A scan of the top quarter of a sphere (z > r / 2), the model the whole
// sphere, rigid CPD with a scale and joint normalisation: with equal weights
// the uncovered centroids compete for the data and the model shrinks onto
// the patch (10-15 %); adaptive weights let them go and about halve the
// shrink. They do not remove it: the rest is the pull at the scan's rim over
// a sigma of about the model's spacing (measured over 6 seeds and caps of
// z > 0.5-0.7 r: adaptive shrinks less in every one, 6-21 % against 10-33 %;
// docs/registration.md, "Partial CPD").
TEST(CpdWeights, AdaptiveWeightsShrinkTheModelLessOntoAPartialScan) {
  const int n = 800;  // not shrunk under the sanitizers: the effect depends on the sampling
  double shrink_equal = 0, shrink_adaptive = 0;
  for (const uint64_t seed : {21u, 22u}) {
    std::mt19937_64 g(seed);
    auto on_sphere = [&](double z_min) {
      for (;;) {
        Vec3 v(testdata::gaussian(g), testdata::gaussian(g), testdata::gaussian(g));
        v.normalize();
        if (v.z() >= z_min) return Vec3(0.05 * v);
      }
    };
    Points model(n, 3), scan(n / 2, 3);
    for (Eigen::Index i = 0; i < model.rows(); ++i) model.row(i) = on_sphere(-1).transpose();
    const Mat3 R = Eigen::AngleAxisd(0.1, Vec3(1, 2, 0).normalized()).toRotationMatrix();
    const Vec3 t(0.003, -0.002, 0.004);
    for (Eigen::Index i = 0; i < scan.rows(); ++i)
      scan.row(i) = (R * on_sphere(0.5) + t).transpose() +
                    Eigen::RowVector3d(testdata::gaussian(g), testdata::gaussian(g), testdata::gaussian(g)) * 2e-4;
    CpdOptions o;
    o.method = CpdMethod::rigid;
    o.scale = true;
    o.normalisation = Normalisation::joint;
    o.w = 0.05;
    o.tolerance = 1e-8;
    o.max_iterations = 300;
    const CpdResult equal = cpd_register(scan, model, o);
    o.adaptive_weights = true;
    const CpdResult adaptive = cpd_register(scan, model, o);
    EXPECT_LT(equal.transform.scale(), 0.95) << "seed " << seed << ": the shrink this test is about did not happen";
    EXPECT_GT(adaptive.transform.scale(), equal.transform.scale() + 0.02) << "seed " << seed;
    EXPECT_LT(adaptive.transform.scale(), 1.0) << "seed " << seed;
    shrink_equal += 1 - equal.transform.scale();
    shrink_adaptive += 1 - adaptive.transform.scale();
  }
  EXPECT_LT(shrink_adaptive, 0.75 * shrink_equal);
}

TEST(Nystrom, ApproximatesTheKernelOfANormalisedSet) {
  Points y = testdata::sample_phantom(600, 7);
  y = (y.rowwise() - y.colwise().mean()) / std::sqrt((y.rowwise() - y.colwise().mean()).squaredNorm() / 600.0);
  const Eigen::MatrixXd g = gaussian_matrix(y, y, 2.0, 2);
  const LowRankKernel lr = nystrom_kernel(y, 2.0, 80, 2);
  const double err = (g - lr.phi * lr.phi.transpose()).cwiseAbs().maxCoeff();
  EXPECT_LT(err, 1e-6);
  // The landmark expansion reproduces Phi Phi^T w on Y.
  const Eigen::MatrixXd w = Eigen::MatrixXd::Random(600, 3);
  const Eigen::MatrixXd via_phi = lr.phi * (lr.phi.transpose() * w);
  const Eigen::MatrixXd via_landmarks =
      gaussian_expansion(y, lr.landmarks, lr.to_coeff * (lr.phi.transpose() * w), 2.0, 2);
  EXPECT_LT((via_phi - via_landmarks).cwiseAbs().maxCoeff(), 1e-8 * via_phi.cwiseAbs().maxCoeff());
}

}  // namespace
}  // namespace vfix::reg
