// The registration report's fit (the RMS distance from the moved points to
// the fixed set) on the register room's KD-tree (register/kd_tree.hpp):
// the one point tree of the engine, so a report on 100k points is a
// fraction of a second, not the minutes of all pairs.
// Threads: [any].
#pragma once

#include <Eigen/Core>

#include <vector>

#include "register/kd_tree.hpp"

namespace vfix::cli {

// sqrt(mean over `from` of the squared distance to the nearest point of
// `to`); 0 for an empty `from`.
double rms_to_nearest(const std::vector<Eigen::Vector3d>& from, const reg::KdTree& to);

}  // namespace vfix::cli
