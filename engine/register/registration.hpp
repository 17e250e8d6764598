// One entry for every registration method, shared by `vfix register`, the
// live update (update(), register/model_update.hpp) and `vfix bench
// registration`: a scan (the fixed set) that may cover only part of the
// moving set (the a-priori model), a method by name (core/register_method.hpp),
// and a result that carries its own quality report (register/quality.hpp).
//
// The transform every method produces has one form:
//
//   T(y) = g + b(g) (L(g) - g),   g = s R y + t,
//
// g the global part, applied everywhere (the rigid start and any rigid
// refinement; s = 1 except for cpd_rigid with a scale), L the method's local
// field in the globally placed frame (identity for rigid), b the support
// blend (register/support.hpp), which makes T = g exactly beyond the blend's
// outer radius from the data. The plain CPD methods have no blend: they are
// the paper's, as the paper runs them.
//
// Frames: everything in the fixed set's frame, m. Threads: register_sets
// [modeler] or [main] (allocates, starts worker threads); the transform's
// const calls [any].
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/register_method.hpp"
#include "geometry/closest_point.hpp"
#include "geometry/mesh.hpp"
#include "register/cpd.hpp"
#include "register/quality.hpp"
#include "register/rigid_start.hpp"
#include "register/support.hpp"
#include "register/surface_field.hpp"

namespace vfix::reg {

// A method's local field L, in the globally placed frame. [any] const.
class LocalField {
 public:
  virtual ~LocalField() = default;
  virtual Vec3 apply(const Vec3& g) const = 0;  // L(g), m
  virtual const char* kind() const noexcept = 0;  // "cpd", "surface field", "rbf"
  // L of every row (allocates). The default calls apply() per row on
  // `threads` threads; a field with a faster batch (CPD's kernel sums)
  // overrides it.
  virtual Points apply_all(const Points& g, int threads) const;
};

class RegistrationTransform {
 public:
  RegistrationTransform() = default;  // the identity
  RegistrationTransform(double s, const Mat3& R, const Vec3& t,
                        std::shared_ptr<const LocalField> local = nullptr,
                        SupportBlend blend = {});

  Vec3 apply(const Vec3& y) const;                        // [any]
  Points apply(const Points& y, int threads = 2) const;   // [any], allocates
  Vec3 global(const Vec3& y) const noexcept { return s_ * (R_ * y) + t_; }  // g alone

  double scale() const noexcept { return s_; }
  const Mat3& rotation() const noexcept { return R_; }
  const Vec3& translation() const noexcept { return t_; }
  const LocalField* local() const noexcept { return local_.get(); }
  const char* local_kind() const noexcept { return local_ ? local_->kind() : "none"; }
  const SupportBlend& blend() const noexcept { return blend_; }

 private:
  double s_ = 1;
  Mat3 R_ = Mat3::Identity();
  Vec3 t_ = Vec3::Zero();
  std::shared_ptr<const LocalField> local_;
  SupportBlend blend_;
};

struct RegisterInput {
  Points fixed;   // N x 3: the scan, the contact points
  Points moving;  // M x 3: the moving set's distinct vertices, or a cloud
  // The moving set as a surface (indices into `moving`): the overlap-aware
  // methods need it (their rigid start and fits query the surface); empty:
  // a cloud, which only the cpd_* methods register.
  std::vector<geometry::Triangle> triangles;
  // A closest-point query on that surface when the caller has one (the live
  // update: the snapshot's); null: register_sets builds one from triangles.
  // Must outlive the call.
  const geometry::ClosestPointQuery* query = nullptr;
  Points moving_normals;        // M x 3 outward unit normals, or empty (taken from the surface)
  Eigen::VectorXd moving_area;  // M vertex areas (m^2) for coverage by area, or empty (by count)
};

struct NicpOptions;          // register/nicp.hpp
struct PartialCpdOptions;    // register/partial_cpd.hpp

struct RegisterProgress {
  const char* stage = "";  // "rigid start", "cpd", "surface field", ...
  int iteration = 0;
  std::string text;
};

struct RegisterOptions {
  RegisterMethod method = kDefaultCliMethod;
  RigidStartOptions start;
  bool rigid_start = true;          // false: no start (the cpd_* methods then run exactly as before)
  SupportOptions support;
  CpdOptions cpd;                   // the cpd_* methods (method forced) and partial_cpd's CPD
  SurfaceFieldOptions field;        // surface
  std::shared_ptr<const PartialCpdOptions> partial;  // null: its defaults
  std::shared_ptr<const NicpOptions> nicp;           // null: its defaults
  QualityOptions quality;
  // The `rigid` method's choice between the rigid start's pose and the
  // a-priori pose (the identity), by the start's own trimmed, truncated
  // scan -> model cost (register/rigid_start.hpp): the a-priori pose is kept
  // unless the start's costs less than 1 / rigid_prior_preference of it; 0:
  // the start's pose always (the report then judges it, placement-unjustified).
  // 30, as the report's placement_ratio, by the same measurement
  // (docs/registration.md, "Quality report"): a deformed patch read as a
  // motion costs the a-priori pose 1-45 x the start's, a real misplacement
  // 33-760 x.
  // The overlap-aware fits' own factors: field.prior_preference (surface),
  // PartialCpdOptions and NicpOptions::prefer_apriori.
  double rigid_prior_preference = 30;
  double thin_fixed = 0;            // m: fixed points thinned to this spacing first; 0: none
  double thin_moving = 0;           // m: moving points a local fit uses, thinned; 0: none
  int threads = 2;
  const std::atomic<bool>* cancel = nullptr;
  std::function<void(const RegisterProgress&)> on_progress;  // on the calling thread
};

struct RegisterOutcome {
  bool ok = false;
  std::string error;                 // why not (the registration did not run or failed)
  RegisterMethod method = kDefaultCliMethod;
  RegistrationTransform transform;
  Points moved;                      // T(moving), row for row
  RigidStartResult start;            // status not_run when no start ran
  QualityReport quality;             // filled whenever ok
  std::optional<CpdResult> cpd;      // the CPD run's own figures (cpd_* and partial_cpd)
  int iterations = 0;                // the local fit's (or CPD's)
  bool converged = true;
  std::size_t fixed_used = 0, moving_used = 0;  // after thinning and crop
  std::string detail;                // the method's own one-line account
  // The candidate not kept (the other of the two poses the fits and rigid
  // compare), when there was one: its cost over the kept one's, and the RMS
  // distance between the two results near the data (m); 0: none.
  double alternative_cost_ratio = 0, alternative_difference = 0;
  // The a-priori candidate's cost over the kept one's (1 when the a-priori
  // pose was kept; 0: no a-priori candidate was compared, e.g. the start did
  // not move the model, or a cpd_* method).
  double placement_cost_ratio = 0;
  bool apriori_kept = false;         // the a-priori pose was kept (the start undone)
  double seconds = 0;                // wall, the whole call
  double seconds_start = 0, seconds_fit = 0, seconds_quality = 0;
};

// Never throws for data: a bad set or an unknown combination gives ok =
// false and an error naming it. [modeler] / [main]
RegisterOutcome register_sets(const RegisterInput& in, const RegisterOptions& options);

// ---- What a method's local fit gets and gives (register/registration.cpp
// dispatches; each method's fit lives in its own file). ----

struct LocalFitInput {
  const Points& fixed;           // N x 3, thinned
  const Points& placed;          // M x 3: the moving vertices after the global part g
  const Points& placed_normals;  // M x 3: their normals rotated by g (unit, outward)
  const Eigen::VectorXd& area;   // M or empty
  const std::vector<geometry::Triangle>& triangles;  // the moving surface's topology
  SupportRadii radii;            // crop, blend inner/outer for this scan
  double scan_spacing = 0;       // m, median nearest-neighbour spacing of `fixed`
  const RegisterOptions& options;
  // The global part `placed` went through (placed = start_R y + start_t, y
  // the moving set as given): the identity for the a-priori candidate.
  Mat3 start_R = Mat3::Identity();
  Vec3 start_t = Vec3::Zero();
};

struct LocalFitResult {
  bool ok = false;
  std::string error;
  // A rigid refinement composed into the global part (applied everywhere):
  // g' = R g + t. Identity: none.
  Mat3 R = Mat3::Identity();
  Vec3 t = Vec3::Zero();
  // The local field in the frame of g' (null: none).
  std::shared_ptr<const LocalField> field;
  bool blend = true;             // the support blend applies (false only for the plain CPD methods)
  int iterations = 0;
  bool converged = true;
  std::size_t fixed_used = 0, moving_used = 0;
  std::optional<CpdResult> cpd;
  std::string detail;
  // How well this fit explains the data, by the method's own measure (lower
  // is better; comparable only between two fits of the same method on the
  // same scan): register_sets keeps one of two candidates by it.
  double cost = 0;
};

// Each fits once, from the placement it is given. register_sets calls it
// twice when the rigid start moved the model: from the start's placement and
// from the a-priori one (the start undone), and keeps the a-priori fit
// unless the start's costs less than 1 / the method's preference of it
// (docs/registration.md, "Methods by name"). On two threads when
// options.threads > 1, each fit then with half of them.
LocalFitResult fit_surface(const LocalFitInput& in);      // register/surface_registration.cpp
LocalFitResult fit_partial_cpd(const LocalFitInput& in);  // register/partial_cpd.cpp
LocalFitResult fit_nicp(const LocalFitInput& in);         // register/nicp.cpp

}  // namespace vfix::reg
