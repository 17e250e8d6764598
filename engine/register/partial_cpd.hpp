// The `partial_cpd` method's local fit (register/registration.hpp): coherent
// point drift that models a scan covering part of the moving set.
//
// After the rigid start the moving vertices near the data (within `crop` of
// a scan point, judged on the placed model, so a misplaced a-priori model
// still crops the right region) are thinned to at most `max_points` and
// registered non-rigidly onto the scan with
//  - joint normalisation (both sets in the cropped model's frame: no
//    "centroid onto centroid, radius onto radius" start, which on a partial
//    scan shrinks the model onto the patch),
//  - a uniform outlier term w (scan points of parts the crop left out),
//  - adaptive mixture weights (CpdOptions::adaptive_weights, BCPD's alpha_m):
//    a cropped vertex without data loses its weight instead of being dragged
//    onto the data.
// register_sets runs it from the start's placement and from the a-priori
// one and keeps the a-priori fit unless the start's is clearly better
// (prefer_apriori; LocalFitResult::cost the scan's capped mean squared
// distance to the moved model).
// The CPD transform is the local field L in the placed frame; beyond the
// data its displacement decays over beta (a Gaussian kernel sum), and the
// support blend of register_sets makes T = g exactly beyond blend_outer.
//
// Units: m. Threads: [modeler] / [main], as register_sets.
#pragma once

#include "register/registration.hpp"

namespace vfix::reg {

struct PartialCpdOptions {
  // m: moving vertices this near a scan point take part. 0: the larger of
  // the support radii's crop and 10 mm: a deformation of a few mm must not
  // crop away the vertices that moved most, and the adaptive weights leave
  // the extra vertices without data harmless.
  double crop = 0;
  int max_points = 3000;   // the cropped vertices are thinned evenly to at most this many
  int max_fixed = 3000;    // scan points beyond this are subsampled evenly (E-step cost)
  // The field's stiffness, chosen on `vfix bench registration` (20 cases,
  // docs/registration.md, "Partial CPD"): softer fields (lambda 2-500) slide
  // the patch along itself and pull the rim inwards, mm-scale errors the
  // truth sees and the nearest-point residual does not.
  double beta = 0.060;     // m: width of the displacement's Gaussian kernel
  double lambda = 1e4;     // smoothness weight (CPD's, in its normalised units)
  double w = 0.05;         // outlier share of the scan
  double kappa = 0.05;     // Dirichlet pseudo-count of the mixture weights (CpdOptions::kappa)
  int max_iterations = 80;
  double tolerance = 1e-5;
  // The first sigma, as a multiple of the placed sets' own misfit (the
  // scan's RMS distance to the cropped model and the model's spacing).
  double sigma_scale = 0.3;
  // Sigma is held at least this multiple of the spacing of the sparser set
  // (cropped model or scan): CpdOptions::sigma2_min.
  double sigma_min_scale = 0.5;
  // When the rigid start moved the model, CPD runs from the a-priori
  // placement too, and that fit is kept (the start undone) unless the
  // start's cost (the scan's capped mean squared distance to the moved
  // model) is below 1 / prefer_apriori of it. 0: the start's alone. As
  // fit_surface's prior_preference and nicp's prefer_apriori.
  double prefer_apriori = 1.2;
  int rank = 0;            // Nystrom landmarks; 0: CPD's automatic rank, capped at 300
};

}  // namespace vfix::reg
