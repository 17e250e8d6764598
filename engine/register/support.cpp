#include "register/support.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "register/kd_tree.hpp"

namespace vfix::reg {

SupportRadii support_radii(const SupportOptions& o, double spacing) noexcept {
  SupportRadii r;
  r.crop = o.crop > 0 ? o.crop : std::max(0.004, 1.5 * spacing);
  r.inner = o.blend_inner > 0 ? o.blend_inner : std::max(0.010, 2.0 * spacing);
  r.outer = o.blend_outer > 0 ? o.blend_outer : r.inner + 0.030;
  if (r.outer <= r.inner) r.outer = r.inner + 1e-6;
  return r;
}

double median_spacing(const Points& points) {
  const Eigen::Index n = points.rows();
  if (n < 2) return 0;
  const KdTree tree(points);
  const Eigen::Index stride = std::max<Eigen::Index>(1, n / 4000);
  std::vector<double> d;
  d.reserve(static_cast<std::size_t>(n / stride + 1));
  std::vector<Neighbour> near;
  for (Eigen::Index i = 0; i < n; i += stride) {
    const Vec3 q = points.row(i).transpose();
    // The nearest other point: grow the ball until it holds two.
    double r2 = 1e-8;
    for (int k = 0; k < 40; ++k, r2 *= 4) {
      near.clear();
      tree.radius(q, r2, near);
      if (near.size() >= 2) break;
    }
    double best = INFINITY;
    for (const Neighbour& nb : near)
      if (nb.index != static_cast<int32_t>(i) && nb.d2 < best) best = nb.d2;
    if (std::isfinite(best)) d.push_back(std::sqrt(best));
  }
  if (d.empty()) return 0;
  auto mid = d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2);
  std::nth_element(d.begin(), mid, d.end());
  return *mid;
}

SupportBlend::SupportBlend(const Points& fixed, double inner, double outer)
    : inner_(inner), outer_(outer) {
  if (fixed.rows() < 1) throw std::invalid_argument("support blend: no fixed points");
  if (!(inner >= 0 && outer > inner && std::isfinite(outer)))
    throw std::invalid_argument("support blend: needs 0 <= inner < outer");
  tree_ = std::make_shared<const KdTree>(fixed);
}

double SupportBlend::distance(const Vec3& g) const {
  if (!tree_) return 0;
  return std::sqrt(tree_->nearest(g).d2);
}

double SupportBlend::weight(const Vec3& g) const {
  if (!tree_) return 1;
  const double d = distance(g);
  if (d <= inner_) return 1;
  if (d >= outer_) return 0;
  const double u = (outer_ - d) / (outer_ - inner_);
  return u * u * u * (u * (6 * u - 15) + 10);
}

}  // namespace vfix::reg
