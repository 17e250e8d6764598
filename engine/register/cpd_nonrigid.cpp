#include <Eigen/Cholesky>
#include <stdexcept>
#include <string>

#include "register/cpd_steps.hpp"
#include "register/gaussian_kernel.hpp"
#include "register/low_rank_kernel.hpp"
#include "register/parallel.hpp"

namespace vfix::reg {

struct NonrigidSolver::LowRank {
  LowRankKernel kernel;
  int requested = 0;
};

NonrigidSolver::NonrigidSolver(const Points& Y, double beta, double lambda, reg::LowRank mode,
                               int rank, int threads)
    : y_(Y), lambda_(lambda), threads_(threads), w_(Points::Zero(Y.rows(), 3)) {
  if (mode == reg::LowRank::exact) {
    g_ = gaussian_matrix(Y, Y, beta, threads);
  } else {
    low_rank_ = std::make_unique<LowRank>();
    low_rank_->requested = rank;
    low_rank_->kernel = nystrom_kernel(Y, beta, rank, threads);
    a_ = Eigen::MatrixXd::Zero(low_rank_->kernel.rank(), 3);
  }
}

NonrigidSolver::~NonrigidSolver() = default;

double NonrigidSolver::step(const Points& X, const Posterior& P, double sigma2, Points& T) {
  const double ls2 = lambda_ * sigma2;
  // F = PX - d(P1) Y: the right-hand side of (d(P1) G + lambda sigma^2 I) W = F.
  const Points f = P.px - P.p1.asDiagonal() * y_;
  Points gw;
  if (!low_rank_) {
    // Symmetric form: with S = d(P1)^(1/2), (S G S + lambda sigma^2 I) V = S^-1 F,
    // W = S V, is positive definite even where P1 vanishes (a model point
    // nothing in X explains), where F vanishes with it.
    const Eigen::VectorXd s = P.p1.cwiseSqrt();
    Eigen::MatrixXd a = s.asDiagonal() * g_ * s.asDiagonal();
    a.diagonal().array() += ls2;
    Points rhs(f.rows(), 3);
    for (Eigen::Index i = 0; i < f.rows(); ++i)
      rhs.row(i) = s[i] > 1e-150 ? Eigen::RowVector3d(f.row(i) / s[i]) : Eigen::RowVector3d::Zero();
    const Eigen::LLT<Eigen::MatrixXd> llt(a);
    if (llt.info() != Eigen::Success) throw std::runtime_error("cpd_register: the non-rigid M-step is singular");
    w_ = s.asDiagonal() * llt.solve(rhs);
    gw = g_ * w_;
    regulariser_ = 0.5 * lambda_ * (w_.transpose() * gw).trace();
  } else {
    // Woodbury on G ~ Phi Phi^T:
    //   W = (F - d(P1) Phi (lambda sigma^2 I + Phi^T d(P1) Phi)^-1 Phi^T F) / (lambda sigma^2).
    const Eigen::MatrixXd& phi = low_rank_->kernel.phi;
    const Eigen::Index m = phi.rows(), r = phi.cols();
    // Phi^T d(P1) Phi is the O(M r^2) part: split over the workers.
    const Eigen::Index chunk = (m + threads_ - 1) / threads_;
    std::vector<Eigen::MatrixXd> parts(static_cast<size_t>(parallel_workers(m, threads_, chunk)),
                                       Eigen::MatrixXd::Zero(r, r));
    parallel_for(m, threads_, chunk, [&](Eigen::Index begin, Eigen::Index end, int worker) {
      const auto rows = phi.middleRows(begin, end - begin);
      const Eigen::MatrixXd scaled = P.p1.segment(begin, end - begin).cwiseSqrt().asDiagonal() * rows;
      parts[static_cast<size_t>(worker)].selfadjointView<Eigen::Lower>().rankUpdate(scaled.transpose());
    });
    Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(r, r);
    for (const auto& p : parts) gram += p;
    gram = gram.selfadjointView<Eigen::Lower>();
    gram.diagonal().array() += ls2;
    const Eigen::LLT<Eigen::MatrixXd> llt(gram);
    if (llt.info() != Eigen::Success) throw std::runtime_error("cpd_register: the low-rank M-step is singular");
    const Eigen::MatrixXd z = llt.solve(phi.transpose() * f);
    w_ = (f - P.p1.asDiagonal() * (phi * z)) / ls2;
    a_ = phi.transpose() * w_;
    gw = phi * a_;
    regulariser_ = 0.5 * lambda_ * a_.squaredNorm();
  }
  T = y_ + gw;
  const double np = P.np();
  const double xx = (X.rowwise().squaredNorm().transpose() * P.pt1)(0);
  const double xt = (P.px.array() * T.array()).sum();
  const double tt = (T.rowwise().squaredNorm().transpose() * P.p1)(0);
  return (xx - 2.0 * xt + tt) / (3.0 * np);
}

const Points& NonrigidSolver::centres() const noexcept {
  return low_rank_ ? low_rank_->kernel.landmarks : y_;
}

Points NonrigidSolver::coefficients() const {
  if (!low_rank_) return w_;
  return low_rank_->kernel.to_coeff * a_;
}

std::string NonrigidSolver::describe() const {
  if (!low_rank_) return "exact";
  return "nystrom k=" + std::to_string(low_rank_->kernel.landmarks.rows()) +
         " (rank " + std::to_string(low_rank_->kernel.rank()) + ")";
}

}  // namespace vfix::reg
