// Surface-constrained non-rigid refinement: a rigid motion and a smooth
// displacement along the model's normals, fitted point-to-plane to the
// exploration's contact points by Gauss-Newton (a non-rigid ICP).
//
//   T(y) = R (y + d(y)) + t,   d(y) = sum_k phi(|y - c_k|) a_k n_k,
//   phi(r) = psi(r / rho),  psi(x) = (1 - x)^4 (4 x + 1) for x < 1, else 0,
//
// with centres c_k on the model (its vertices near the exploration,
// thinned to `centre_spacing`), n_k the model's outward normal there and a_k
// scalars (m): the tissue may swell, sag or be pressed in, and a smooth
// blend of normal displacements describes that.
//
// Why not non-rigid CPD alone (docs/registration.md measures it): an
// exploration covers a patch of a smooth organ, and CPD's Gaussian mixture
// is pulled by every sample. Its centroids at the patch's border see data
// on one side only and move inward, and on a smooth surface nothing
// resists a tangential slide: on the simulated phantom the model contracts
// by 14% toward the explored patch and its vertices end up 2.7 mm from
// where the tissue really is, while lying on the explored surface to
// 0.2 mm. The refinement looks from the other side: each contact point is
// matched to the model (which extends beyond the patch, so the border has
// data), the residual is measured along the model's normal (so sampling
// density and tangential sliding cost nothing and gain nothing), and the
// non-rigid part moves only along normals. What is tangential is left to
// the rigid part, which the surface's shape pins down.
//
// The kernel is Wendland's C^2 function (positive definite, compact). Its
// support rho = sqrt(20) s = 4.47 s gives it the peak curvature of a
// Gaussian of width s (the `kernel_width`: psi''(0) = -20 / rho^2). A field
// is exactly 0 at rho from its last centre, and each contact touches only
// the centres within rho. At organ scale (a patch of 0.05 m^2) the centres
// are capped (`max_centres`): their spacing, and the kernel width with it,
// grow with the patch. The normal equations are sparse by the kernel's
// support and are solved by a sparse LDL^T.
//
// Thread: [modeler]. Allocates. Units m, frame W.
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

#include "register/cpd_transform.hpp"
#include "register/wendland.hpp"

namespace vfix::reg {

struct SurfaceFieldOptions {
  double centre_spacing = 0.004;  // m, between field centres
  double kernel_width = 0.005;    // m, s: phi curves at its peak as exp(-r^2 / 2 s^2)
  // Prior on the field's amplitude and the data's precision: the penalty
  // is sum_i r_i^2 / sigma_data^2 + sum_k a_k^2 / amplitude^2.
  double sigma_data = 1e-4;       // m
  double amplitude = 1e-3;        // m
  double max_pair_distance = 3e-3;  // m, a contact farther from the model is not used
  int iterations = 40;            // per phase
  bool rigid_first = true;        // a rigid point-to-plane phase before the field is fitted
  double tolerance = 1e-6;        // m, stop when no point moves more
  // At most this many centres: above it the spacing (and the kernel width,
  // in proportion) grow until the patch holds no more. 0: no cap (the
  // normal equations are accumulated in a dense scatter buffer of
  // (6 + K)^2 doubles before the sparse factorisation: 2.9 MB at 600).
  int max_centres = 600;
  bool fit_rigid = true;          // false: R, t stay at the start, only the field is fitted
  bool fit_field = true;          // false: the rigid phase alone (no centres, the field is 0)
  // The `surface` method (register/surface_registration.cpp, which says
  // why): the a-priori pose is kept, the rigid start undone, unless the
  // start's fit costs less than 1 / prior_preference of the a-priori's;
  // 0: the start's pose always. And whether that method refines the rigid
  // part (the rigid phase, composed into the global part, applied to the
  // whole organ) after an iterated crop.
  double prior_preference = 5;
  bool surface_refine_rigid = false;
  // The tests' reference: dense normal equations, factorised by a dense
  // LDL^T (O(K^3)); the sparse solve gives the same steps to rounding.
  bool dense_reference = false;
};

// rho / s: Wendland's support per Gaussian width of the same peak curvature.
inline constexpr double kWendlandSupportPerWidth = 4.47213595499958;  // sqrt(20)

class SurfaceField {
 public:
  SurfaceField() = default;  // the identity
  SurfaceField(const Mat3& R, const Vec3& t, Points centres, Points normals,
               Eigen::VectorXd amplitudes, double kernel_width);
  Vec3 apply(const Vec3& y) const;          // [any]
  Points apply(const Points& y) const;      // [any]
  // The displacement d(y) before the rigid motion.
  Vec3 displacement(const Vec3& y) const;
  const Mat3& rotation() const noexcept { return R_; }
  const Vec3& translation() const noexcept { return t_; }
  Eigen::Index centres() const noexcept { return c_.rows(); }

 private:
  Mat3 R_ = Mat3::Identity();
  Vec3 t_ = Vec3::Zero();
  Points c_, n_;
  Eigen::VectorXd a_;
  double inv_rho_ = 0;   // 1 / the kernel's support
  double rho2_ = 0;      // the support, squared
  Vec3 lo_ = Vec3::Zero(), hi_ = Vec3::Zero();  // the centres' box grown by rho: d = 0 outside
};

struct SurfaceFieldResult {
  SurfaceField field;
  int iterations = 0;
  std::size_t pairs = 0;       // contact points used at the end
  double rms = 0;              // m, point-to-plane residual at the end
  double max_amplitude = 0;    // m, largest |a_k|
  double centre_spacing = 0;   // m, as used (grown by the cap)
  double kernel_width = 0;     // m, s as used
  double cost_start = 0, cost = 0;  // the fit's cost at the start and at the end
};

// model: points of the model (its vertices near the exploration) with
// their outward unit normals; contacts: the exploration's contact points;
// R0, t0: the start (CPD rigid, or the rigid start). Throws
// std::invalid_argument for empty or mismatched input.
SurfaceFieldResult fit_surface_field(const Points& model, const Points& model_normals,
                                     const Points& contacts, const Mat3& R0, const Vec3& t0,
                                     const SurfaceFieldOptions& options = {});

}  // namespace vfix::reg
