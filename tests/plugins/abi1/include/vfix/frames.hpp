// Eigen views of the ABI's plain arrays, so plugin code reads like the maths.
// Rotations in the ABI are row-major 3x3; these helpers are the only place
// that knows it. Thread: any (pure functions, no allocation).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>

namespace vfix {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using RowMajorMat3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

inline Eigen::Map<Vec3> as_vec3(double* a) noexcept { return Eigen::Map<Vec3>(a); }
inline Eigen::Map<const Vec3> as_vec3(const double* a) noexcept {
  return Eigen::Map<const Vec3>(a);
}
inline Eigen::Map<RowMajorMat3> as_mat3(double* a) noexcept { return Eigen::Map<RowMajorMat3>(a); }
inline Eigen::Map<const RowMajorMat3> as_mat3(const double* a) noexcept {
  return Eigen::Map<const RowMajorMat3>(a);
}

inline void store(const Vec3& v, double* out) noexcept { as_vec3(out) = v; }
inline void store(const Mat3& m, double* out) noexcept { as_mat3(out) = m; }
inline void store_identity(double* out) noexcept { as_mat3(out).setIdentity(); }

// A rotation whose third column (z axis) is `z` (unit), with x chosen
// deterministically orthogonal to it. Used for frames where x, y are free.
inline Mat3 frame_from_z(const Vec3& z) noexcept {
  const Vec3 helper = (std::abs(z.x()) < 0.9) ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 x = (helper - z * z.dot(helper)).normalized();
  Mat3 R;
  R.col(0) = x;
  R.col(1) = z.cross(x);
  R.col(2) = z;
  return R;
}

// A rotation with z = `z` (unit) and x the part of `x_hint` orthogonal to
// it, y = z x x: the compliance frame of a curve on a surface (x the
// tangent, z the normal). Falls back to frame_from_z when x_hint is
// (nearly) parallel to z.
inline Mat3 frame_from_zx(const Vec3& z, const Vec3& x_hint) noexcept {
  const Vec3 x = x_hint - z * z.dot(x_hint);
  const double n = x.norm();
  if (!(n > 1e-9)) return frame_from_z(z);
  Mat3 R;
  R.col(0) = x / n;
  R.col(1) = z.cross(R.col(0));
  R.col(2) = z;
  return R;
}

}  // namespace vfix
