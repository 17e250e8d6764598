// The pieces under coherent point drift, each against the plain computation
// it replaces: the KD-tree, the truncated E-step, the
// Nystrom kernel.
#include <gtest/gtest.h>

#include <cmath>

#include "cpd_test_data.hpp"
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
