#include "register/digitised_curve.hpp"

#include "register/kd_tree.hpp"

#include <cmath>

namespace vfix::reg {

DigitisedCurveResult register_digitised_curve(const Points& model_points, const Points& scan,
                                              std::span<const Vec3> digitised,
                                              CpdOptions options) {
  if (options.method == CpdMethod::nonrigid && options.beta <= 0) options.beta = 2.0;
  DigitisedCurveResult r;
  // T1 <- DReg(P_a, P_ls): P_a fixed, the scan moving.
  const CpdResult reg = cpd_register(model_points, scan, options);
  r.T1 = reg.transform;
  r.iterations = reg.iterations;
  {
    const KdTree tree(model_points);
    double sum = 0;
    for (Eigen::Index i = 0; i < reg.moved.rows(); ++i)
      sum += tree.nearest(Vec3(reg.moved.row(i).transpose())).d2;
    r.scan_rms = std::sqrt(sum / static_cast<double>(reg.moved.rows()));
  }
  r.curve_in_model.reserve(digitised.size());
  for (const Vec3& p : digitised) r.curve_in_model.push_back(r.T1.apply(p));
  r.fit = geometry::fit_smoothing_spline(r.curve_in_model);
  r.fit_rms = r.fit.rms_error;
  return r;
}

}  // namespace vfix::reg
