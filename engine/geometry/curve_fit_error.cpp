#include "geometry/curve_fit_error.hpp"

#include <algorithm>
#include <cmath>

namespace vfix::geometry {

FitError measure_fit_error(const Curve& curve, std::span<const Vec3> points) noexcept {
  FitError e;
  if (points.empty()) return e;
  CurveQueryState state;  // data points follow the curve: coherent is cheap
  double sum = 0;
  for (const Vec3& p : points) {
    const CurveClosest c = curve.refine_on_fit(p, curve.closest(p, state));
    const double d = c.valid() ? c.distance : std::numeric_limits<double>::infinity();
    sum += d * d;
    e.max = std::max(e.max, d);
  }
  e.rms = std::sqrt(sum / static_cast<double>(points.size()));
  return e;
}

}  // namespace vfix::geometry
