// The live update of the paper's section 4: from a mode's exploration data
// to a deformed model and fixture, swapped in while the loop runs.
//
//   P_explore        contact points of the exploration (explore/contact_cloud)
//   T2 <- DReg(P_explore, P_a)   (Eq. 2): rigid CPD, then a non-rigid
//                    step from there: by default the surface-constrained
//                    refinement (register/surface_field.hpp, which says why),
//                    or non-rigid CPD as the paper has it (NonRigid::cpd)
//   P_a' = T2(P_a)   (Eq. 3): every vertex of the surface, same triangles
//   C_a' = T2(C_a)   (Eq. 4): every curve defined on the surface
//
// The rigid step first because non-rigid CPD has no rigid part of its own:
// its displacement field y + G(y, Y) W decays to zero away from the
// explored region, so a displaced organ's unexplored back side would stay
// where it was; composed after a rigid alignment it moves with the rest.
//
// P_a is the surface's vertices near the exploration (within `crop` of a
// contact point, after the rigid step), thinned to `model_spacing`: a
// partial scan registers against the part of the model it saw, and a model
// of millions of triangles does not make CPD cost millions of centres.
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

#include "explore/exploration_sample.hpp"
#include "model/model.hpp"
#include "register/cpd.hpp"
#include "register/quality.hpp"
#include "register/surface_field.hpp"

#include <atomic>
#include <span>
#include <string>
#include <vector>

namespace vfix::reg {

enum class NonRigid {
  surface_field,  // rigid CPD, then normal displacements fitted point-to-plane (default)
  cpd,            // rigid CPD, then non-rigid CPD (the paper's DReg)
  none            // rigid CPD only
};

struct ModelUpdateOptions {
  NonRigid nonrigid_method = NonRigid::surface_field;
  SurfaceFieldOptions field;
  double explore_spacing = 0.001;  // m, thinning of the contact points
  double model_spacing = 0.001;    // m, thinning of the model's vertices
  double crop = 0.004;             // m, model vertices farther from every contact point are left out
  std::size_t min_points = 50;     // contact points needed to register at all
  CpdOptions rigid;                // method forced to rigid
  CpdOptions nonrigid;             // method forced to nonrigid
  const std::atomic<bool>* cancel = nullptr;
};

// Defaults for an exploration of a few centimetres: outliers allowed
// (w = 0.1: the probe's first touches, the crop's edge), joint
// normalisation (the scan covers part of the model), a stiff non-rigid CPD
// (beta 3, lambda 50) for NonRigid::cpd.
ModelUpdateOptions default_update_options();

struct ModelUpdateReport {
  bool ok = false;
  std::string error;                // why not, naming the model
  std::string surface;              // the surface model updated
  std::vector<std::string> curves;  // the curves carried along
  std::size_t samples = 0, contacts = 0;  // exploration samples, of which in contact
  std::size_t explore_points = 0;   // |P_explore| after thinning
  std::size_t model_points = 0;     // |P_a| after crop and thinning
  std::size_t vertices = 0, triangles = 0;
  int rigid_iterations = 0, nonrigid_iterations = 0;
  std::string nonrigid_method;      // "surface field", "cpd", "none"
  double sigma2 = 0;                // m^2, the last CPD step's final sigma^2
  double field_rms = 0;             // m, the surface field's point-to-plane residual
  double rigid_scale = 1;           // s of the rigid step
  double seconds_register = 0;      // s, the two CPD runs
  double seconds_build = 0;         // s, the new closest-point structure and curves
  // The paper's registration error: distance of the exploration points to
  // the model, RMS, before (a-priori model) and after (deformed model).
  double rms_before = 0, rms_after = 0;  // m
  double max_vertex_motion = 0;     // m, largest |T2(v) - v| over the mesh
  uint64_t generation = 0;          // the surface's generation after the swap
  std::string e_step, m_step;       // what the non-rigid step ran
  std::string method;               // the registration method's name (core/register_method.hpp)
  // false when the registration ran (ok) but its result was not trusted:
  // the model stays at its old generation (quality.findings say why).
  bool swapped = false;
  QualityReport quality;
};

// T2 as a value that applies to any points: CPD's nonrigid o rigid, or the
// surface field (which carries its own rigid part).
struct ModelTransform {
  NonRigid kind = NonRigid::none;
  CpdTransform rigid, nonrigid;  // cpd, none
  SurfaceField field;            // surface_field
  Points apply(const Points& p) const {
    return kind == NonRigid::surface_field ? field.apply(p) : nonrigid.apply(rigid.apply(p));
  }
  Vec3 apply(const Vec3& p) const {
    return kind == NonRigid::surface_field ? field.apply(p) : nonrigid.apply(rigid.apply(p));
  }
};

// Registers the model to the exploration, computes T2 and the deformed
// geometry (no swap): what `vfix register` and the tests call.
struct RegistrationOutcome {
  ModelTransform transform;
  Points explore, model;  // the point sets registered (P_explore, P_a)
  ModelUpdateReport report;
};
// model_normals: the outward unit normal at each model vertex (needed by
// the surface field; may be empty otherwise).
RegistrationOutcome register_exploration(const std::vector<Vec3>& explore_points,
                                         const std::vector<Vec3>& model_vertices,
                                         const std::vector<Vec3>& model_normals,
                                         const ModelUpdateOptions& options);

// The whole update: registration, the new snapshots, the swaps.
ModelUpdateReport update_model(model::Model& surface, std::span<model::Model* const> curves,
                               std::span<const explore::ExplorationSample> samples,
                               const ModelUpdateOptions& options);

}  // namespace vfix::reg
