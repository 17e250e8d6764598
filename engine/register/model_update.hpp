// The live update of the paper's section 4: from a mode's exploration data
// to a deformed model and fixture, swapped in while the loop runs, or
// refused when the registration's result cannot be trusted.
//
//   P_explore        contact points of the exploration (explore/contact_cloud)
//   T2 <- reg::register_sets(P_explore, P_a, method)   (Eq. 2, DReg): by
//                    default `surface` (the robust rigid start, the model
//                    cropped to the data's support after it, the surface
//                    field, the support blend; register/registration.hpp),
//                    or any `live` method of core/register_method.hpp, the
//                    paper's plain CPD (`cpd`) included
//   P_a' = T2(P_a)   (Eq. 3): every vertex of the surface, same triangles
//   C_a' = T2(C_a)   (Eq. 4): every curve defined on the surface
//
// P_a is the whole surface: the exploration covers a patch of it, and the
// method, not the caller, decides which vertices a local fit uses (the
// overlap-aware ones crop to the data's support after the rigid start and
// thin to `model_spacing`; the plain CPD methods use every vertex, as the
// paper does).
//
// The gate: register_sets judges its own result (register/quality.hpp). An
// untrustworthy one (a rigid start that did not converge, displacements the
// residuals do not justify, the model pulled onto the patch, ...) is not
// swapped in: the model and its curves stay at their generation, the report
// says `swapped = false` and why (quality.findings). The update itself did
// not fail (ok = true): the loop goes on with the old model.
//
// The new mesh gets a new closest-point structure (the model's backend:
// vfix's OBB tree, Embree's BVH or CGAL's AABB tree), built here, off the
// haptic thread; then the curves, with their normals from the new surface;
// then each is swapped in (Model::replace_*): a query running during the
// swap finishes on the old snapshot, the next tick sees the new one. The
// surface goes first, so for at most one tick a curve fixture may see the
// new surface and the old curve.
//
// Thread: [modeler]. Allocates; reports errors in the result, never throws.
#pragma once

#include "core/register_method.hpp"
#include "explore/exploration_sample.hpp"
#include "geometry/closest_point.hpp"
#include "geometry/mesh.hpp"
#include "model/model.hpp"
#include "register/cpd.hpp"
#include "register/quality.hpp"
#include "register/registration.hpp"
#include "register/rigid_start.hpp"
#include "register/support.hpp"
#include "register/surface_field.hpp"

#include <atomic>
#include <span>
#include <string>
#include <vector>

namespace vfix::reg {

struct ModelUpdateOptions {
  // The registration method (a `live` one of core/register_method.hpp).
  RegisterMethod method = kDefaultLiveMethod;
  SurfaceFieldOptions field;       // surface
  double explore_spacing = 0.001;  // m, thinning of the contact points
  double model_spacing = 0.001;    // m, thinning of the model vertices a local fit uses
  std::size_t min_points = 50;     // contact points needed to register at all
  RigidStartOptions start;         // the overlap-aware methods' global part
  SupportOptions support;          // crop and blend radii (0: from the scan's spacing)
  CpdOptions cpd;                  // the cpd_* methods (their method forced by `method`)
  QualityOptions quality;          // the gate's thresholds
  int threads = 2;
  const std::atomic<bool>* cancel = nullptr;
};

// Defaults for an exploration of a few centimetres; for the plain CPD
// methods, as the live update always ran them: outliers allowed (w = 0.1:
// the probe's first touches), no scale (tissue does not grow), joint
// normalisation (the scan covers part of the model), a stiff non-rigid
// field (beta 3, lambda 50).
ModelUpdateOptions default_update_options();

struct ModelUpdateReport {
  bool ok = false;
  std::string error;                // why not, naming the model
  std::string surface;              // the surface model updated
  std::vector<std::string> curves;  // the curves carried along
  std::size_t samples = 0, contacts = 0;  // exploration samples, of which in contact
  std::size_t explore_points = 0;   // |P_explore| after thinning
  std::size_t model_points = 0;     // model vertices the method fitted (after its crop and thinning)
  std::size_t vertices = 0, triangles = 0;
  // The rigid start's refinement iterations (0: no start, the cpd_* methods'
  // own rigid step is in nonrigid_iterations), the method's fit's.
  int rigid_iterations = 0, nonrigid_iterations = 0;
  std::string nonrigid_method;      // the local field: "surface field", "cpd", "none"
  double sigma2 = 0;                // m^2, the CPD run's final sigma^2 (the cpd_* methods)
  // m, the contacts' point-to-plane residual on the result over the overlap
  // (quality.fixed_to_moving.rms).
  double field_rms = 0;
  double rigid_scale = 1;           // s of the global part (1 but for a scaled cpd_rigid)
  double seconds_register = 0;      // s, register_sets: start, fit and quality report
  double seconds_build = 0;         // s, the new closest-point structure and curves
  // The paper's registration error: distance of the exploration points to
  // the model, RMS, before (a-priori model) and after (the model now live:
  // the deformed one, or the old one again when the update was refused).
  double rms_before = 0, rms_after = 0;  // m
  double max_vertex_motion = 0;     // m, largest |T2(v) - v| over the mesh (refused too)
  uint64_t generation = 0;          // the surface's generation after the update (unchanged if refused)
  std::string e_step, m_step;       // what the non-rigid step ran
  std::string method;               // the registration method's name (core/register_method.hpp)
  // false when the registration ran (ok) but its result was not trusted:
  // the model stays at its old generation (quality.findings say why).
  bool swapped = false;
  QualityReport quality;
};

// Registers the model to the exploration and computes T2 (no swap): what
// update_model and the tests call.
struct RegistrationOutcome {
  RegistrationTransform transform;  // T2, for any points (the curves)
  Points explore;                   // P_explore, thinned
  RegisterOutcome registration;     // register_sets' own account: start, quality, T2(P_a)
  ModelUpdateReport report;         // ok, method, quality and the figures; no swap yet
};
// The model as a surface: its vertices and triangles; model_normals the
// outward unit normal at each vertex, or empty (taken from the surface);
// model_query a closest-point query on it that outlives the call, or null
// (built here).
RegistrationOutcome register_exploration(const std::vector<Vec3>& explore_points,
                                         const std::vector<Vec3>& model_vertices,
                                         const std::vector<geometry::Triangle>& model_triangles,
                                         const std::vector<Vec3>& model_normals,
                                         const ModelUpdateOptions& options,
                                         const geometry::ClosestPointQuery* model_query = nullptr);

// The whole update: registration, the gate, the new snapshots, the swaps.
ModelUpdateReport update_model(model::Model& surface, std::span<model::Model* const> curves,
                               std::span<const explore::ExplorationSample> samples,
                               const ModelUpdateOptions& options);

}  // namespace vfix::reg
