#include "geometry/curve_parametric.hpp"

namespace vfix::geometry {

double arc_length(const ParametricCurve& c, double u0, double u1) noexcept {
  static constexpr double kNode[5] = {0.0, -0.5384693101056831, 0.5384693101056831,
                                      -0.9061798459386640, 0.9061798459386640};
  static constexpr double kWeight[5] = {0.5688888888888889, 0.4786286704993665,
                                        0.4786286704993665, 0.2369268850561891,
                                        0.2369268850561891};
  const double half = 0.5 * (u1 - u0);
  const double mid = 0.5 * (u1 + u0);
  double sum = 0;
  for (int i = 0; i < 5; ++i) sum += kWeight[i] * c.derivative(mid + half * kNode[i]).norm();
  return sum * half;
}

std::vector<double> chord_lengths(std::span<const Vec3> points) {
  std::vector<double> t(points.size(), 0.0);
  for (std::size_t i = 1; i < points.size(); ++i) t[i] = t[i - 1] + (points[i] - points[i - 1]).norm();
  return t;
}

}  // namespace vfix::geometry
