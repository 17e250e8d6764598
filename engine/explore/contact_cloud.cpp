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
  std::vector<Vec3> out;
  if (normals != nullptr) normals->clear();
  for (uint32_t i : thin_points(contacts, spacing)) {
    out.push_back(contacts[i]);
    if (normals != nullptr) normals->push_back(contact_normals[i]);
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
