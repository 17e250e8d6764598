// A known smooth deformation of space: what turns the a-priori phantom
// into the "real" anatomy the simulated slave touches, so that the ground
// truth of registration is known exactly (the paper's deformed silicone
// phantom, section 3, moved and deformed by a few millimetres).
//
//   x' = D(x) = x + u(x) + (R - I)(x + u(x) - pivot) + t
//
// i.e. first a smooth non-rigid field u, then a small rigid motion: the
// rotation R (angle about axis, through pivot) and the translation t. Written
// this way (and not R (x + u - pivot) + pivot + t) so that the identity
// preset returns x bit for bit: with R = I exactly the rigid part adds 0.
//
// The non-rigid field u is the sum of
//  - a bending of the top: the top sags by up to `bend_depth` along z in the
//    middle of its span along x and not at the ends, in proportion to the
//    height above the base (a plate pressed in the middle),
//      u_z += -bend_depth (1 - xi^2) zeta,
//      xi = (x - bend_centre_x) / bend_half_span,  zeta = z / bend_height;
//  - Gaussian bumps, u += a_k exp(-|x - c_k|^2 / (2 sigma_k^2)) (a swelling,
//    a push from below).
// Every term is a polynomial or a Gaussian, so D is C-infinity; the Jacobian
// is given in closed form. D is invertible where det J > 0 (tested on the
// phantom's bounding box for the default preset).
//
// Units: SI (m, rad). Thread: any; everything is noexcept and
// allocation-free (fixed-size storage).
#pragma once

#include <vfix/frames.hpp>

#include <array>

namespace vfix::sim {

struct DeformationBump {
  Vec3 centre_W = Vec3::Zero();     // m
  Vec3 amplitude_W = Vec3::Zero();  // m, displacement at the centre
  double sigma = 1.0;               // m, > 0
};

struct Deformation {
  static constexpr int kMaxBumps = 2;

  // Rigid part.
  Vec3 pivot_W = Vec3::Zero();        // m, a point the rotation keeps
  Vec3 axis_W = Vec3::UnitZ();        // rotation axis (normalised on use; zero: no rotation)
  double angle = 0.0;                 // rad
  Vec3 translation_W = Vec3::Zero();  // m

  // Bending of the top (bend_depth 0: none).
  double bend_depth = 0.0;      // m, sag at the middle of the span at z = bend_height
  double bend_centre_x = 0.0;   // m
  double bend_half_span = 1.0;  // m, > 0
  double bend_height = 1.0;     // m, > 0

  std::array<DeformationBump, kMaxBumps> bumps{};
  int bump_count = 0;

  // The identity: apply(p) == p exactly.
  static Deformation identity() noexcept { return Deformation{}; }
  // Sized to the shipped phantom (60 x 60 mm, top near z = 13.5 mm): 2 degrees
  // about a tilted axis through its centre, 1.8 mm of translation, the top
  // bent down 1.5 mm in the middle, one swelling of 1.2 mm and one sideways
  // push of 0.8 mm. Every vertex of the phantom moves by 0.7 to 3.2 mm.
  static Deformation phantom_default() noexcept;

  // x' = D(x).
  Vec3 apply(const Vec3& p_W) const noexcept;
  // dD/dx at p_W (3 x 3, exact).
  Mat3 jacobian(const Vec3& p_W) const noexcept;
  // The non-rigid displacement u(p) and its Jacobian (du/dx).
  Vec3 field(const Vec3& p_W) const noexcept;
  Mat3 field_jacobian(const Vec3& p_W) const noexcept;
  // R; the identity for a zero angle or axis.
  Mat3 rotation() const noexcept;
};

}  // namespace vfix::sim
