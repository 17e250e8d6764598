#include "geometry/curve_parametrisation.hpp"

#include <algorithm>
#include <numeric>

namespace vfix::geometry {

std::size_t parametrisation_window(std::size_t points, const Parametrisation& p) noexcept {
  std::size_t w = p.window == 0 ? points / 25 : p.window;
  w = std::max<std::size_t>(w, 1);
  return w % 2 == 1 ? w : w + 1;
}

std::vector<double> smoothed_chord_lengths(std::span<const Vec3> points, std::size_t window) {
  const std::size_t n = points.size();
  const std::size_t half = window / 2;
  std::vector<Vec3> avg(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t h = std::min({half, i, n - 1 - i});
    Vec3 sum = Vec3::Zero();
    for (std::size_t j = i - h; j <= i + h; ++j) sum += points[j];
    avg[i] = sum / static_cast<double>(2 * h + 1);
  }
  return chord_lengths(avg);
}

std::vector<double> foot_point_parameters(const Curve& fit, std::span<const Vec3> points, FootParameter which) {
  std::vector<double> t;
  t.reserve(points.size());
  CurveQueryState state;
  for (const Vec3& p : points) {
    const CurveClosest c = fit.refine_on_fit(p, fit.closest(p, state));
    t.push_back(which == FootParameter::arc_length ? c.s : c.u);
  }
  return t;
}

void sort_parameters(std::vector<double>& t, std::vector<std::size_t>& order) {
  const std::size_t n = t.size();
  order.resize(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  // Stable: equal parameters keep the data's order.
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return t[a] < t[b]; });
  std::vector<double> sorted(n);
  for (std::size_t i = 0; i < n; ++i) sorted[i] = t[order[i]];
  const double span = n > 1 ? sorted.back() - sorted.front() : 0.0;
  const double gap = (span > 0 ? span : 1.0) / static_cast<double>(std::max<std::size_t>(n, 2) - 1) * 1e-2;
  for (std::size_t i = 1; i < n; ++i) sorted[i] = std::max(sorted[i], sorted[i - 1] + gap);
  t = std::move(sorted);
}

}  // namespace vfix::geometry
