// The robust rigid start: a global search over rotation and translation that
// places a moving surface (the a-priori model) on a partial scan (the fixed
// points) before any local registration, and says when it could not.
//
// Why: plain CPD assumes full overlap and starts from the centroids, which
// on a partial scan puts the organ's centre on the patch's (half a radius
// off for a hemispherical cap). The start scores the scan -> model direction
// only: each scan point's distance to the model's surface, so the unscanned
// part of the model costs nothing and cannot be slid onto the patch.
//
// The transform found maps the moving (model) frame onto the fixed (scan)
// frame, rotating about the scan's centroid c:
//   T(y) = R (y - c) + c + t.
// Rigid motion preserves distances, so the model's closest-point structure
// is built once and queried with scan points moved by T^-1.
//
// Method (docs/registration.md, "The rigid start"):
//  1. global phase: NLopt G_MLSL_LDS with LN_BOBYQA local searches (or one
//     of the A/B alternatives) over the rotation vector in
//     [-max_angle', max_angle']^3 and t in [-max_offset', max_offset']^3
//     (the box holding the max_angle / max_offset balls, plus 10 %), on a
//     farthest-point subsample; cost = mean of the (1 - trim) smallest of
//     min(d_i^2, truncate^2);
//  2. the best distinct candidates (and the identity, the a-priori pose) are
//     refined by trimmed point-to-plane Gauss-Newton ICP, first on the
//     subsample, then the best three on all points;
//  3. the verdict (StartStatus) from the refined minima.
// Threads: [modeler]; one call runs on the caller's thread alone. The query
// must outlive the call; it is used through closest(p, state) with states
// owned by the call (one per scan point, so that each point's consecutive
// queries are coherent).
#pragma once

#include <cstdint>
#include <string>

#include "geometry/closest_point.hpp"
#include "register/cpd_transform.hpp"

namespace vfix::reg {

enum class StartStatus : uint8_t {
  converged,   // one clear minimum inside the box, refined, most of the scan on the model
  ambiguous,   // another distinct minimum nearly as good (a sphere, a cylinder, a flat patch)
  on_bound,    // the best pose is at the edge of the box: the misalignment is probably outside it
  poor_fit,    // too few scan points lie near the model at the best pose (wrong shape, far off)
  not_run,     // no search (too few points, bad options)
};
const char* name(StartStatus s) noexcept;

enum class StartAlgorithm : uint8_t {
  mlsl_lds_bobyqa,  // NLOPT_G_MLSL_LDS, local NLOPT_LN_BOBYQA (the default)
  direct_l,         // NLOPT_GN_DIRECT_L (A/B)
  crs2_lm,          // NLOPT_GN_CRS2_LM (A/B)
  local_only,       // no global phase: ICP from the identity alone (the control the tests compare with)
};
const char* name(StartAlgorithm a) noexcept;

struct RigidStartOptions {
  double max_angle = 0.5236;          // rad (30 deg): the misalignment the search must cover
  double max_offset = 0.020;          // m
  double trim = 0.2;                  // share of the scan dropped (largest residuals), [0, 0.9]
  double truncate = 0.005;            // m: residuals capped in the global phase's cost
  int global_points = 128;            // farthest-point subsample for the global phase and the first refinement
                                      // (256 gave the same outcomes in rigid_start_test at twice the time)
  int max_evaluations = 2000;         // global phase budget (cost evaluations)
  double max_seconds = 0.8;           // global phase hard stop (wall clock); 0: none
  StartAlgorithm algorithm = StartAlgorithm::mlsl_lds_bobyqa;
  int candidates = 8;                 // distinct global candidates refined on the subsample
  double refine_truncate = 0.002;     // m: floor of the refinement's inlier distance
  int max_refine_iterations = 30;
  double inlier_distance = 0.005;     // m: inlier share measured at this distance
  double min_inlier_share = 0.7;      // below: poor_fit
  double ambiguity_ratio = 1.3;       // second distinct minimum's cost / best below this: ambiguous
  double distinct_angle = 0.0873;     // rad (5 deg): minima closer than this and
  double distinct_offset = 0.005;     // m: this are the same minimum
  double bound_margin = 0.05;         // share of the box's half-width counted as "on the bound"
  bool prefer_identity = true;        // identity among the near-equal minima: take it, do not flag
};

struct RigidStartResult {
  StartStatus status = StartStatus::not_run;
  Mat3 R = Mat3::Identity();         // T(y) = R (y - centre) + centre + t
  Vec3 t = Vec3::Zero();             // m
  Vec3 centre = Vec3::Zero();        // m: the scan's centroid
  double cost = 0;                   // m^2: trimmed, truncated mean squared distance, all points, best
  // m^2: the same cost at the a-priori pose (the identity, not refined).
  double apriori_cost = 0;
  double second_cost = 0;            // m^2: the same for the best distinct other minimum (0: none found;
                                     // on the subsample when it was no contender for the refinement on all points)
  double inlier_share = 0;           // share of all scan points within inlier_distance of the model
  double rms = 0;                    // m: RMS distance of the trimmed set at the best pose
  double angle = 0;                  // rad: |rotation vector| of R
  int evaluations = 0;               // global phase cost evaluations
  int local_searches = 0;            // candidates refined
  int refine_iterations = 0;         // ICP iterations of the winning candidate on all points
  bool refine_converged = false;
  int distinct_minima = 0;           // distinct refined minima found
  double seconds = 0;                // wall clock of the whole call
  std::string detail;                // one sentence: why the status is what it is

  // T(y) for a moving point.
  Vec3 apply(const Vec3& y) const noexcept { return R * (y - centre) + centre + t; }
};

// [modeler] Aligns `moving` (the model's surface) to `fixed` (N x 3, m).
// Never throws for data: fewer than 6 points, or options out of range, give
// not_run with a detail naming the problem.
RigidStartResult rigid_start(const Points& fixed, const geometry::ClosestPointQuery& moving,
                             const RigidStartOptions& options = {});

// [modeler] The start's own cost of any pose y -> R y + t of `moving` on
// `fixed`: the mean of the (1 - trim) smallest min(d_i^2, truncate^2) over
// the finite scan points (RigidStartResult::cost's measure, all points), m^2.
// What the placement of a result is judged by against the a-priori pose
// (register_sets' placement_cost_ratio). 0 for fewer than 6 points.
double pose_cost(const Points& fixed, const geometry::ClosestPointQuery& moving, const Mat3& R, const Vec3& t,
                 const RigidStartOptions& options = {});

}  // namespace vfix::reg
