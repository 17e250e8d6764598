// Nearest-point distances for the registration report (the RMS distance
// from the moved points to the fixed set): a KD-tree laid out in place (the
// median of each range at its middle), so that a report on 100k points is
// milliseconds, not the minutes of all pairs. Not the register room's
// KD-tree: that one is tuned for the E-step and may change with it.
// Threads: [any] once built; building allocates.
#pragma once

#include <Eigen/Core>

#include <vector>

namespace vfix::cli {

class NearestPoints {
 public:
  explicit NearestPoints(std::vector<Eigen::Vector3d> points);
  // Squared distance to the nearest point; +inf for an empty set.
  double distance2(const Eigen::Vector3d& q) const;

 private:
  void build(std::size_t lo, std::size_t hi, int depth);
  void search(std::size_t lo, std::size_t hi, int depth, const Eigen::Vector3d& q,
              double& best) const;
  std::vector<Eigen::Vector3d> p_;
};

// sqrt(mean over `from` of the squared distance to the nearest of `to`).
double rms_to_nearest(const std::vector<Eigen::Vector3d>& from, const NearestPoints& to);

}  // namespace vfix::cli
