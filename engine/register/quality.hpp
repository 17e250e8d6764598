// The registration quality report that cannot mislead (issue 20). The old
// figure, the RMS from every moving point to its nearest fixed point, falls
// when a method pulls the whole model onto a partial scan: it rewards the
// failure. This report judges where the data are on the rigidly placed
// ORIGINAL model (a collapsed result cannot make itself covered), measures
// residuals both ways over the overlap only, and compares the displacement
// applied with what the residuals justify. Definitions and thresholds:
// docs/registration.md, "Quality report".
//
// Frames: every point set in one frame (the fixed set's), metres. The moving
// set before is the a-priori model; after is the result, row for row.
// Threads: [modeler] or [main]; allocates, never on the haptic thread. A
// pure function of its input, deterministic.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "register/cpd_transform.hpp"

namespace vfix {
class JsonWriter;
}

namespace vfix::reg {

// The rigid part of the result, y -> scale R y + t (R a rotation). The
// report's "placement" P is this with the scale taken out about the moving
// set's centroid c: P(y) = R (y - c) + scale R c + t. Scale is treated as a
// deformation: an organ does not change size when it moves.
struct QualityRigid {
  Mat3 R = Mat3::Identity();
  Vec3 t = Vec3::Zero();
  double scale = 1.0;
};

// What the rigid start said, as the caller maps it (the start's own status
// type lives with the start; this is the smallest view the report needs).
struct QualityStart {
  bool run = false;        // false: no start (no finding)
  bool converged = false;  // meaningful when run
  std::string status;      // e.g. "converged", "ambiguous", "on_bound"
  std::string detail;      // one sentence: why not converged ("" if it did)
};

struct QualityInput {
  const Points* fixed = nullptr;          // X, N >= 1 rows
  const Points* moving_before = nullptr;  // Y, M >= 1 rows (the a-priori model)
  const Points* moving_after = nullptr;   // T(Y), M rows
  // Per-vertex area (m^2, >= 0, not all 0), for coverage by area; empty:
  // by count.
  const Eigen::VectorXd* areas = nullptr;
  std::optional<QualityRigid> rigid;  // absent: the placement is the identity
  QualityStart start;
  bool overlap_aware = false;   // the method models partial overlap
  bool converged = true;        // false: the method stopped at its iteration limit
  // A second solution the method found and did not keep: its cost over the
  // kept one's, and the RMS distance between them near the data (m); 0: none.
  double alternative_cost_ratio = 0, alternative_difference = 0;
  // The placement's justification: the a-priori candidate's cost over the
  // kept one's, by the method's own measure (1: the a-priori pose was kept;
  // 0: no a-priori candidate was compared, no finding).
  double placement_cost_ratio = 0;
};

struct QualityOptions {
  // The stated coverage distance d_c, m; 0: max(2 mm, 2 x median nearest-
  // neighbour spacing of X).
  double coverage_distance = 0;
  double nodata_distance = 0.010;  // m: a vertex this far from data has none
  double full_coverage = 0.9;      // more than 1 - this beyond nodata_distance: partial overlap
  double min_coverage = 0.03;
  int min_supported = 50;          // supported vertices
  double justify_factor = 3.0;     // displacement-unjustified: > max(f p95, p95 + margin)
  double justify_margin = 0.002;   // m
  double nodata_motion = 0.001;    // m: moved-without-data above this
  double pulled_ratio = 1.5, pulled_gain = 0.15;  // moved coverage vs coverage
  double scale_tolerance = 0.02;   // |s - 1| on a partial scan
  double min_inlier_share = 0.8;   // of X within d_c after
  double residual_worse = 1.05;    // after RMS / before RMS
  int plane_neighbours = 8;        // point-to-plane: PCA of this many nearest
  // ambiguous-fit (a warning): an alternative within this cost factor that
  // differs by more than this near the data.
  double ambiguity_ratio = 3.0;
  double ambiguity_distance = 0.001;  // m
  // placement-unjustified: the placement moves the vertices without data
  // (beyond nodata_distance) by more than placement_motion while the data
  // prefer it over the a-priori pose by less than placement_ratio (the
  // a-priori pose's cost over the kept placement's, by the rigid start's
  // trimmed, truncated cost). Chosen on the registration benchmark's tuning
  // seeds (1, 101, 2027; docs/registration.md, "Quality report"): a real
  // misplacement (up to 30 deg / 20 mm) gave 33-760, a deformed patch read
  // as a motion 1-45, mostly below 25.
  double placement_ratio = 30;
  double placement_motion = 0.001;  // m
};

// Residuals over the overlap, m: point to plane (the PCA plane of the k
// nearest points of the target set), over the points within d_c of the
// target's surface (plane distance <= d_c and nearest point <= d_c + 2 x the
// target's median spacing). With count == 0 the figures are 0 and mean
// nothing; the JSON writes them as null and the line as "none".
struct ResidualStats {
  double rms = 0, p50 = 0, p95 = 0, max = 0;
  std::size_t count = 0;    // points in the overlap
  double inlier_share = 0;  // count / points considered
  // Over all points considered, each distance capped at d_c: a cost that
  // neither shrinking the overlap nor growing it can game, for comparing
  // before with after.
  double truncated_rms = 0;
};

struct Finding {
  std::string code;  // machine name, e.g. "pulled-onto-data"
  bool untrustworthy = false;
  std::string text;  // one sentence with the figures
};

struct QualityReport {
  double coverage_distance = 0;   // d_c used, m
  double nodata_distance = 0;     // m
  double coverage = 0;            // share of the placed a-priori model within d_c of X
  double moved_coverage = 0;      // the same, judged on the result
  std::size_t supported = 0;      // vertices within d_c (placed)
  std::size_t unsupported = 0;    // vertices beyond nodata_distance (placed)
  double nodata_share = 0;        // their share of the model (by area, or count)
  ResidualStats fixed_to_moving;          // X -> T(Y), point to plane
  ResidualStats fixed_to_moving_before;   // X -> Y (unplaced)
  ResidualStats fixed_to_moving_placed;   // X -> P(Y)
  double placed_p95_all = 0;              // p95 of X -> P(Y) over all X (no overlap cut)
  ResidualStats moving_to_fixed;          // supported T(y_m) -> X, point to plane
  double max_displacement = 0;            // max |T(y) - y|
  double max_nonrigid_displacement = 0;   // max |T(y) - P(y)| over vertices with data
  double nodata_displacement_max = 0;     // over unsupported vertices
  double nodata_displacement_rms = 0;
  double scale = 1.0;
  double rigid_angle = 0;   // rad, of R
  double rigid_offset = 0;  // m, |P(c) - c|
  QualityStart start;
  // The old figure, kept to show what it hides: RMS over all moving points
  // of the distance to the nearest fixed point, before and after.
  double naive_rms_before = 0, naive_rms_after = 0;
  double alternative_cost_ratio = 0, alternative_difference = 0;  // QualityInput's
  // The placement's justification: QualityInput's cost ratio, and how far
  // the placement P moves the vertices without data, max and RMS of
  // |P(y) - y| over the vertices beyond nodata_distance (m).
  double placement_cost_ratio = 0;
  double placement_nodata_max = 0, placement_nodata_rms = 0;
  std::vector<Finding> findings;
  bool trustworthy = true;  // no untrustworthy finding
};

// Throws std::invalid_argument for missing, mismatched or non-finite sets
// (a caller bug); any finite data gives a report.
QualityReport assess_quality(const QualityInput& in, const QualityOptions& options = {});

// The report as a JSON object under `key` (lengths in mm, angles in deg).
void write_quality_json(JsonWriter& w, const char* key, const QualityReport& r);

// One line: coverage, residuals, displacement, verdict and finding codes.
std::string quality_line(const QualityReport& r);

}  // namespace vfix::reg
