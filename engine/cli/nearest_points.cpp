#include "cli/nearest_points.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vfix::cli {

NearestPoints::NearestPoints(std::vector<Eigen::Vector3d> points) : p_(std::move(points)) {
  build(0, p_.size(), 0);
}

void NearestPoints::build(std::size_t lo, std::size_t hi, int depth) {
  // Iterative on the larger half would bound the stack; the depth is
  // log2(n) anyway, as every split halves the range.
  if (hi - lo <= 1) return;
  const std::size_t mid = lo + (hi - lo) / 2;
  const int axis = depth % 3;
  std::nth_element(p_.begin() + static_cast<std::ptrdiff_t>(lo),
                   p_.begin() + static_cast<std::ptrdiff_t>(mid),
                   p_.begin() + static_cast<std::ptrdiff_t>(hi),
                   [axis](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return a[axis] < b[axis]; });
  build(lo, mid, depth + 1);
  build(mid + 1, hi, depth + 1);
}

void NearestPoints::search(std::size_t lo, std::size_t hi, int depth, const Eigen::Vector3d& q,
                           double& best) const {
  if (lo >= hi) return;
  const std::size_t mid = lo + (hi - lo) / 2;
  const Eigen::Vector3d& m = p_[mid];
  best = std::min(best, (m - q).squaredNorm());
  const int axis = depth % 3;
  const double d = q[axis] - m[axis];
  // The side the query is on first: its points are the likelier nearest.
  if (d < 0) {
    search(lo, mid, depth + 1, q, best);
    if (d * d < best) search(mid + 1, hi, depth + 1, q, best);
  } else {
    search(mid + 1, hi, depth + 1, q, best);
    if (d * d < best) search(lo, mid, depth + 1, q, best);
  }
}

double NearestPoints::distance2(const Eigen::Vector3d& q) const {
  double best = std::numeric_limits<double>::infinity();
  search(0, p_.size(), 0, q, best);
  return best;
}

double rms_to_nearest(const std::vector<Eigen::Vector3d>& from, const NearestPoints& to) {
  if (from.empty()) return 0;
  double sum = 0;
  for (const Eigen::Vector3d& q : from) sum += to.distance2(q);
  return std::sqrt(sum / static_cast<double>(from.size()));
}

}  // namespace vfix::cli
