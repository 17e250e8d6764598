#include "sim/deformation.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <numbers>

namespace vfix::sim {

Deformation Deformation::phantom_default() noexcept {
  Deformation d;
  // About the phantom's centre at mid-height; the axis leans off z so that
  // the top tilts as well as turns (a phantom re-seated on the table).
  d.pivot_W = Vec3(0.030, 0.030, 0.006);
  d.axis_W = Vec3(0.3, -0.2, 1.0).normalized();
  d.angle = 2.0 * std::numbers::pi / 180.0;
  d.translation_W = Vec3(0.0015, -0.0010, 0.0005);
  // The top sags along x, most at the middle (x = 30 mm) and at the top
  // (z = 13.5 mm), nothing at the bottom.
  d.bend_depth = 0.0015;
  d.bend_centre_x = 0.030;
  d.bend_half_span = 0.030;
  d.bend_height = 0.0135;
  // A swelling up under the tumour's neighbour and a push along +y near the
  // opposite corner: broad (sigma 8-10 mm) so the Jacobian stays near I.
  d.bumps[0] = DeformationBump{Vec3(0.040, 0.040, 0.014), Vec3(0.0, 0.0, 0.0012), 0.008};
  d.bumps[1] = DeformationBump{Vec3(0.018, 0.016, 0.012), Vec3(0.0, 0.0008, 0.0), 0.010};
  d.bump_count = 2;
  return d;
}

Mat3 Deformation::rotation() const noexcept {
  const double n = axis_W.norm();
  if (angle == 0.0 || !(n > 0.0) || !std::isfinite(n) || !std::isfinite(angle)) {
    return Mat3::Identity();
  }
  return Eigen::AngleAxisd(angle, axis_W / n).toRotationMatrix();
}

Vec3 Deformation::field(const Vec3& p) const noexcept {
  Vec3 u = Vec3::Zero();
  if (bend_depth != 0.0) {
    const double xi = (p.x() - bend_centre_x) / bend_half_span;
    const double zeta = p.z() / bend_height;
    u.z() -= bend_depth * (1.0 - xi * xi) * zeta;
  }
  for (int k = 0; k < bump_count && k < kMaxBumps; ++k) {
    const DeformationBump& b = bumps[static_cast<std::size_t>(k)];
    const Vec3 r = p - b.centre_W;
    u += b.amplitude_W * std::exp(-r.squaredNorm() / (2.0 * b.sigma * b.sigma));
  }
  return u;
}

Mat3 Deformation::field_jacobian(const Vec3& p) const noexcept {
  Mat3 J = Mat3::Zero();
  if (bend_depth != 0.0) {
    const double xi = (p.x() - bend_centre_x) / bend_half_span;
    const double zeta = p.z() / bend_height;
    J(2, 0) += bend_depth * 2.0 * xi * zeta / bend_half_span;
    J(2, 2) -= bend_depth * (1.0 - xi * xi) / bend_height;
  }
  for (int k = 0; k < bump_count && k < kMaxBumps; ++k) {
    const DeformationBump& b = bumps[static_cast<std::size_t>(k)];
    const Vec3 r = p - b.centre_W;
    const double s2 = b.sigma * b.sigma;
    const double g = std::exp(-r.squaredNorm() / (2.0 * s2));
    // d/dx [a g] = a (dg/dx)^T, dg/dx = -g r / sigma^2.
    J += b.amplitude_W * (-g / s2) * r.transpose();
  }
  return J;
}

Vec3 Deformation::apply(const Vec3& p) const noexcept {
  const Vec3 q = p + field(p);
  const Mat3 R = rotation();
  return q + (R - Mat3::Identity()) * (q - pivot_W) + translation_W;
}

Mat3 Deformation::jacobian(const Vec3& p) const noexcept {
  // D = R (x + u - pivot) + pivot + t, so J = R (I + du/dx).
  return rotation() * (Mat3::Identity() + field_jacobian(p));
}

}  // namespace vfix::sim
