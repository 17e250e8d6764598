// Calibration of the probe's effective radius and the force sensor's bias
// from exploration data over a known surface, by NLopt (BOBYQA, bounded).
//
// The contact point is x_cont = x_EE - n r with n = (f - b)/|f - b|
// (section 3.1). Two things make the nominal values wrong on tissue: the
// sensor reads a constant offset b (temperature, the tool's weight), which
// tilts every normal and fakes contact; and the tissue gives under the
// probe, so at the held force the centre sits r - delta above the
// surface, not r (delta = f / k: 0.7 mm at 0.7 N on 1000 N/m). Both are
// found by touching a surface of known shape and pose (the a-priori
// phantom, a calibration block):
//
//   min over (r, b)  sum_contact  d(x_cont_i(r, b))^2 / sigma_p^2
//                  + sum_free     |f_j - b|^2 / sigma_f^2
//
// d the distance to the known surface; the free samples (probe centre
// clearly off the surface) pin b directly (the reading there should be 0),
// the contact samples pin r and b's tangential part through the normals.
// r is then the effective radius at the force the scan held: use the same
// force when exploring.
//
// Thread: [modeler/main] (allocates). Bad input throws
// std::invalid_argument naming what is missing.
#pragma once

#include "explore/contact_estimator.hpp"
#include "explore/exploration_sample.hpp"
#include "geometry/closest_point.hpp"

#include <span>
#include <string>

namespace vfix::explore {

struct CalibrationOptions {
  ContactEstimatorConfig estimator;  // width, thresholds; radius and bias are the initial guess
  double position_sigma = 1e-4;      // m, how well a contact point should lie on the surface
  double force_sigma = 0.005;        // N, the sensor's noise
  double free_clearance = 0.002;     // m, a free sample's centre is this far beyond r from the surface
  double max_radius = 0.02;          // m, bound of the search
  double max_bias = 2.0;             // N, per axis, bound of the search
  double thinning = 0.0005;          // m, contact points at least this far apart
  int max_evaluations = 2000;
};

struct CalibrationResult {
  double probe_radius = 0;  // m, effective
  Vec3 sensor_bias = Vec3::Zero();  // N
  double rms_before = 0, rms_after = 0;  // m, contact points to the surface
  std::size_t contact_samples = 0, free_samples = 0;
  int evaluations = 0;
  std::string status;  // NLopt's result, e.g. "XTOL_REACHED"
};

CalibrationResult calibrate_probe(std::span<const ExplorationSample> samples,
                                  const geometry::ClosestPointQuery& surface,
                                  const CalibrationOptions& options = {});

}  // namespace vfix::explore
