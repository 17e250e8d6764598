#include "register/cpd_transform.hpp"

#include <cmath>
#include <stdexcept>

#include "register/gaussian_kernel.hpp"

namespace vfix::reg {

CpdTransform CpdTransform::rigid(double s, const Mat3& R, const Vec3& t) {
  CpdTransform x;
  x.kind_ = Kind::rigid;
  x.scale_ = s;
  x.linear_ = s * R;
  x.translation_ = t;
  return x;
}

CpdTransform CpdTransform::affine(const Mat3& B, const Vec3& t) {
  CpdTransform x;
  x.kind_ = Kind::affine;
  x.linear_ = B;
  x.translation_ = t;
  return x;
}

CpdTransform CpdTransform::nonrigid(Points centres, Points coefficients, double beta,
                                    const Vec3& y_mean, double y_scale, const Vec3& x_mean,
                                    double x_scale) {
  if (centres.rows() != coefficients.rows())
    throw std::invalid_argument("CpdTransform::nonrigid: centres and coefficients differ in count");
  if (!(beta > 0) || !(y_scale > 0) || !(x_scale > 0))
    throw std::invalid_argument("CpdTransform::nonrigid: beta and the scales must be positive");
  CpdTransform x;
  x.kind_ = Kind::nonrigid;
  x.centres_ = std::move(centres);
  x.coefficients_ = std::move(coefficients);
  x.beta_ = beta;
  x.y_mean_ = y_mean;
  x.y_scale_ = y_scale;
  x.x_mean_ = x_mean;
  x.x_scale_ = x_scale;
  return x;
}

Mat3 CpdTransform::rotation() const {
  return kind_ == Kind::rigid ? Mat3(linear_ / scale_) : Mat3::Identity();
}

Points CpdTransform::apply(const Points& points, int threads) const {
  switch (kind_) {
    case Kind::identity:
      return points;
    case Kind::rigid:
    case Kind::affine:
      return (points * linear_.transpose()).rowwise() + translation_.transpose();
    case Kind::nonrigid:
      break;
  }
  const Points u = (points.rowwise() - y_mean_.transpose()) / y_scale_;
  Points moved = u;
  if (centres_.rows() > 0) moved += gaussian_expansion(u, centres_, coefficients_, beta_, threads);
  return (moved * x_scale_).rowwise() + x_mean_.transpose();
}

Vec3 CpdTransform::apply(const Vec3& point) const {
  const Points one = point.transpose();
  return apply(one, 1).row(0).transpose();
}

}  // namespace vfix::reg
