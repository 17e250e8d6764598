#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SVD>

#include "register/cpd_steps.hpp"

namespace vfix::reg {
namespace {

// The weighted centred moments both steps share.
struct Moments {
  double np = 0;
  Vec3 mu_x, mu_y;
  Mat3 a;          // Xc^T P^T Yc = PX^T Y - Np mu_x mu_y^T
  Mat3 yy;         // Yc^T d(P1) Yc
  double xx = 0;   // tr(Xc^T d(Pt1) Xc)
};

Moments moments(const Points& X, const Points& Y, const Posterior& P) {
  Moments m;
  m.np = P.np();
  m.mu_x = (X.transpose() * P.pt1) / m.np;
  m.mu_y = (Y.transpose() * P.p1) / m.np;
  m.a = P.px.transpose() * Y - m.np * m.mu_x * m.mu_y.transpose();
  m.yy = Y.transpose() * P.p1.asDiagonal() * Y - m.np * m.mu_y * m.mu_y.transpose();
  m.xx = (X.rowwise().squaredNorm().transpose() * P.pt1)(0) - m.np * m.mu_x.squaredNorm();
  return m;
}

}  // namespace

RigidStep rigid_m_step(const Points& X, const Points& Y, const Posterior& P, bool scale) {
  const Moments m = moments(X, Y, P);
  const Eigen::JacobiSVD<Mat3> svd(m.a, Eigen::ComputeFullU | Eigen::ComputeFullV);
  // The sign correction keeps R a rotation when the best orthogonal fit is a
  // reflection (a degenerate or planar set).
  Mat3 c = Mat3::Identity();
  c(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  RigidStep r;
  r.R = svd.matrixU() * c * svd.matrixV().transpose();
  const double tr_ar = (m.a.transpose() * r.R).trace();
  const double tr_yy = m.yy.trace();
  r.s = scale && tr_yy > 0 ? tr_ar / tr_yy : 1.0;
  r.t = m.mu_x - r.s * r.R * m.mu_y;
  r.sigma2 = (m.xx - 2.0 * r.s * tr_ar + r.s * r.s * tr_yy) / (3.0 * m.np);
  return r;
}

AffineStep affine_m_step(const Points& X, const Points& Y, const Posterior& P) {
  const Moments m = moments(X, Y, P);
  AffineStep r;
  // Pseudo-inverse: a planar moving set leaves B's out-of-plane column free.
  r.B = m.a * m.yy.completeOrthogonalDecomposition().pseudoInverse();
  r.t = m.mu_x - r.B * m.mu_y;
  r.sigma2 = (m.xx - (m.a * r.B.transpose()).trace()) / (3.0 * m.np);
  return r;
}

}  // namespace vfix::reg
