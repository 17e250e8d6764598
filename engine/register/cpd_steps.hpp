// The M-steps of coherent point drift (TPAMI 2010, Figs. 2-4), in the
// normalised coordinates, from the E-step's reductions P1, Pt1, PX.
// Threads: [modeler].
#pragma once

#include <memory>
#include <string>

#include "register/cpd.hpp"
#include "register/gauss_sum.hpp"

namespace vfix::reg {

struct RigidStep {
  double s = 1;
  Mat3 R = Mat3::Identity();
  Vec3 t = Vec3::Zero();
  double sigma2 = 0;
};
// Fig. 2: x = s R y + t; s = 1 unless `scale`.
RigidStep rigid_m_step(const Points& X, const Points& Y, const Posterior& P, bool scale);

struct AffineStep {
  Mat3 B = Mat3::Identity();
  Vec3 t = Vec3::Zero();
  double sigma2 = 0;
};
// Fig. 3: x = B y + t.
AffineStep affine_m_step(const Points& X, const Points& Y, const Posterior& P);

// Fig. 4: T = Y + G W, with G exact or Nystrom (low_rank_kernel.hpp).
class NonrigidSolver {
 public:
  // mode must be exact or nystrom (automatic resolved by the caller).
  NonrigidSolver(const Points& Y, double beta, double lambda, LowRank mode, int rank, int threads);
  ~NonrigidSolver();
  NonrigidSolver(const NonrigidSolver&) = delete;
  NonrigidSolver& operator=(const NonrigidSolver&) = delete;

  // Solves for W at this sigma^2, sets T = Y + G W, returns the new sigma^2.
  double step(const Points& X, const Posterior& P, double sigma2, Points& T);
  // lambda / 2 tr(W^T G W) of the current W (0 before the first step).
  double regulariser() const noexcept { return regulariser_; }
  // The displacement as a kernel expansion: centres and their coefficients.
  const Points& centres() const noexcept;
  Points coefficients() const;
  std::string describe() const;

 private:
  struct LowRank;
  const Points& y_;
  double lambda_;
  int threads_;
  Eigen::MatrixXd g_;  // exact mode
  std::unique_ptr<LowRank> low_rank_;
  Points w_;
  Eigen::MatrixXd a_;  // nystrom: Phi^T W
  double regulariser_ = 0;
};

}  // namespace vfix::reg
