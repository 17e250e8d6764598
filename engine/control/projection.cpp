#include "control/projection.hpp"

#include <cmath>

namespace vfix::control {

MotionForceProjection make_projection(std::span<const Vec3> N_W) noexcept {
  MotionForceProjection out;
  for (const Vec3& column : N_W) {
    if (out.rank == 3 || !column.allFinite()) {
      ++out.dropped;
      continue;
    }
    // stableNorm: components near 1e300 are still a direction.
    const double norm = column.stableNorm();
    // Zero norm: no direction.
    if (!(norm > 0.0) || !std::isfinite(norm)) {
      ++out.dropped;
      continue;
    }
    // Work with the unit column so the tolerance is relative and huge or
    // tiny inputs do not under/overflow.
    Vec3 q = column / norm;
    // Modified Gram-Schmidt, two passes: one pass loses orthogonality for
    // nearly dependent columns; the second restores it to rounding.
    for (int pass = 0; pass < 2; ++pass) {
      for (int j = 0; j < out.rank; ++j) q -= out.basis_W[j] * out.basis_W[j].dot(q);
    }
    const double residual = q.norm();
    if (!(residual > kDependentTolerance)) {
      ++out.dropped;
      continue;
    }
    out.basis_W[out.rank++] = q / residual;
  }
  out.omega_W.setZero();
  for (int j = 0; j < out.rank; ++j) out.omega_W += out.basis_W[j] * out.basis_W[j].transpose();
  // Symmetric by construction up to rounding; make it exactly so, because
  // callers (and tests) rely on Omega^T = Omega to split a vector into two
  // orthogonal parts.
  out.omega_W = 0.5 * (out.omega_W + out.omega_W.transpose()).eval();
  return out;
}

MotionForceProjection make_projection(const Vec3& n_d_W) noexcept {
  return make_projection(std::span<const Vec3>(&n_d_W, 1));
}

}  // namespace vfix::control
