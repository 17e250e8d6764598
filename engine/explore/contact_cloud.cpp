#include "explore/contact_cloud.hpp"

#include "explore/point_grid.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace vfix::explore {

std::vector<Vec3> contact_cloud(std::span<const ExplorationSample> samples, double spacing,
                                std::vector<Vec3>* normals) {
  if (!(std::isfinite(spacing) && spacing > 0))
    throw std::invalid_argument("contact cloud: spacing must be a finite length > 0 m");
  std::vector<Vec3> contacts, contact_normals;
  for (const ExplorationSample& s : samples) {
    if (!s.in_contact || !s.contact_W.allFinite()) continue;
    contacts.push_back(s.contact_W);
    contact_normals.push_back(s.normal_W);
  }
  // Seeds at least `spacing` apart, then each seed replaced by the mean of
  // the contacts nearest to it: a pass at 1 kHz leaves a hundred readings
  // per millimetre, a few independent ones (the filter spans 30), and their
  // mean halves the noise a single pick keeps. The mean of points on a
  // surface of curvature k within spacing/2 lies k s^2 / 8 inside it
  // (25 um for s = 1 mm on a 5 mm bump).
  const std::vector<uint32_t> seeds = thin_points(contacts, spacing);
  std::vector<Vec3> sum(seeds.size(), Vec3::Zero()), nsum(seeds.size(), Vec3::Zero());
  std::vector<uint32_t> count(seeds.size(), 0);
  {
    std::vector<Vec3> seed_points;
    for (uint32_t i : seeds) seed_points.push_back(contacts[i]);
    const PointGrid grid(spacing, seed_points);
    for (std::size_t i = 0; i < contacts.size(); ++i) {
      const int32_t k = grid.nearest_within(contacts[i]);
      if (k < 0) continue;
      sum[static_cast<std::size_t>(k)] += contacts[i];
      nsum[static_cast<std::size_t>(k)] += contact_normals[i];
      ++count[static_cast<std::size_t>(k)];
    }
  }
  std::vector<Vec3> out;
  if (normals != nullptr) normals->clear();
  for (std::size_t k = 0; k < seeds.size(); ++k) {
    if (count[k] == 0) continue;
    out.push_back(sum[k] / static_cast<double>(count[k]));
    if (normals != nullptr) normals->push_back(nsum[k].normalized());
  }
  return out;
}

std::vector<ExplorationSample> reestimate(std::span<const ExplorationSample> samples,
                                          const ContactEstimatorConfig& config) {
  if (const char* bad = ContactEstimator::validate(config); *bad != '\0')
    throw std::invalid_argument(std::string("contact estimator: ") + bad);
  ContactEstimator est(config);
  std::vector<ExplorationSample> out(samples.begin(), samples.end());
  for (ExplorationSample& s : out) {
    est.add(s.t, s.tool_W, s.force_W);
    const ContactEstimate& e = est.estimate();
    s.in_contact = e.in_contact && est.settled();
    s.contact_W = e.contact_W;
    s.normal_W = e.normal_W;
  }
  return out;
}

}  // namespace vfix::explore
