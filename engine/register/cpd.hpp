// Coherent point drift (Myronenko & Song, "Point Set Registration: Coherent
// Point Drift", IEEE TPAMI 32(12), 2010): the registration T2 <- DReg(P_explore,
// P_a) of the paper's section 4. X (N x 3) is the fixed set (the exploration
// data), Y (M x 3) the moving one (the model's points); the result moves Y
// onto X and carries a transform that moves any other point set the same way
// (the model's mesh, its fixture curve).
//
// The sets are normalised first (each to zero mean and unit RMS radius, as
// Myronenko's code does), so beta, lambda and the internal sigma^2 are in
// normalised units, not metres; everything the result reports is in metres.
// The equations, the approximations and their measured error are in
// docs/registration.md.
//
// Threads: [modeler] (off the haptic thread). cpd_register allocates, may use
// `threads` worker threads of its own, and keeps no state between calls.
#pragma once

#include <atomic>
#include <functional>
#include <string>

#include "register/cpd_transform.hpp"

namespace vfix::reg {

enum class CpdMethod { rigid, affine, nonrigid };

// How the E-step sums the Gaussians of every (x_n, y_m) pair.
enum class EStep {
  automatic,  // per iteration, the cheapest by a cost model: binned or direct
              // while sigma is large, truncated after
  direct,     // every pair: O(M N) per iteration, the reference
  truncated,  // only pairs within the kernel cutoff, found with a KD-tree
  binned,     // both sets merged into grid cells of side 0.8 sigma, to second
              // order: for large sigma (~0.1 % off; cheap while cells are few)
};

// How the non-rigid M-step treats the M x M kernel matrix G.
enum class LowRank {
  automatic,  // exact up to M = 400, Nystrom above
  exact,      // G itself, Cholesky of (sqrt(dP) G sqrt(dP) + lambda sigma^2 I): O(M^3); M <= 5000
  nystrom,    // G ~ Phi Phi^T on `rank` landmarks, Woodbury: O(M k^2)
};

enum class Normalisation {
  separate,  // X and Y each to zero mean and unit RMS radius (Myronenko)
  joint,     // both with Y's mean and radius: keeps where X lies relative to
             // Y, for a partial X (an exploration covering part of the model)
  none,      // metres as given (beta, lambda then in metres too)
};

struct CpdProgress {
  int iteration = 0;
  double sigma2 = 0;   // normalised units, after this iteration's M-step
  double nll = 0;      // negative log-likelihood (up to a constant) at the E-step
  double change = 0;   // |nll - previous| / |nll|
  EStep e_step = EStep::direct;  // what this iteration's E-step ran
};

struct CpdOptions {
  CpdMethod method = CpdMethod::nonrigid;
  double w = 0.0;        // outlier weight, [0, 1): the share of X the uniform term explains
  double beta = 2.0;     // non-rigid: Gaussian kernel width of G, normalised units, > 0
  double lambda = 2.0;   // non-rigid: smoothness weight, > 0
  bool scale = true;     // rigid: estimate the scale s (false: s = 1)
  int max_iterations = 150;
  double tolerance = 1e-5;       // on the relative change of the negative log-likelihood
  double sigma2_floor = 1e-12;   // normalised units: stop when sigma^2 falls below it
  // Normalised units: the first iteration's sigma^2. 0: Myronenko's, the
  // mean squared distance over all pairs (a start from anywhere). A caller
  // whose sets are already close (after a rigid start) gives a small one, so
  // that the first iterations do not pull every centroid to the data's
  // centroid.
  double sigma2_init = 0;
  // Normalised units: sigma^2 is held at least this, and the iterations go
  // on (unlike sigma2_floor, which stops them). 0: none. Where the moving
  // points are sparser than the noise, a sigma shrinking below their
  // spacing turns the fit into interpolation (the regulariser weighs by
  // lambda sigma^2) and slides the centroids onto the data along the surface.
  double sigma2_min = 0;
  Normalisation normalisation = Normalisation::separate;
  EStep e_step = EStep::automatic;
  // Truncation: pairs whose Gaussian is below `cutoff` times the nearest
  // one's are dropped (cutoff radius^2 = d_min^2 + 2 sigma^2 ln(1/cutoff)).
  double cutoff = 1e-6;
  LowRank low_rank = LowRank::automatic;
  int rank = 0;          // Nystrom landmarks k; 0: 80 (2 / beta)^2 in [40, 800]
  int threads = 2;       // worker threads, >= 1
  // Per-centroid mixture weights (a scan that covers part of Y): after each
  // E-step pi_m = (P1_m + kappa') / (Np + M kappa'), kappa' = kappa Np / M,
  // and the next E-step weighs y_m's Gaussian by M pi_m. A centroid without
  // data loses its weight instead of being dragged onto the data. BCPD's
  // alpha_m (Hirose, TPAMI 2021) with a Dirichlet pseudo-count; false: the
  // plain CPD of equal weights 1 / M, exactly as before.
  bool adaptive_weights = false;
  double kappa = 0.05;   // pseudo-count per centroid, as a share of Np / M, > 0
  // Called on the calling thread after every iteration.
  std::function<void(const CpdProgress&)> on_iteration;
  // Polled once per iteration; when set, the result so far is returned with
  // cancelled = true.
  const std::atomic<bool>* cancel = nullptr;
};

struct CpdResult {
  CpdTransform transform;  // moves Y (and any other points) onto X, metres
  Points moved;            // transform applied to Y
  int iterations = 0;
  double sigma2 = 0;       // final sigma^2, m^2
  double seconds = 0;      // wall time of cpd_register
  bool converged = false;  // tolerance or sigma^2 floor reached (not max_iterations)
  bool cancelled = false;
  std::string e_step_used;   // e.g. "truncated x31, binned x4"
  std::string m_step_used;   // "rigid", "affine", "exact", "nystrom k=80 (rank 80)"
};

// Registers the moving set Y onto the fixed set X. Throws
// std::invalid_argument, naming the problem, for an empty or non-finite set,
// a set with all its points at one place, or an option out of range.
// [modeler]
CpdResult cpd_register(const Points& fixed_X, const Points& moving_Y, const CpdOptions& options = {});

const char* to_string(EStep e) noexcept;   // [any]

}  // namespace vfix::reg
