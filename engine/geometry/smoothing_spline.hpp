// The cubic smoothing spline (Reinsch 1967) of a point sequence, one spline
// per coordinate with one shared smoothing parameter, over a chord-length
// parameter t (m; see curve_parametrisation.hpp). It minimises
//
//   sum_i |y_i - g(t_i)|^2 + lambda * integral |g''(t)|^2 dt,
//
// whose minimiser is a natural cubic spline with knots at the t_i. This is
// the one-dimensional thin-plate spline, the paper's "thin spline".
// lambda is in m^3. docs/curves.md gives the equations and how to choose it.
//
// Fitting is [main/modeler] (allocates, throws std::invalid_argument);
// evaluating the spline is [thread-safe, real-time safe].
#pragma once

#include <memory>
#include <span>
#include <vector>

#include "geometry/curve.hpp"
#include "geometry/curve_parametric.hpp"
#include "geometry/curve_parametrisation.hpp"

namespace vfix::geometry {

class SmoothingSpline final : public ParametricCurve {
 public:
  // Knots t (strictly increasing, m), values g(t_i) and second derivatives
  // g''(t_i) (zero at both ends: natural).
  SmoothingSpline(std::vector<double> knots, std::vector<Vec3> values, std::vector<Vec3> second);

  double u_begin() const noexcept override { return knots_.front(); }
  double u_end() const noexcept override { return knots_.back(); }
  Vec3 point(double t) const noexcept override;
  Vec3 derivative(double t) const noexcept override;
  Vec3 second_derivative(double t) const noexcept override;
  std::vector<double> breaks() const override { return knots_; }

  const std::vector<double>& knots() const noexcept { return knots_; }
  const std::vector<Vec3>& values() const noexcept { return values_; }

 private:
  std::size_t interval(double& t) const noexcept;  // clamps t
  std::vector<double> knots_;
  std::vector<Vec3> values_, second_;
};

struct SmoothingRule {
  enum class Kind {
    lambda,      // value = lambda (m^3), as given
    target_rms,  // value = the RMS residual wanted (m): Reinsch's own rule, for a known noise level
    gcv,         // generalised cross-validation (Craven & Wahba): no noise level needed
  };
  Kind kind = Kind::gcv;
  double value = 0;

  static SmoothingRule fixed(double lambda_m3) { return {Kind::lambda, lambda_m3}; }
  static SmoothingRule target(double rms_m) { return {Kind::target_rms, rms_m}; }
  static SmoothingRule cross_validation() { return {Kind::gcv, 0}; }
};

inline constexpr std::size_t kSmoothingSplineMinPoints = 3;

struct SmoothingSplineFit {
  std::shared_ptr<const SmoothingSpline> spline;
  Curve curve;              // the spline, sampled for queries
  double lambda = 0;        // m^3, the one used
  double residual_rms = 0;  // m, RMS of |y_i - g(t_i)|
  double effective_dof = 0; // trace of the hat matrix, per coordinate: n when interpolating, 2 for a line
  double gcv = 0;           // m^2, (RSS/n) / (1 - dof/n)^2 at lambda
  double rms_error = 0;     // m, RMS distance of the points to the curve
  double max_error = 0;     // m
};

// Points in their order along the curve (consecutive duplicates already
// dropped: they are an error here). The parameter is the chord length of
// their moving average (Parametrisation); corrections, if asked for, use
// the feet's arc length and apply the rule afresh at each pass.
// O(n) per lambda tried; GCV and the target rule search lambda.
SmoothingSplineFit fit_smoothing_spline(std::span<const Vec3> points,
                                        const SmoothingRule& rule = SmoothingRule::cross_validation(),
                                        const Parametrisation& parametrisation = {},
                                        const CurveOptions& curve_options = {});

}  // namespace vfix::geometry
