// A fitted curve c(u) as an exact function of its own parameter: what the
// smoothing spline and the Bernstein polynomial are, and what a Curve
// samples into its query polyline (and refines against).
#pragma once

#include <span>
#include <vector>

#include "geometry/mesh.hpp"

namespace vfix::geometry {

class ParametricCurve {
 public:
  virtual ~ParametricCurve() = default;
  virtual double u_begin() const noexcept = 0;
  virtual double u_end() const noexcept = 0;
  // [thread-safe, real-time safe] u is clamped to [u_begin, u_end].
  virtual Vec3 point(double u) const noexcept = 0;
  virtual Vec3 derivative(double u) const noexcept = 0;         // dc/du
  virtual Vec3 second_derivative(double u) const noexcept = 0;  // d2c/du2
  // Where the curve is less than infinitely smooth (a spline's knots),
  // sorted, with both ends: sampling never straddles one, so quadrature and
  // the sag test see a single polynomial piece.
  virtual std::vector<double> breaks() const = 0;
};

// Arc length of c over [u0, u1] (u0 <= u1) by 5-point Gauss-Legendre: exact
// to rounding for the short, single-piece intervals a Curve is built from.
double arc_length(const ParametricCurve& c, double u0, double u1) noexcept;

// Cumulative chord lengths of points (m): t_0 = 0, t_i = t_(i-1) + |p_i - p_(i-1)|.
std::vector<double> chord_lengths(std::span<const Vec3> points);

}  // namespace vfix::geometry
