// The E-step of coherent point drift: the posteriors
//   P(m | x_n) = k_mn / (sum_j k_jn + c),  k_mn = exp(-|x_n - t_m|^2 / (2 sigma^2)),
//   c = (2 pi sigma^2)^(D/2) w / (1 - w) M / N,
// reduced to what the M-steps need (P is never stored): P1 = P 1, Pt1 = P^T 1,
// With per-centroid weights omega_m (GaussSumParams::weights, mean 1) the
// mixture is BCPD's (Hirose, TPAMI 43(7), 2021, alpha_m = omega_m / M):
//   P(m | x_n) = omega_m k_mn / (sum_j omega_j k_jn + c),
// c unchanged because the weights average 1.
// PX = P X and sum_n log(sum_j k_jn + c) for the likelihood.
// Every x_n's sum is taken relative to its nearest t_m (log-sum-exp), so a
// small sigma or w = 0 never divides by an underflowed zero.
// Threads: [modeler]; starts params.threads - 1 workers.
#pragma once

#include <Eigen/Core>

#include "register/cpd_transform.hpp"

namespace vfix::reg {

struct Posterior {
  Eigen::VectorXd p1;    // M
  Eigen::VectorXd pt1;   // N
  Points px;             // M x 3
  double log_sum = 0;    // sum_n log(sum_m k_mn + c)
  double np() const { return p1.sum(); }
};

struct GaussSumParams {
  double sigma2 = 1;
  double w = 0;
  int threads = 1;
  double cutoff = 1e-10;  // truncated: relative to the nearest pair's Gaussian
  double bin_size = 0.8;  // binned: cell side in units of sigma (measured: P1 0.07 % off on average, 0.5 % at worst)
  // Per moving point t_m, > 0 and finite, mean 1 (cpd.cpp's adaptive
  // weights); must outlive the call. nullptr: equal weights, the plain
  // CPD path (bit for bit the code without weights). The truncated sum's
  // cutoff stays on the unweighted kernels, so the share it drops can grow
  // by up to max w / min w (a few tens with cpd.cpp's floor kappa / (1 + kappa)).
  const Eigen::VectorXd* weights = nullptr;
};

// Every pair. O(M N).
void posterior_direct(const Points& X, const Points& T, const GaussSumParams& p, Posterior& out);
// Pairs within the cutoff of each x_n's nearest t_m, found with a KD-tree on T.
void posterior_truncated(const Points& X, const Points& T, const GaussSumParams& p, Posterior& out);
// Both sets merged into grid cells of side bin_size sigma, each at its
// (weighted) centroid: the sums over a cell's points become one Gaussian at
// the centroid, corrected to second order in the points' spread about it
// (the first moment vanishes there, the covariance enters), a few tenths of
// a per cent off at bin_size 0.8. O(N C_T + M C_X) for C cells:
// for large sigma, where every pair matters and few cells cover the sets.
void posterior_binned(const Points& X, const Points& T, const GaussSumParams& p, Posterior& out);
// How many grid cells of the binned E-step would cover `points`.
Eigen::Index binned_cell_count(const Points& points, const GaussSumParams& p);
// The share of the M N pairs the truncated sum would visit, estimated on a
// few x_n (for EStep::automatic).
double truncated_pair_share(const Points& X, const Points& T, const GaussSumParams& p);

}  // namespace vfix::reg
