#include "geometry/bernstein.hpp"

#include <Eigen/QR>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "geometry/curve_fit_error.hpp"

namespace vfix::geometry {
namespace {

// de Casteljau on the first `count` points of q, in place. Plain doubles,
// not Eigen expressions: this is the inner loop of every query refinement,
// and unoptimised (sanitizer) builds run Eigen's templates ~50x slower.
using Row = double[3];
Vec3 casteljau(Row* q, int count, double u) noexcept {
  const double v = 1.0 - u;
  for (int r = count - 1; r > 0; --r) {
    for (int j = 0; j < r; ++j) {
      for (int c = 0; c < 3; ++c) q[j][c] = v * q[j][c] + u * q[j + 1][c];
    }
  }
  return {q[0][0], q[0][1], q[0][2]};
}

double clamp_u(double u) noexcept { return std::isnan(u) ? 0.0 : std::clamp(u, 0.0, 1.0); }

}  // namespace

BernsteinCurve::BernsteinCurve(std::vector<Vec3> control) : control_(std::move(control)) {
  if (control_.size() < 2 || control_.size() > static_cast<std::size_t>(kMaxDegree) + 1) {
    throw std::invalid_argument("BernsteinCurve: degree must be in [1, " + std::to_string(kMaxDegree) + "], found " +
                                std::to_string(static_cast<long>(control_.size()) - 1));
  }
}

Vec3 BernsteinCurve::point(double u) const noexcept {
  Row q[kMaxDegree + 1];
  const int n = degree();
  for (int j = 0; j <= n; ++j) {
    for (int c = 0; c < 3; ++c) q[j][c] = control_[static_cast<std::size_t>(j)][c];
  }
  return casteljau(q, n + 1, clamp_u(u));
}

// The hodograph: c' = n sum_j (P_(j+1) - P_j) B_j,n-1.
Vec3 BernsteinCurve::derivative(double u) const noexcept {
  Row q[kMaxDegree + 1];
  const int n = degree();
  for (int j = 0; j < n; ++j) {
    const auto k = static_cast<std::size_t>(j);
    for (int c = 0; c < 3; ++c) q[j][c] = n * (control_[k + 1][c] - control_[k][c]);
  }
  return casteljau(q, n, clamp_u(u));
}

Vec3 BernsteinCurve::second_derivative(double u) const noexcept {
  const int n = degree();
  if (n < 2) return Vec3::Zero();
  Row q[kMaxDegree + 1];
  for (int j = 0; j + 1 < n; ++j) {
    const auto k = static_cast<std::size_t>(j);
    for (int c = 0; c < 3; ++c) q[j][c] = (n * (n - 1)) * (control_[k + 2][c] - 2 * control_[k + 1][c] + control_[k][c]);
  }
  return casteljau(q, n - 1, clamp_u(u));
}

void bernstein_basis(int degree, double u, double* out) noexcept {
  const double v = 1.0 - u;
  out[0] = 1.0;
  for (int k = 1; k <= degree; ++k) {
    out[k] = u * out[k - 1];
    for (int j = k - 1; j > 0; --j) out[j] = v * out[j] + u * out[j - 1];
    out[0] *= v;
  }
}

BernsteinFit fit_bernstein(std::span<const Vec3> points, int degree, const Parametrisation& parametrisation,
                           const CurveOptions& curve_options) {
  if (points.size() < 2) {
    throw std::invalid_argument("fit_bernstein: needs at least 2 points, found " + std::to_string(points.size()));
  }
  for (std::size_t i = 1; i < points.size(); ++i) {
    if (points[i] == points[i - 1]) {
      throw std::invalid_argument("fit_bernstein: points " + std::to_string(i - 1) + " and " + std::to_string(i) +
                                  " coincide (drop consecutive duplicates first)");
    }
  }
  std::vector<double> u = smoothed_chord_lengths(points, parametrisation_window(points.size(), parametrisation));
  const double L = u.back();
  for (double& x : u) x = std::clamp(x / L, 0.0, 1.0);
  u.back() = 1.0;
  BernsteinFit fit = fit_bernstein(points, u, degree, curve_options);
  for (int pass = 0; pass < parametrisation.corrections; ++pass) {
    u = foot_point_parameters(fit.curve, points, FootParameter::fit_parameter);
    BernsteinFit next = fit_bernstein(points, u, degree, curve_options);
    // Rounding aside the error cannot grow; stop if it does not fall.
    if (!(next.residual_rms < fit.residual_rms)) break;
    fit = std::move(next);
  }
  return fit;
}

BernsteinFit fit_bernstein(std::span<const Vec3> points, std::span<const double> parameters, int degree,
                           const CurveOptions& curve_options) {
  if (degree < 1 || degree > BernsteinCurve::kMaxDegree) {
    throw std::invalid_argument("fit_bernstein: degree must be in [1, " + std::to_string(BernsteinCurve::kMaxDegree) +
                                "], found " + std::to_string(degree));
  }
  if (points.size() < bernstein_min_points(degree)) {
    throw std::invalid_argument("fit_bernstein: degree " + std::to_string(degree) + " needs at least " +
                                std::to_string(bernstein_min_points(degree)) + " points, found " +
                                std::to_string(points.size()));
  }
  if (parameters.size() != points.size()) {
    throw std::invalid_argument("fit_bernstein: one parameter per point");
  }
  const auto m = static_cast<Eigen::Index>(points.size());
  const int cols = degree + 1;
  Eigen::MatrixXd A(m, cols);
  Eigen::MatrixXd Y(m, 3);
  double basis[BernsteinCurve::kMaxDegree + 1];
  for (Eigen::Index i = 0; i < m; ++i) {
    const double ui = parameters[static_cast<std::size_t>(i)];
    const Vec3& p = points[static_cast<std::size_t>(i)];
    if (!(ui >= 0 && ui <= 1)) throw std::invalid_argument("fit_bernstein: parameters must be in [0, 1]");
    if (!p.allFinite()) throw std::invalid_argument("fit_bernstein: point " + std::to_string(i) + " is not finite");
    bernstein_basis(degree, ui, basis);
    for (int j = 0; j < cols; ++j) A(i, j) = basis[j];
    Y.row(i) = p.transpose();
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
  // Bernstein columns are all of order 1, so the default relative threshold
  // tells a genuinely missing direction from a small one.
  if (qr.rank() < cols) {
    throw std::invalid_argument("fit_bernstein: the design is rank deficient (rank " + std::to_string(qr.rank()) +
                                " < " + std::to_string(cols) + "): too few distinct parameters for degree " +
                                std::to_string(degree));
  }
  const Eigen::MatrixXd X = qr.solve(Y);

  std::vector<Vec3> control(static_cast<std::size_t>(cols));
  for (int j = 0; j < cols; ++j) control[static_cast<std::size_t>(j)] = X.row(j).transpose();

  BernsteinFit fit;
  fit.bernstein = std::make_shared<const BernsteinCurve>(std::move(control));
  fit.parameters.assign(parameters.begin(), parameters.end());
  double rss = 0;
  for (std::size_t i = 0; i < points.size(); ++i) rss += (points[i] - fit.bernstein->point(parameters[i])).squaredNorm();
  fit.residual_rms = std::sqrt(rss / static_cast<double>(points.size()));
  fit.curve = Curve::from_fit(fit.bernstein, curve_options);
  const FitError e = measure_fit_error(fit.curve, points);
  fit.rms_error = e.rms;
  fit.max_error = e.max;
  return fit;
}

}  // namespace vfix::geometry
