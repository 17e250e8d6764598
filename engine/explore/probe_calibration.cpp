#include "explore/probe_calibration.hpp"

#include "explore/point_grid.hpp"

#include <nlopt.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace vfix::explore {

namespace {

// What the objective needs of each sample: window means are linear, so
// mean(f - b) = mean(f) - b and they are computed once.
struct Problem {
  std::vector<Vec3> contact_p, contact_f;  // window-mean centre and force, in contact
  std::vector<Vec3> free_f;                // readings with the probe off the surface
  const geometry::ClosestPointQuery* surface = nullptr;
  double inv_p2 = 0, inv_f2 = 0;
  int evaluations = 0;
};

double contact_residual2(const Problem& pb, double r, const Vec3& b) {
  double sum = 0;
  for (std::size_t i = 0; i < pb.contact_p.size(); ++i) {
    const Vec3 f = pb.contact_f[i] - b;
    const double m = f.norm();
    if (!(m > 0)) continue;
    const Vec3 x = pb.contact_p[i] - f / m * r;
    const geometry::ClosestPoint cp = pb.surface->closest(x);
    if (!cp.valid()) continue;
    sum += cp.signed_distance * cp.signed_distance;
  }
  return sum;
}

double objective(unsigned n, const double* x, double* grad, void* data) {
  (void)n;
  (void)grad;  // BOBYQA is derivative-free
  Problem& pb = *static_cast<Problem*>(data);
  ++pb.evaluations;
  const Vec3 b(x[1], x[2], x[3]);
  double j = contact_residual2(pb, x[0], b) * pb.inv_p2;
  for (const Vec3& f : pb.free_f) j += (f - b).squaredNorm() * pb.inv_f2;
  return j;
}

const char* result_name(nlopt_result r) {
  switch (r) {
    case NLOPT_SUCCESS: return "SUCCESS";
    case NLOPT_STOPVAL_REACHED: return "STOPVAL_REACHED";
    case NLOPT_FTOL_REACHED: return "FTOL_REACHED";
    case NLOPT_XTOL_REACHED: return "XTOL_REACHED";
    case NLOPT_MAXEVAL_REACHED: return "MAXEVAL_REACHED";
    case NLOPT_MAXTIME_REACHED: return "MAXTIME_REACHED";
    case NLOPT_FAILURE: return "FAILURE";
    case NLOPT_INVALID_ARGS: return "INVALID_ARGS";
    case NLOPT_OUT_OF_MEMORY: return "OUT_OF_MEMORY";
    case NLOPT_ROUNDOFF_LIMITED: return "ROUNDOFF_LIMITED";
    case NLOPT_FORCED_STOP: return "FORCED_STOP";
    default: return "UNKNOWN";
  }
}

}  // namespace

CalibrationResult calibrate_probe(std::span<const ExplorationSample> samples,
                                  const geometry::ClosestPointQuery& surface,
                                  const CalibrationOptions& o) {
  if (const char* bad = ContactEstimator::validate(o.estimator); *bad != '\0')
    throw std::invalid_argument(std::string("probe calibration: ") + bad);
  Problem pb;
  pb.surface = &surface;
  pb.inv_p2 = 1.0 / (o.position_sigma * o.position_sigma);
  pb.inv_f2 = 1.0 / (o.force_sigma * o.force_sigma);

  // Window means at the nominal configuration: which samples are contacts
  // (with a full window), and their mean centre and force. The bias is
  // added back to the mean force so that the objective subtracts its own.
  ContactEstimator est(o.estimator);
  std::vector<Vec3> contact_pts;
  std::vector<Vec3> p_mean, f_mean;
  const double r0 = o.estimator.probe_radius;
  for (const ExplorationSample& s : samples) {
    if (!est.add(s.t, s.tool_W, s.force_W)) continue;
    const ContactEstimate& e = est.estimate();
    if (e.in_contact && est.settled()) {
      contact_pts.push_back(e.contact_W);
      p_mean.push_back(e.tool_W);
      f_mean.push_back(e.force_W + o.estimator.sensor_bias);
    }
    const geometry::ClosestPoint cp = surface.closest(s.tool_W);
    if (cp.valid() && cp.signed_distance > r0 + o.free_clearance) pb.free_f.push_back(s.force_W);
  }
  // Thin the contacts: a dwell must not outweigh the rest of the surface.
  for (uint32_t i : thin_points(contact_pts, o.thinning)) {
    pb.contact_p.push_back(p_mean[i]);
    pb.contact_f.push_back(f_mean[i]);
  }
  CalibrationResult res;
  res.contact_samples = pb.contact_p.size();
  res.free_samples = pb.free_f.size();
  if (pb.contact_p.size() < 20)
    throw std::invalid_argument("probe calibration: " + std::to_string(pb.contact_p.size()) +
                                " contact points over the surface; at least 20 are needed");
  const double n_c = static_cast<double>(pb.contact_p.size());
  res.rms_before = std::sqrt(contact_residual2(pb, r0, o.estimator.sensor_bias) / n_c);

  nlopt_opt opt = nlopt_create(NLOPT_LN_BOBYQA, 4);
  if (opt == nullptr) throw std::runtime_error("probe calibration: NLopt could not start");
  const double lb[4] = {0, -o.max_bias, -o.max_bias, -o.max_bias};
  const double ub[4] = {o.max_radius, o.max_bias, o.max_bias, o.max_bias};
  nlopt_set_lower_bounds(opt, lb);
  nlopt_set_upper_bounds(opt, ub);
  nlopt_set_min_objective(opt, objective, &pb);
  // Absolute tolerances in each unknown's units: 1 um, 0.1 mN.
  const double xtol[4] = {1e-6, 1e-4, 1e-4, 1e-4};
  nlopt_set_xtol_abs(opt, xtol);
  nlopt_set_maxeval(opt, o.max_evaluations);
  const double step[4] = {0.0005, 0.05, 0.05, 0.05};
  nlopt_set_initial_step(opt, step);
  double x[4] = {std::min(r0, o.max_radius), o.estimator.sensor_bias.x(),
                 o.estimator.sensor_bias.y(), o.estimator.sensor_bias.z()};
  double f = 0;
  const nlopt_result rc = nlopt_optimize(opt, x, &f);
  nlopt_destroy(opt);
  res.status = result_name(rc);
  if (rc < 0) throw std::runtime_error("probe calibration: NLopt failed (" + res.status + ")");
  res.probe_radius = x[0];
  res.sensor_bias = Vec3(x[1], x[2], x[3]);
  res.evaluations = pb.evaluations;
  res.rms_after = std::sqrt(contact_residual2(pb, res.probe_radius, res.sensor_bias) / n_c);
  return res;
}

}  // namespace vfix::explore
