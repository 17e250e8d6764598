// Wendland's C^2 kernel on the unit support, psi(x) = (1 - x)^4 (4x + 1)
// for x < 1 and exactly 0 beyond (Wendland 1995): the compact radial basis
// of the surface field (register/surface_field.hpp) and of nicp
// (register/nicp.hpp), so that a local field is exactly zero past its
// support. [any]
#pragma once

namespace vfix::reg {

inline double wendland_c2(double x) noexcept {
  if (x >= 1) return 0;
  const double u = 1 - x, u2 = u * u;
  return u2 * u2 * (4 * x + 1);
}

}  // namespace vfix::reg
