// The motion/force projection of the paper's Fig. 3 and eq. (1):
//   Omega = N (N^T N)^-1 N^T,   Omega_bar = I - Omega,   N in R^{m x r},
// for the task space m = 3 and r <= 3 force-controlled directions (the paper
// uses r = 1, N = n_d). Omega projects onto the force-controlled subspace,
// Omega_bar onto the motion-controlled one, so a hybrid command
// v = Omega_bar v_m + Omega v_f never lets the position loop fight the force
// loop along the same direction.
//
// Rank-deficient N. (N^T N)^-1 does not exist when columns are dependent (or
// zero), and inverting a nearly singular N^T N amplifies noise into NaN or
// huge entries. We never form the inverse: the columns are orthonormalised
// (modified Gram-Schmidt, twice for accuracy) and a column whose component
// orthogonal to the ones already kept is below kDependentTolerance of its
// own norm is dropped as dependent. Omega = Q Q^T for the kept orthonormal
// columns Q. For full-rank N this is exactly N (N^T N)^-1 N^T (the
// orthogonal projector onto range(N) is unique); for rank-deficient N it is
// the projector onto range(N), i.e. N N^+ with the pseudo-inverse, which is
// what the force controller means: force along every direction N spans.
// A zero or non-finite column is dropped too (ABI: n_d is "unit or 0", and 0
// means no force control). Omega is therefore always finite, symmetric and
// idempotent.
//
// Thread: any. noexcept, allocation-free, O(r) fixed work: usable every tick
// on the [haptic-thread].
#pragma once

#include <vfix/frames.hpp>

#include <array>
#include <span>

namespace vfix::control {

// A column counts as dependent when less than this fraction of its norm is
// orthogonal to the columns kept before it (about 0.06 degrees for r = 2).
inline constexpr double kDependentTolerance = 1e-6;

struct MotionForceProjection {
  Mat3 omega_W = Mat3::Zero();  // Omega: onto the force-controlled subspace, W axes
  std::array<Vec3, 3> basis_W{Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};  // orthonormal, `rank` used
  int rank = 0;                 // columns kept (r after dropping dependent ones)
  int dropped = 0;              // columns given but dropped (zero, dependent, non-finite)

  // Omega_bar = I - Omega: onto the motion-controlled subspace.
  Mat3 omega_bar_W() const noexcept { return Mat3::Identity() - omega_W; }
};

// Omega for N = [columns...], at most 3 used (more are counted as dropped:
// in R^3 a fourth column is always dependent).
MotionForceProjection make_projection(std::span<const Vec3> N_W) noexcept;

// Omega for N = n_d (r = 1, the paper's case). n_d need not be unit; zero or
// non-finite gives rank 0 (pure motion control).
MotionForceProjection make_projection(const Vec3& n_d_W) noexcept;

}  // namespace vfix::control
