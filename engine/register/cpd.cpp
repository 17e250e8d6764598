#include "register/cpd.hpp"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <utility>
#include <vector>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include "register/cpd_steps.hpp"
#include "register/gauss_sum.hpp"
#include "register/normalisation.hpp"

namespace vfix::reg {

const char* to_string(EStep e) noexcept {
  switch (e) {
    case EStep::automatic: return "automatic";
    case EStep::direct: return "direct";
    case EStep::truncated: return "truncated";
    case EStep::binned: return "binned";
  }
  return "?";
}

namespace {

constexpr Eigen::Index kExactMax = 5000;

void check_points(const Points& p, const char* name) {
  if (p.rows() == 0) throw std::invalid_argument(std::string("cpd_register: the ") + name + " is empty");
  for (Eigen::Index i = 0; i < p.rows(); ++i)
    if (!p.row(i).allFinite())
      throw std::invalid_argument(std::string("cpd_register: the ") + name +
                                  " has a non-finite coordinate at row " + std::to_string(i));
}

void check_option(bool ok, const char* what, double value) {
  if (!ok)
    throw std::invalid_argument(std::string("cpd_register: options.") + what + ", got " +
                                std::to_string(value));
}

void validate(const Points& X, const Points& Y, const CpdOptions& o) {
  check_points(X, "fixed set X");
  check_points(Y, "moving set Y");
  check_option(o.w >= 0 && o.w < 1, "w (outlier weight) must be in [0, 1)", o.w);
  check_option(o.beta > 0 && std::isfinite(o.beta), "beta must be positive and finite", o.beta);
  check_option(o.lambda > 0 && std::isfinite(o.lambda), "lambda must be positive and finite", o.lambda);
  check_option(o.max_iterations >= 1, "max_iterations must be at least 1", o.max_iterations);
  check_option(o.tolerance >= 0 && std::isfinite(o.tolerance), "tolerance must be >= 0 and finite",
               o.tolerance);
  check_option(o.sigma2_floor >= 0 && std::isfinite(o.sigma2_floor),
               "sigma2_floor must be >= 0 and finite", o.sigma2_floor);
  check_option(o.sigma2_min >= 0 && std::isfinite(o.sigma2_min), "sigma2_min must be >= 0 and finite",
               o.sigma2_min);
  check_option(o.sigma2_init >= 0 && std::isfinite(o.sigma2_init), "sigma2_init must be >= 0 and finite",
               o.sigma2_init);
  check_option(o.cutoff > 0 && o.cutoff < 1, "cutoff must be in (0, 1)", o.cutoff);
  check_option(o.rank >= 0, "rank must be >= 0", o.rank);
  check_option(o.threads >= 1 && o.threads <= 256, "threads must be in [1, 256]", o.threads);
  check_option(!o.adaptive_weights || (o.kappa > 0 && std::isfinite(o.kappa)),
               "kappa must be positive and finite with adaptive_weights", o.kappa);
  if (o.method == CpdMethod::nonrigid && o.low_rank == LowRank::exact && Y.rows() > kExactMax)
    throw std::invalid_argument("cpd_register: options.low_rank = exact needs M <= " +
                                std::to_string(kExactMax) + " (an M x M matrix), got M = " +
                                std::to_string(Y.rows()));
}

Points spatially_sorted(const Points& p) {
  const Eigen::RowVector3d lo = p.colwise().minCoeff();
  const double extent = std::max((p.colwise().maxCoeff() - lo).maxCoeff(), 1e-300);
  std::vector<std::pair<uint64_t, Eigen::Index>> keys(static_cast<size_t>(p.rows()));
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    uint64_t key = 0;
    uint64_t c[3];
    for (int d = 0; d < 3; ++d)
      c[d] = static_cast<uint64_t>(std::clamp((p(i, d) - lo[d]) / extent, 0.0, 1.0) * 2097151.0);
    for (int b = 20; b >= 0; --b)
      for (int d = 0; d < 3; ++d) key = (key << 1) | ((c[d] >> b) & 1u);
    keys[static_cast<size_t>(i)] = {key, i};
  }
  std::sort(keys.begin(), keys.end());
  Points out(p.rows(), 3);
  for (size_t i = 0; i < keys.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = p.row(keys[i].second);
  return out;
}

// Myronenko's initial sigma^2: the mean squared distance over all pairs,
// sum_mn |x_n - y_m|^2 / (D M N), in closed form.
double initial_sigma2(const Points& X, const Points& Y) {
  const auto n = static_cast<double>(X.rows()), m = static_cast<double>(Y.rows());
  const double s = m * X.squaredNorm() + n * Y.squaredNorm() -
                   2.0 * X.colwise().sum().dot(Y.colwise().sum());
  return s / (3.0 * m * n);
}

// Rank of the Nystrom kernel when not given: the kernel's numerical rank
// grows with (extent / beta)^d; 80 at beta = 2 on a normalised set (RMS
// radius 1) reproduced the exact M-step within 1e-4 of the RMS (measured,
// docs/registration.md).
int automatic_rank(double beta, Eigen::Index m) {
  const double k = 80.0 * std::pow(2.0 / beta, 2.0);
  return static_cast<int>(std::min<double>(static_cast<double>(m), std::clamp(k, 40.0, 800.0)));
}

// The cheapest E-step by a cost model of kernel evaluations: direct M N;
// truncated 2 x the pairs it visits (the tree walk and the scattered
// accumulation, measured against the vectorised direct loop); binned
// (M + N) x the cells each point meets (all of them while they are few,
// else those within the cutoff, through a tree), allowed only while the
// cells number under M / 8, so the last iterations, which set the result,
// are never binned.
EStep choose_e_step(const CpdOptions& o, const Points& X, const Points& T, const GaussSumParams& p) {
  if (o.e_step != EStep::automatic) return o.e_step;
  const auto m = static_cast<double>(T.rows()), n = static_cast<double>(X.rows());
  const double share = truncated_pair_share(X, T, p);
  const double direct = m * n;
  const double truncated = 2.0 * share * m * n;
  double binned = std::numeric_limits<double>::infinity();
  const auto cells = static_cast<double>(binned_cell_count(T, p));
  if (cells < 0.125 * m) binned = (m + n) * (cells <= 256 ? cells : 2.0 * share * cells);
  if (truncated <= direct && truncated <= binned) return EStep::truncated;
  return binned < direct ? EStep::binned : EStep::direct;
}

std::string count_text(const int (&counts)[4]) {
  std::string s;
  for (int e = 1; e < 4; ++e)
    if (counts[e] > 0)
      s += std::string(s.empty() ? "" : ", ") + to_string(static_cast<EStep>(e)) + " x" + std::to_string(counts[e]);
  return s;
}

}  // namespace

CpdResult cpd_register(const Points& fixed_X, const Points& moving_Y, const CpdOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  validate(fixed_X, moving_Y, o);
  Normalised frames = make_frames(fixed_X, moving_Y, o.normalisation);
  // A rigid fit without scale must not get one from the normalisation.
  if (o.method == CpdMethod::rigid && !o.scale) frames.x.scale = frames.y.scale;
  // X only enters through sums over its points, so its order is free: in
  // spatial (Morton) order, neighbouring queries of the tree-based E-steps
  // touch the same nodes and accumulators.
  const Points X = spatially_sorted(frames.x.to_normalised(fixed_X));
  const Points Y = frames.y.to_normalised(moving_Y);

  CpdResult result;
  double sigma2 = o.sigma2_init > 0 ? o.sigma2_init : initial_sigma2(X, Y);
  if (!(sigma2 > 0)) sigma2 = 1.0;  // X and Y coincide point for point: any scale will do
  Points T = Y;
  RigidStep rigid;
  AffineStep affine;
  std::unique_ptr<NonrigidSolver> nonrigid;
  if (o.method == CpdMethod::nonrigid) {
    LowRank mode = o.low_rank;
    if (mode == LowRank::automatic) mode = Y.rows() <= 400 ? LowRank::exact : LowRank::nystrom;
    const int rank = o.rank > 0 ? o.rank : automatic_rank(o.beta, Y.rows());
    nonrigid = std::make_unique<NonrigidSolver>(Y, o.beta, o.lambda, mode, rank, o.threads);
    result.m_step_used = nonrigid->describe();
  } else {
    result.m_step_used = o.method == CpdMethod::rigid ? "rigid" : "affine";
  }

  Posterior post;
  // The adaptive mixture weights omega_m = M pi_m (mean 1), equal at first.
  Eigen::VectorXd omega;
  if (o.adaptive_weights) omega = Eigen::VectorXd::Ones(Y.rows());
  double nll_old = std::numeric_limits<double>::quiet_NaN();
  int counts[4] = {0, 0, 0, 0};  // per EStep
  double truncated_from = 0;      // automatic: the sigma^2 at which truncated first won
  for (int it = 1; it <= o.max_iterations; ++it) {
    if (o.cancel && o.cancel->load(std::memory_order_relaxed)) {
      result.cancelled = true;
      break;
    }
    GaussSumParams gp{sigma2, o.w, o.threads, o.cutoff};
    if (o.adaptive_weights) gp.weights = &omega;
    // Once the tree has won it wins while sigma^2 keeps below where it did
    // (its pairs only get fewer): the choice's own cost, two trees and a
    // binning, is then saved for the long tail of small-sigma iterations.
    const EStep e = truncated_from > 0 && sigma2 <= truncated_from ? EStep::truncated
                                                                   : choose_e_step(o, X, T, gp);
    if (o.e_step == EStep::automatic && e == EStep::truncated && truncated_from == 0) truncated_from = sigma2;
    switch (e) {
      case EStep::truncated: posterior_truncated(X, T, gp, post); break;
      case EStep::binned: posterior_binned(X, T, gp, post); break;
      case EStep::automatic:
      case EStep::direct: posterior_direct(X, T, gp, post); break;
    }
    ++counts[static_cast<int>(e)];
    double nll = -post.log_sum + 1.5 * static_cast<double>(X.rows()) * std::log(sigma2);
    if (nonrigid) nll += nonrigid->regulariser();
    const double change = it == 1 ? std::numeric_limits<double>::infinity()
                                  : std::abs(nll - nll_old) / std::max(std::abs(nll), 1e-300);
    nll_old = nll;
    result.iterations = it;
    if (!(post.np() > 1e-12)) break;  // the uniform term explains all of X: nothing to fit
    if (o.adaptive_weights) {
      // The MAP update of the mixture weights under a symmetric Dirichlet
      // prior (BCPD's alpha_m, Hirose, "A Bayesian Formulation of Coherent
      // Point Drift", IEEE TPAMI 43(7), 2021), its pseudo-count scaled with
      // Np / M so that kappa means the same at any set size. The floor
      // omega_m >= kappa / (1 + kappa) keeps every centroid alive (and the
      // E-step's sums away from zero).
      const auto m = static_cast<double>(Y.rows());
      const double np = post.np(), k = o.kappa * np / m;
      omega = ((post.p1.array() + k) * (m / (np + m * k))).matrix();
    }

    switch (o.method) {
      case CpdMethod::rigid:
        rigid = rigid_m_step(X, Y, post, o.scale);
        T = (Y * (rigid.s * rigid.R).transpose()).rowwise() + rigid.t.transpose();
        sigma2 = rigid.sigma2;
        break;
      case CpdMethod::affine:
        affine = affine_m_step(X, Y, post);
        T = (Y * affine.B.transpose()).rowwise() + affine.t.transpose();
        sigma2 = affine.sigma2;
        break;
      case CpdMethod::nonrigid:
        sigma2 = nonrigid->step(X, post, sigma2, T);
        break;
    }
    if (o.sigma2_min > 0 && sigma2 < o.sigma2_min) sigma2 = o.sigma2_min;
    bool floor = false;
    if (!(sigma2 > o.sigma2_floor)) {  // also a rounding-negative sigma^2 of an exact fit
      sigma2 = std::max(o.sigma2_floor, std::numeric_limits<double>::min());
      floor = true;
    }
    if (o.on_iteration) o.on_iteration(CpdProgress{it, sigma2, nll, change, e});
    if (change <= o.tolerance || floor) {
      result.converged = true;
      break;
    }
  }

  const double xs = frames.x.scale, ys = frames.y.scale;
  switch (o.method) {
    case CpdMethod::rigid: {
      const double s = rigid.s * xs / ys;
      result.transform = CpdTransform::rigid(
          s, rigid.R, frames.x.mean + xs * rigid.t - s * rigid.R * frames.y.mean);
      break;
    }
    case CpdMethod::affine: {
      const Mat3 b = affine.B * (xs / ys);
      result.transform = CpdTransform::affine(b, frames.x.mean + xs * affine.t - b * frames.y.mean);
      break;
    }
    case CpdMethod::nonrigid:
      result.transform = CpdTransform::nonrigid(nonrigid->centres(), nonrigid->coefficients(), o.beta,
                                                frames.y.mean, ys, frames.x.mean, xs);
      break;
  }
  result.moved = frames.x.to_metres(T);
  result.sigma2 = sigma2 * xs * xs;
  result.e_step_used = count_text(counts);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace vfix::reg
