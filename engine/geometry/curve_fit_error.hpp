// How well a curve fits its data: the distance from each data point to the
// curve (not the residual at the point's own parameter, which a fit that
// slides along the curve would overstate).
#pragma once

#include <span>

#include "geometry/curve.hpp"

namespace vfix::geometry {

struct FitError {
  double rms = 0;  // m
  double max = 0;  // m
};

// Each point's closest point on the curve, refined onto the exact fit when
// the curve has one. [any thread; not real-time: it is a loop over data]
FitError measure_fit_error(const Curve& curve, std::span<const Vec3> points) noexcept;

}  // namespace vfix::geometry
