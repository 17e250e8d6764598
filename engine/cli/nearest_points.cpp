#include "cli/nearest_points.hpp"

#include <cmath>

namespace vfix::cli {

double rms_to_nearest(const std::vector<Eigen::Vector3d>& from, const reg::KdTree& to) {
  if (from.empty()) return 0;
  double sum = 0;
  for (const Eigen::Vector3d& q : from) sum += to.nearest(q).d2;
  return std::sqrt(sum / static_cast<double>(from.size()));
}

}  // namespace vfix::cli
