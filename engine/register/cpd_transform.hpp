// What coherent point drift found, as a value that moves any point set: the
// model's 100k vertices, a fixture curve, not only the registered points.
//   rigid:     x = s R y + t
//   affine:    x = B y + t
//   non-rigid: x = x_scale (u + sum_j exp(-|u - c_j|^2 / (2 beta^2)) a_j) + x_mean,
//              u = (y - y_mean) / y_scale
// with kernel centres c_j (the moving set, or Nystrom landmarks of it) and
// coefficients a_j in the normalised coordinates of the registration.
// Threads: [any]; const members may be called concurrently.
#pragma once

#include <Eigen/Core>

namespace vfix::reg {

using Points = Eigen::Matrix<double, Eigen::Dynamic, 3>;  // one point per row, m
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

class CpdTransform {
 public:
  enum class Kind { identity, rigid, affine, nonrigid };

  CpdTransform() = default;  // the identity
  static CpdTransform rigid(double s, const Mat3& R, const Vec3& t);
  static CpdTransform affine(const Mat3& B, const Vec3& t);
  // Throws std::invalid_argument for mismatched centres and coefficients or
  // a non-positive beta or scale.
  static CpdTransform nonrigid(Points centres, Points coefficients, double beta,
                               const Vec3& y_mean, double y_scale, const Vec3& x_mean,
                               double x_scale);

  // Allocates; splits large sets over `threads` threads. [any]
  Points apply(const Points& points, int threads = 2) const;
  Vec3 apply(const Vec3& point) const;  // [any]

  Kind kind() const noexcept { return kind_; }
  // Linear part and translation (rigid, affine; the identity otherwise).
  const Mat3& linear() const noexcept { return linear_; }
  const Vec3& translation() const noexcept { return translation_; }
  double scale() const noexcept { return scale_; }  // rigid: s
  Mat3 rotation() const;                             // rigid: R = linear / s
  Eigen::Index centre_count() const noexcept { return centres_.rows(); }

 private:
  Kind kind_ = Kind::identity;
  Mat3 linear_ = Mat3::Identity();
  Vec3 translation_ = Vec3::Zero();
  double scale_ = 1.0;
  // Non-rigid.
  Points centres_, coefficients_;
  double beta_ = 1.0;
  Vec3 y_mean_ = Vec3::Zero(), x_mean_ = Vec3::Zero();
  double y_scale_ = 1.0, x_scale_ = 1.0;
};

}  // namespace vfix::reg
