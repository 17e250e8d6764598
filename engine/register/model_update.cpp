#include "register/model_update.hpp"

#include "explore/contact_cloud.hpp"
#include "explore/point_grid.hpp"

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
  o.rigid.method = CpdMethod::rigid;
  o.rigid.w = 0.1;
  o.rigid.scale = false;  // tissue does not grow; a scale would absorb the sag
  o.rigid.normalisation = Normalisation::joint;
  o.rigid.max_iterations = 200;
  o.nonrigid.method = CpdMethod::nonrigid;
  o.nonrigid.w = 0.1;
  // Stiffer than Myronenko's 2 and 2: with X and Y sampled apart the
  // softer field can fold the phantom's top (docs/registration.md).
  o.nonrigid.beta = 3.0;
  o.nonrigid.lambda = 50.0;
  o.nonrigid.normalisation = Normalisation::joint;
  o.nonrigid.max_iterations = 150;
  return o;
}

RegistrationOutcome register_exploration(const std::vector<Vec3>& explore_points,
                                         const std::vector<Vec3>& model_vertices,
                                         const std::vector<Vec3>& model_normals,
                                         const ModelUpdateOptions& options) {
  const bool field = options.nonrigid_method == NonRigid::surface_field;
  if (field && model_normals.size() != model_vertices.size())
    throw std::invalid_argument("register: the surface field needs one normal per model vertex");
  RegistrationOutcome out;
  ModelUpdateReport& r = out.report;
  const auto t0 = Clock::now();
  // P_explore, thinned.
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

  // P_a: the vertices near the exploration, thinned.
  explore::PointGrid near(options.crop);
  for (const Vec3& p : ex) near.insert(p);
  std::vector<Vec3> cropped, cropped_normals;
  for (std::size_t i = 0; i < model_vertices.size(); ++i) {
    if (!near.any_within(model_vertices[i])) continue;
    cropped.push_back(model_vertices[i]);
    if (field) cropped_normals.push_back(model_normals[i]);
  }
  std::vector<Vec3> ya, ya_normals;
  for (uint32_t i : explore::thin_points(cropped, options.model_spacing)) {
    ya.push_back(cropped[i]);
    if (field) ya_normals.push_back(cropped_normals[i]);
  }
  r.model_points = ya.size();
  if (ya.size() < options.min_points) {
    r.error = "only " + std::to_string(ya.size()) + " model vertices lie within " +
              std::to_string(options.crop * 1e3) +
              " mm of the exploration: is it of this model, in the same frame?";
    return out;
  }
  out.model = to_points(ya);

  CpdOptions rigid = options.rigid;
  rigid.method = CpdMethod::rigid;
  rigid.cancel = options.cancel;
  const CpdResult rr = cpd_register(out.explore, out.model, rigid);
  r.rigid_iterations = rr.iterations;
  r.rigid_scale = rr.transform.scale();
  out.transform.rigid = rr.transform;
  if (rr.cancelled) {
    r.error = "cancelled";
    return out;
  }
  out.transform.kind = options.nonrigid_method;
  r.sigma2 = rr.sigma2;
  if (options.nonrigid_method == NonRigid::cpd) {
    r.nonrigid_method = "cpd";
    CpdOptions nr = options.nonrigid;
    nr.method = CpdMethod::nonrigid;
    nr.cancel = options.cancel;
    const CpdResult nrr = cpd_register(out.explore, rr.moved, nr);
    r.nonrigid_iterations = nrr.iterations;
    r.sigma2 = nrr.sigma2;
    r.e_step = nrr.e_step_used;
    r.m_step = nrr.m_step_used;
    out.transform.nonrigid = nrr.transform;
    if (nrr.cancelled) {
      r.error = "cancelled";
      return out;
    }
  } else if (field) {
    r.nonrigid_method = "surface field";
    const SurfaceFieldResult sf = fit_surface_field(
        out.model, to_points(ya_normals), out.explore, rr.transform.rotation(),
        rr.transform.translation(), options.field);
    r.nonrigid_iterations = sf.iterations;
    r.field_rms = sf.rms;
    out.transform.field = sf.field;
  } else {
    r.nonrigid_method = "none";
  }
  r.seconds_register = seconds_since(t0);
  r.ok = true;
  return out;
}

ModelUpdateReport update_model(model::Model& surface, std::span<model::Model* const> curves,
                               std::span<const explore::ExplorationSample> samples,
                               const ModelUpdateOptions& options) {
  ModelUpdateReport r;
  r.surface = surface.name();
  try {
    const model::SurfaceSnapshot* now = surface.surface_now();
    if (now == nullptr || now->mesh == nullptr) {
      r.error = "'" + surface.name() + "' is not a surface model";
      return r;
    }
    for (const explore::ExplorationSample& s : samples) r.contacts += s.in_contact ? 1 : 0;
    r.samples = samples.size();
    const std::vector<Vec3> contacts = explore::contact_cloud(samples, options.explore_spacing);
    const geometry::ClosestMesh& mesh = *now->mesh;
    std::vector<Vec3> normals;
    if (options.nonrigid_method == NonRigid::surface_field) {
      // The outward pseudonormal at each vertex: the closest point of a
      // vertex is the vertex itself.
      normals.reserve(mesh.vertices().size());
      for (const Vec3& v : mesh.vertices()) normals.push_back(now->query->closest(v).normal);
    }
    RegistrationOutcome reg = register_exploration(contacts, mesh.vertices(), normals, options);
    ModelUpdateReport rep = reg.report;
    rep.surface = r.surface;
    rep.samples = r.samples;
    rep.contacts = r.contacts;
    if (!rep.ok) {
      rep.error = "update(" + surface.name() + "): " + rep.error;
      return rep;
    }
    rep.rms_before = rms_to_surface(reg.explore, *now->query);

    const auto t0 = std::chrono::steady_clock::now();
    geometry::TriangleMesh deformed;
    deformed.triangles = mesh.triangles();
    const Points moved = reg.transform.apply(to_points(mesh.vertices()));
    deformed.vertices = to_vectors(moved);
    for (std::size_t i = 0; i < deformed.vertices.size(); ++i)
      rep.max_vertex_motion =
          std::max(rep.max_vertex_motion, (deformed.vertices[i] - mesh.vertices()[i]).norm());
    deformed.triangle_stiffness = now->stiffness;
    std::unique_ptr<model::SurfaceSnapshot> next = model::build_surface(deformed, now->backend);
    rep.rms_after = rms_to_surface(reg.explore, *next->query);
    rep.vertices = deformed.vertices.size();
    rep.triangles = deformed.triangles.size();

    std::vector<std::unique_ptr<model::CurveSnapshot>> next_curves;
    for (model::Model* c : curves) {
      const model::CurveSnapshot* cs = c != nullptr ? c->curve_now() : nullptr;
      if (cs == nullptr) {
        rep.ok = false;
        rep.error = "update(" + surface.name() + "): '" + (c ? c->name() : "?") + "' is not a curve";
        return rep;
      }
      const Points moved_curve = reg.transform.apply(to_points(cs->curve.vertices()));
      const std::vector<Vec3> pts = to_vectors(moved_curve);
      next_curves.push_back(model::build_curve(geometry::Curve::from_polyline(pts), next.get()));
      rep.curves.push_back(c->name());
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
