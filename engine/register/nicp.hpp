// The `nicp` method's local fit (register/registration.hpp): trimmed
// non-rigid ICP with a compact 3-d displacement field, in the frame of the
// rigid start (g). The field is
//
//   L(g) = g + d(g),   d(g) = sum_k psi(|g - c_k| / rho) v_k,   v_k in R^3,
//
// psi the Wendland C^2 function (1 - r)^4 (4 r + 1) on r < 1, 0 beyond: d is
// exactly 0 (and L(g) == g bit for bit) farther than rho from every centre.
// The centres c_k are the placed model's vertices within `centre_reach` of a
// scan point, thinned to `spacing`: the supported part of the model plus a
// margin, never the far side.
//
// Each outer iteration takes, for every scan point x_n, the closest point on
// the moved model (the placed triangles near the data, moved by d and
// queried exactly), keeps the material point y_n under it (the same
// barycentric point on the placed model) and the moved normal n_n, drops the
// worst `trim` of the pairs and solves, for all v at once (the residual is
// linear in v once the pairs are fixed),
//
//   min  1/N' sum_n [ (n_n . r_n)^2 + tangential_weight |r_n|^2 ]
//      + amplitude / K sum_k |v_k|^2
//      + membrane / K sum_(k,l neighbours) |v_k - v_l|^2,
//   r_n = y_n + d(y_n) - x_n,
//
// a sparse symmetric system (3K unknowns, Eigen::SimplicialLDLT, its pattern
// analysed once). Point to plane is what the data determine; the small
// point-to-point share holds the tangential motion where a patch is flat
// and lets curvature show it where it is not; the priors keep the
// unobserved part smooth and small. The weights are per point and per
// centre (N', K), so they mean the same for 500 or 5 000 points.
//
// Two placements. A rigid start fitted to a deformed patch (a bend) takes
// part of the deformation as a tilt and a slide that the data cannot tell
// from the truth, and the slide stays in every vertex of the region. So when
// the start moved the model, register_sets fits the field from the a-priori
// placement too, and keeps that fit, the start undone, unless the start's
// fit is clearly better: cost(a priori) > prefer_apriori x cost(start), the
// cost (LocalFitResult::cost) the mean of min(d, cost_cap)^2 over every scan
// point after the fit. A real
// misplacement (degrees, many mm) the field's amplitude prior will not
// absorb, and it keeps the start. Between the two (a small offset against a
// bend) the scan cannot decide; the factor is the prior.
//
// What limits it: a scan of a smooth patch says little about tangential
// motion (docs/registration.md, "Benchmark of partial scans"); the priors
// then return the smallest smooth field that fits the normal data.
//
// Units m. Threads: fit_nicp [modeler]/[main] (uses RegisterOptions::threads
// for the closest-point queries); the field's apply [any].
#pragma once

#include <memory>
#include <vector>

#include "register/cpd_transform.hpp"
#include "register/registration.hpp"
#include "register/wendland.hpp"

namespace vfix::reg {

class KdTree;

struct NicpOptions {
  double spacing = 0.008;         // m, between centres (h)
  double support = 0.020;         // m, rho: a centre's reach (psi = 0 beyond)
  double centre_reach = 0.006;    // m: centres on placed vertices this near a scan point
  double surface_reach = 0.012;   // m: the placed triangles this near the data are matched against
  double tangential_weight = 0.01;  // the point-to-point share of the data term
  double amplitude = 1e-4;        // prior on |v_k|^2, per centre, against the mean data term
  double membrane = 0.01;         // prior on |v_k - v_l|^2 of centres closer than 1.5 spacing
  double trim = 0.1;              // share of the pairs dropped (largest residuals) each iteration
  double max_distance = 0.005;    // m: pairs farther apart never count
  int iterations = 12;            // outer (correspondence) iterations at most
  double tolerance = 1e-5;        // m: stop when no v_k moved more than this
  // When the rigid start moved the model, the fit runs from the a-priori
  // placement too and keeps that (undoing the start) if its cost is at most
  // this times the start's; 0: always from the start.
  double prefer_apriori = 1.2;
  double cost_cap = 0.001;        // m: the comparison's residuals are capped here
};

// The field d as a value: centres, their vectors and rho. [any] const.
class NicpField {
 public:
  NicpField(std::vector<Vec3> centres, std::vector<Vec3> vectors, double support);
  Vec3 displacement(const Vec3& g) const;  // d(g), m; exactly 0 beyond support of every centre
  std::size_t centres() const noexcept { return centres_.size(); }
  const std::vector<Vec3>& centre_points() const noexcept { return centres_; }
  const std::vector<Vec3>& vectors() const noexcept { return vectors_; }
  double support() const noexcept { return support_; }
  double max_amplitude() const noexcept;

 private:
  std::vector<Vec3> centres_, vectors_;
  double support_;
  std::shared_ptr<const KdTree> tree_;  // over the centres
};

// The field as register_sets's local part: L(g) = g + d(g), and L(g) == g
// bit for bit where no centre is within the support.
class NicpLocalField final : public LocalField {
 public:
  explicit NicpLocalField(NicpField f) : f_(std::move(f)) {}
  Vec3 apply(const Vec3& g) const override { return g + f_.displacement(g); }
  const char* kind() const noexcept override { return "nicp field"; }
  const NicpField& field() const noexcept { return f_; }

 private:
  NicpField f_;
};


}  // namespace vfix::reg
