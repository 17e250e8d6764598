#include "register/model_update.hpp"

#include "explore/contact_cloud.hpp"
#include "explore/point_grid.hpp"
#include "geometry/closest_mesh.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <stdexcept>

namespace vfix::reg {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

Points to_points(const std::vector<Vec3>& v) {
  Points p(static_cast<Eigen::Index>(v.size()), 3);
  for (std::size_t i = 0; i < v.size(); ++i) p.row(static_cast<Eigen::Index>(i)) = v[i].transpose();
  return p;
}

std::vector<Vec3> to_vectors(const Points& p) {
  std::vector<Vec3> v(static_cast<std::size_t>(p.rows()));
  for (Eigen::Index i = 0; i < p.rows(); ++i) v[static_cast<std::size_t>(i)] = p.row(i).transpose();
  return v;
}

// RMS distance of `points` to the surface answered by `query`.
double rms_to_surface(const Points& points, const geometry::ClosestPointQuery& query) {
  double sum = 0;
  Eigen::Index n = 0;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const geometry::ClosestPoint cp = query.closest(Vec3(points.row(i).transpose()));
    if (!cp.valid()) continue;
    sum += cp.distance * cp.distance;
    ++n;
  }
  return n > 0 ? std::sqrt(sum / static_cast<double>(n)) : 0.0;
}

}  // namespace

ModelUpdateOptions default_update_options() {
  ModelUpdateOptions o;
  o.cpd.w = 0.1;
  o.cpd.scale = false;  // tissue does not grow; a scale would absorb the sag
  o.cpd.normalisation = Normalisation::joint;
  // Stiffer than Myronenko's 2 and 2: with X and Y sampled apart the
  // softer field can fold the phantom's top (docs/registration.md).
  o.cpd.beta = 3.0;
  o.cpd.lambda = 50.0;
  o.cpd.max_iterations = 200;
  // The surface method's two candidates (the rigid start's pose and the
  // a-priori pose) fit an exploration of the phantom about equally (cost
  // ratio 1.3-1.7 in the pipeline tests), and there the start is right:
  // the simulated tissue has a 2 deg / 1.8 mm rigid part. The CLI's prior
  // (5: keep the a-priori pose unless the start fits five times better) is
  // what the partial-scan benchmark's bends and fields want; on the phantom
  // it leaves the rigid part and the updated path 1.6 mm off, against 0.65
  // mm. The data cannot tell the two apart, so this is a prior, stated in
  // docs/registration.md with what each costs where.
  o.field.prior_preference = 1;
  // By the same prior the live update trusts the start's placement where the
  // data prefer it at all: the phantom's 2 deg / 1.8 mm costs the a-priori
  // pose only 15-16 x the start's (placement-unjustified's 30 is the CLI's,
  // from the benchmark, where deformations read as motions reach 45 x).
  o.quality.placement_ratio = 0;
  return o;
}

RegistrationOutcome register_exploration(const std::vector<Vec3>& explore_points,
                                         const std::vector<Vec3>& model_vertices,
                                         const std::vector<geometry::Triangle>& model_triangles,
                                         const std::vector<Vec3>& model_normals,
                                         const ModelUpdateOptions& options,
                                         const geometry::ClosestPointQuery* model_query) {
  if (!model_normals.empty() && model_normals.size() != model_vertices.size())
    throw std::invalid_argument("register: " + std::to_string(model_normals.size()) + " normals for " +
                                std::to_string(model_vertices.size()) + " model vertices");
  RegistrationOutcome out;
  ModelUpdateReport& r = out.report;
  r.method = name(options.method);
  // P_explore, thinned here rather than by register_sets (thin_fixed): the
  // count decides whether to register at all.
  std::vector<Vec3> ex;
  for (uint32_t i : explore::thin_points(explore_points, options.explore_spacing))
    ex.push_back(explore_points[i]);
  r.explore_points = ex.size();
  if (ex.size() < options.min_points) {
    r.error = "the exploration has " + std::to_string(ex.size()) +
              " contact points after thinning, fewer than the " +
              std::to_string(options.min_points) + " a registration needs";
    return out;
  }
  out.explore = to_points(ex);

  RegisterInput in;
  in.fixed = out.explore;
  in.moving = to_points(model_vertices);
  in.triangles = model_triangles;
  in.query = model_query;
  if (!model_normals.empty()) in.moving_normals = to_points(model_normals);

  RegisterOptions ro;
  ro.method = options.method;
  ro.start = options.start;
  ro.support = options.support;
  ro.cpd = options.cpd;
  ro.field = options.field;
  ro.quality = options.quality;
  ro.thin_fixed = 0;  // thinned above, to explore_spacing
  ro.thin_moving = options.model_spacing;
  ro.threads = options.threads;
  ro.cancel = options.cancel;
  out.registration = register_sets(in, ro);
  const RegisterOutcome& o = out.registration;
  r.seconds_register = o.seconds;
  if (!o.ok) {
    r.error = o.error;
    return out;
  }
  out.transform = o.transform;
  r.model_points = o.moving_used;
  r.rigid_iterations = o.start.status != StartStatus::not_run ? o.start.refine_iterations : 0;
  r.nonrigid_iterations = o.iterations;
  r.nonrigid_method = o.transform.local_kind();
  r.rigid_scale = o.transform.scale();
  r.field_rms = o.quality.fixed_to_moving.rms;
  if (o.cpd) {
    r.sigma2 = o.cpd->sigma2;
    r.e_step = o.cpd->e_step_used;
    r.m_step = o.cpd->m_step_used;
  }
  r.quality = o.quality;
  r.ok = true;
  return out;
}

ModelUpdateReport update_model(model::Model& surface, std::span<model::Model* const> curves,
                               std::span<const explore::ExplorationSample> samples,
                               const ModelUpdateOptions& options) {
  ModelUpdateReport r;
  r.surface = surface.name();
  r.method = name(options.method);
  try {
    const model::SurfaceSnapshot* now = surface.surface_now();
    if (now == nullptr || now->mesh == nullptr) {
      r.error = "update(" + surface.name() + "): '" + surface.name() + "' is not a surface model";
      return r;
    }
    // The curves first: a misnamed one fails the update before any work.
    std::vector<const model::CurveSnapshot*> curve_now;
    for (model::Model* c : curves) {
      const model::CurveSnapshot* cs = c != nullptr ? c->curve_now() : nullptr;
      if (cs == nullptr) {
        r.error = "update(" + surface.name() + "): '" + (c ? c->name() : "?") + "' is not a curve";
        return r;
      }
      curve_now.push_back(cs);
      r.curves.push_back(c->name());
    }
    for (const explore::ExplorationSample& s : samples) r.contacts += s.in_contact ? 1 : 0;
    r.samples = samples.size();
    r.generation = surface.generation();
    const std::vector<Vec3> contacts = explore::contact_cloud(samples, options.explore_spacing);
    const geometry::ClosestMesh& mesh = *now->mesh;
    // The outward pseudonormal at each vertex (the closest point of a vertex
    // is the vertex itself), and the snapshot's own query: register_sets
    // rebuilds neither.
    std::vector<Vec3> normals;
    normals.reserve(mesh.vertices().size());
    for (const Vec3& v : mesh.vertices()) normals.push_back(now->query->closest(v).normal);
    RegistrationOutcome reg =
        register_exploration(contacts, mesh.vertices(), mesh.triangles(), normals, options, now->query.get());
    ModelUpdateReport rep = std::move(reg.report);
    rep.surface = r.surface;
    rep.curves = r.curves;
    rep.samples = r.samples;
    rep.contacts = r.contacts;
    rep.generation = r.generation;
    rep.vertices = mesh.vertices().size();
    rep.triangles = mesh.triangles().size();
    if (!rep.ok) {
      rep.error = "update(" + surface.name() + "): " + rep.error;
      return rep;
    }
    rep.rms_before = rms_to_surface(reg.explore, *now->query);
    const Points& moved = reg.registration.moved;
    for (std::size_t i = 0; i < mesh.vertices().size(); ++i)
      rep.max_vertex_motion = std::max(
          rep.max_vertex_motion,
          (Vec3(moved.row(static_cast<Eigen::Index>(i)).transpose()) - mesh.vertices()[i]).norm());

    // The gate: an untrustworthy result is not swapped in. The loop keeps
    // the old model (and its curves), and the report says why.
    if (!rep.quality.trustworthy) {
      rep.rms_after = rep.rms_before;
      rep.swapped = false;
      return rep;
    }

    const auto t0 = std::chrono::steady_clock::now();
    geometry::TriangleMesh deformed;
    deformed.triangles = mesh.triangles();
    deformed.vertices = to_vectors(moved);
    deformed.triangle_stiffness = now->stiffness;
    std::unique_ptr<model::SurfaceSnapshot> next = model::build_surface(deformed, now->backend);
    rep.rms_after = rms_to_surface(reg.explore, *next->query);

    std::vector<std::unique_ptr<model::CurveSnapshot>> next_curves;
    for (const model::CurveSnapshot* cs : curve_now) {
      const Points moved_curve = reg.transform.apply(to_points(cs->curve.vertices()), options.threads);
      const std::vector<Vec3> pts = to_vectors(moved_curve);
      next_curves.push_back(model::build_curve(geometry::Curve::from_polyline(pts), next.get()));
    }
    rep.seconds_build = seconds_since(t0);

    // The swaps: from here on the haptic thread's next query sees the
    // deformed model.
    surface.replace_surface(std::move(next));
    for (std::size_t i = 0; i < next_curves.size(); ++i)
      curves[i]->replace_curve(std::move(next_curves[i]));
    rep.generation = surface.generation();
    rep.swapped = true;
    return rep;
  } catch (const std::exception& e) {
    r.ok = false;
    r.error = "update(" + surface.name() + "): " + e.what();
    return r;
  }
}

}  // namespace vfix::reg
