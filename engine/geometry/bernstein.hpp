// A polynomial curve in the Bernstein basis over u in [0, 1],
//
//   c(u) = sum_j P_j B_j,n(u),   B_j,n(u) = C(n, j) u^j (1 - u)^(n - j),
//
// and its least-squares fit to points (the paper fits order 10 to the
// digitised ground-truth curve). The Bernstein basis is the well conditioned
// one on [0, 1]; the design matrix is solved by column-pivoted Householder
// QR, never by the normal equations, which square its condition number.
//
// Fitting is [main/modeler]; evaluation (de Casteljau, on the stack) is
// [thread-safe, real-time safe].
#pragma once

#include <memory>
#include <span>
#include <vector>

#include "geometry/curve.hpp"
#include "geometry/curve_parametric.hpp"
#include "geometry/curve_parametrisation.hpp"

namespace vfix::geometry {

class BernsteinCurve final : public ParametricCurve {
 public:
  // Beyond this the fit is ill-posed for any real data, and de Casteljau's
  // stack buffer is sized by it.
  static constexpr int kMaxDegree = 30;

  // Control points P_0..P_n; degree n = size - 1 in [1, kMaxDegree].
  explicit BernsteinCurve(std::vector<Vec3> control);

  int degree() const noexcept { return static_cast<int>(control_.size()) - 1; }
  const std::vector<Vec3>& control() const noexcept { return control_; }

  double u_begin() const noexcept override { return 0.0; }
  double u_end() const noexcept override { return 1.0; }
  Vec3 point(double u) const noexcept override;
  Vec3 derivative(double u) const noexcept override;
  Vec3 second_derivative(double u) const noexcept override;
  std::vector<double> breaks() const override { return {0.0, 1.0}; }

 private:
  std::vector<Vec3> control_;
};

// The basis values B_0,n(u)..B_n,n(u) by the triangular (de Casteljau)
// recurrence, which stays in [0, 1] and never forms a binomial coefficient.
void bernstein_basis(int degree, double u, double* out) noexcept;

struct BernsteinFit {
  std::shared_ptr<const BernsteinCurve> bernstein;
  Curve curve;                     // the polynomial, sampled for queries
  std::vector<double> parameters;  // u_i of each point
  double residual_rms = 0;         // m, RMS of |y_i - c(u_i)|
  double rms_error = 0;            // m, RMS distance of the points to the curve
  double max_error = 0;            // m
};

inline std::size_t bernstein_min_points(int degree) { return static_cast<std::size_t>(degree) + 1; }

// Least squares over the normalised chord-length parameter u_i = t_i / t_(n-1)
// (made robust as Parametrisation describes; each correction moves u_i to
// the parameter of the point's foot on the previous fit).
// Throws std::invalid_argument for a degree outside [1, kMaxDegree], fewer
// than degree + 1 points, or coinciding consecutive points.
BernsteinFit fit_bernstein(std::span<const Vec3> points, int degree,
                           const Parametrisation& parametrisation = Parametrisation::corrected(),
                           const CurveOptions& curve_options = {});
// The same with the parameters given (each in [0, 1]); a rank-deficient
// design (fewer than degree + 1 distinct parameters) is an error.
BernsteinFit fit_bernstein(std::span<const Vec3> points, std::span<const double> parameters, int degree,
                           const CurveOptions& curve_options = {});

}  // namespace vfix::geometry
