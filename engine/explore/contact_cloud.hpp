// From an exploration data set to the point cloud a registration takes
// (P_explore of the paper's Eq. 2): the contact points, thinned so that no
// two are closer than `spacing`. At 1 kHz and 1 mm/s consecutive contact
// points are 1 um apart; thinning keeps the registration's cost in points
// of the surface, not in ticks, and weighs the region evenly whatever the
// dwell time at each place.
//
// Thread: [modeler] (allocates).
#pragma once

#include "explore/contact_estimator.hpp"
#include "explore/exploration_sample.hpp"

#include <span>
#include <vector>

namespace vfix::explore {

// Contact points of the samples in contact, at least `spacing` (m, > 0)
// apart (a greedy pass over a hash grid of cell `spacing`: the first
// point of a neighbourhood wins). Normals alongside when `normals` is given.
std::vector<Vec3> contact_cloud(std::span<const ExplorationSample> samples, double spacing,
                                std::vector<Vec3>* normals = nullptr);

// The samples estimated again from their raw readings with another
// estimator configuration (a calibrated probe radius and sensor bias).
// Samples must be in time order, one stream (one mode's).
std::vector<ExplorationSample> reestimate(std::span<const ExplorationSample> samples,
                                          const ContactEstimatorConfig& config);

}  // namespace vfix::explore
