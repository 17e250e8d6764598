// The first registration of the paper's section 4, steps i-iii: the target
// curve is digitised on the phantom (a Faro arm) in the frame of a laser
// scan of the undeformed phantom, P_ls; the scan is registered to the
// a-priori model's points, T1 <- DReg(P_a, P_ls), so that P_a = T1(P_ls);
// the digitised curve is carried into the model frame, C_dig_a =
// T1(C_dig), and a smooth curve C_a is fitted to it ("the RMS error of
// target curve fitting process was 0.73 mm").
//
// The scan is of the undeformed phantom, so T1 is rigid (with scale, for a
// scanner's calibration): "it also covers the special case of rigid point
// cloud registration while dealing with the fact that the laser point
// cloud contains noisy data", as the paper says of its DReg; pass a
// non-rigid method to have the general one.
//
// Thread: [modeler/main]. Allocates; throws std::invalid_argument for bad
// input (from cpd_register and the spline fit, naming the problem).
#pragma once

#include "geometry/smoothing_spline.hpp"
#include "register/cpd.hpp"

#include <span>
#include <vector>

namespace vfix::reg {

struct DigitisedCurveResult {
  CpdTransform T1;                    // scan frame -> model frame
  std::vector<Vec3> curve_in_model;   // C_dig_a = T1(C_dig)
  geometry::SmoothingSplineFit fit;   // C_a
  double fit_rms = 0;                 // m, RMS distance of C_dig_a to C_a (the paper's 0.73 mm)
  double scan_rms = 0;                // m, RMS distance of T1(P_ls) to the nearest model point
  int iterations = 0;
};

DigitisedCurveResult register_digitised_curve(const Points& model_points, const Points& scan,
                                              std::span<const Vec3> digitised,
                                              CpdOptions options = {});

}  // namespace vfix::reg
