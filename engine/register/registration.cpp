#include "register/registration.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <cstdio>
#include <stdexcept>
#include <thread>

#include "explore/point_grid.hpp"
#include "geometry/closest_mesh.hpp"
#include "geometry/coherent_closest.hpp"
#include "register/nicp.hpp"
#include "register/parallel.hpp"
#include "register/partial_cpd.hpp"

namespace vfix::reg {

RegistrationTransform::RegistrationTransform(double s, const Mat3& R, const Vec3& t,
                                             std::shared_ptr<const LocalField> local,
                                             SupportBlend blend)
    : s_(s), R_(R), t_(t), local_(std::move(local)), blend_(std::move(blend)) {}

Vec3 RegistrationTransform::apply(const Vec3& y) const {
  const Vec3 g = global(y);
  if (!local_) return g;
  const double b = blend_.weight(g);
  // b == 0 returns g itself, bit for bit: far from the data only the
  // global part acts (register/support.hpp).
  if (b == 0) return g;
  const Vec3 l = local_->apply(g);
  return b == 1 ? l : Vec3(g + b * (l - g));
}

Points LocalField::apply_all(const Points& g, int threads) const {
  Points out(g.rows(), 3);
  parallel_for(g.rows(), threads, 256, [&](Eigen::Index begin, Eigen::Index end, int) {
    for (Eigen::Index i = begin; i < end; ++i) out.row(i) = apply(Vec3(g.row(i).transpose())).transpose();
  });
  return out;
}

Points RegistrationTransform::apply(const Points& y, int threads) const {
  // g row by row through global(), so that the batch equals apply(Vec3)
  // bit for bit (a matrix product may round differently).
  Points g(y.rows(), 3);
  parallel_for(y.rows(), threads, 1024, [&](Eigen::Index begin, Eigen::Index end, int) {
    for (Eigen::Index i = begin; i < end; ++i) g.row(i) = global(Vec3(y.row(i).transpose())).transpose();
  });
  if (!local_) return g;
  const Points l = local_->apply_all(g, threads);
  if (!blend_.active()) return l;
  // Row for row what apply(Vec3) gives, bit for bit.
  parallel_for(g.rows(), threads, 256, [&](Eigen::Index begin, Eigen::Index end, int) {
    for (Eigen::Index i = begin; i < end; ++i) {
      const Vec3 gi = g.row(i).transpose();
      const double b = blend_.weight(gi);
      if (b == 0) continue;
      g.row(i) = b == 1 ? l.row(i) : Eigen::RowVector3d(gi.transpose() + b * (l.row(i) - gi.transpose()));
    }
  });
  return g;
}

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

bool all_finite(const Points& p) { return p.allFinite(); }

// A CPD transform (affine or non-rigid) as a local field: the plain CPD
// methods have no global part of their own beyond it.
class CpdField final : public LocalField {
 public:
  explicit CpdField(CpdTransform t) : t_(std::move(t)) {}
  Vec3 apply(const Vec3& g) const override { return t_.apply(g); }
  const char* kind() const noexcept override { return "cpd"; }
  Points apply_all(const Points& g, int threads) const override { return t_.apply(g, threads); }

 private:
  CpdTransform t_;
};

std::vector<Vec3> rows(const Points& p) {
  std::vector<Vec3> v(static_cast<std::size_t>(p.rows()));
  for (Eigen::Index i = 0; i < p.rows(); ++i) v[static_cast<std::size_t>(i)] = p.row(i).transpose();
  return v;
}

Points from_rows(const std::vector<Vec3>& v) {
  Points p(static_cast<Eigen::Index>(v.size()), 3);
  for (std::size_t i = 0; i < v.size(); ++i) p.row(static_cast<Eigen::Index>(i)) = v[i].transpose();
  return p;
}

// Vertex areas: a third of each incident triangle's.
Eigen::VectorXd vertex_areas(const Points& v, const std::vector<geometry::Triangle>& tris) {
  Eigen::VectorXd a = Eigen::VectorXd::Zero(v.rows());
  for (const geometry::Triangle& t : tris) {
    const Vec3 p0 = v.row(t[0]).transpose(), p1 = v.row(t[1]).transpose(), p2 = v.row(t[2]).transpose();
    const double third = (p1 - p0).cross(p2 - p0).norm() / 6.0;
    for (uint32_t k : t) a(k) += third;
  }
  return a;
}

std::string fixed2(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", v);
  return b;
}

// The RMS distance between two results over the moving vertices near the
// data (placed by the start within `reach` of a scan point): what choosing
// between them on a cost ratio near 1 risks.
double result_difference(const Points& moving, const Points& placed, const Points& fixed, double reach,
                         const RegistrationTransform& a, const RegistrationTransform& b) {
  std::vector<Vec3> scan = rows(fixed);
  const explore::PointGrid near(reach, scan);
  double sum = 0;
  std::size_t n = 0;
  for (Eigen::Index i = 0; i < moving.rows(); ++i) {
    if (!near.any_within(Vec3(placed.row(i).transpose()))) continue;
    const Vec3 y = moving.row(i).transpose();
    sum += (a.apply(y) - b.apply(y)).squaredNorm();
    ++n;
  }
  return n > 0 ? std::sqrt(sum / static_cast<double>(n)) : 0.0;
}

// The rigid method's two poses apart near the data (the start's placement
// within the support's crop radius of a scan point), RMS.
double placement_difference(const Points& moving, const Points& fixed, const Mat3& R, const Vec3& t,
                            const RegisterOptions& options) {
  const Points placed = (moving * R.transpose()).rowwise() + t.transpose();
  const double reach = support_radii(options.support, median_spacing(fixed)).crop;
  const RegistrationTransform a(1, R, t), b;
  return result_difference(moving, placed, fixed, reach, a, b);
}

std::string check(const RegisterInput& in) {
  if (in.fixed.rows() < 6) return "the fixed set has " + std::to_string(in.fixed.rows()) + " points; at least 6 are needed";
  if (in.moving.rows() < 3) return "the moving set has " + std::to_string(in.moving.rows()) + " points; at least 3 are needed";
  if (!all_finite(in.fixed)) return "the fixed set has a non-finite coordinate";
  if (!all_finite(in.moving)) return "the moving set has a non-finite coordinate";
  if (in.moving_normals.rows() != 0 && in.moving_normals.rows() != in.moving.rows())
    return "moving_normals has " + std::to_string(in.moving_normals.rows()) + " rows for " +
           std::to_string(in.moving.rows()) + " moving points";
  if (in.moving_area.size() != 0 && in.moving_area.size() != in.moving.rows())
    return "moving_area has " + std::to_string(in.moving_area.size()) + " entries for " +
           std::to_string(in.moving.rows()) + " moving points";
  const auto m = static_cast<uint64_t>(in.moving.rows());
  for (const geometry::Triangle& t : in.triangles)
    if (t[0] >= m || t[1] >= m || t[2] >= m) return "a moving triangle indexes past the moving set";
  return {};
}

}  // namespace

RegisterOutcome register_sets(const RegisterInput& in, const RegisterOptions& options) {
  RegisterOutcome out;
  out.method = options.method;
  const auto t0 = Clock::now();
  const RegisterMethodInfo& mi = info(options.method);
  try {
    if (std::string e = check(in); !e.empty()) {
      out.error = e;
      return out;
    }
    auto progress = [&](const char* stage, int it, std::string text) {
      if (options.on_progress) options.on_progress(RegisterProgress{stage, it, std::move(text)});
    };

    // The fixed set, thinned (the live update's contacts arrive dense).
    Points fixed = in.fixed;
    if (options.thin_fixed > 0) {
      const std::vector<Vec3> f = rows(in.fixed);
      std::vector<Vec3> kept;
      for (uint32_t i : explore::thin_points(f, options.thin_fixed)) kept.push_back(f[i]);
      fixed = from_rows(kept);
      if (fixed.rows() < 6) {
        out.error = "the fixed set has " + std::to_string(fixed.rows()) + " points after thinning to " +
                    std::to_string(options.thin_fixed * 1e3) + " mm; at least 6 are needed";
        return out;
      }
    }
    out.fixed_used = static_cast<std::size_t>(fixed.rows());

    // The moving surface: the caller's query, or one built here.
    const bool surface = !in.triangles.empty();
    std::shared_ptr<const geometry::ClosestMesh> mesh;
    std::unique_ptr<geometry::CoherentClosest> built;
    const geometry::ClosestPointQuery* query = in.query;
    if (surface && query == nullptr) {
      geometry::TriangleMesh tm;
      tm.vertices = rows(in.moving);
      tm.triangles = in.triangles;
      mesh = geometry::ClosestMesh::build(tm);
      built = std::make_unique<geometry::CoherentClosest>(mesh);
      query = built.get();
    }
    if (mi.overlap_aware && query == nullptr) {
      out.error = std::string("method ") + mi.name +
                  " needs the moving set as a surface (a mesh: .obj, .stl, .ply); a point cloud registers "
                  "with cpd_rigid, cpd_affine or cpd";
      return out;
    }
    Points normals = in.moving_normals;
    if (normals.rows() == 0 && query != nullptr) {
      normals.resize(in.moving.rows(), 3);
      for (Eigen::Index i = 0; i < in.moving.rows(); ++i)
        normals.row(i) = query->closest(Vec3(in.moving.row(i).transpose())).normal.transpose();
    }
    Eigen::VectorXd area = in.moving_area;
    if (area.size() == 0 && surface) area = vertex_areas(in.moving, in.triangles);

    // The rigid start: the global part of every overlap-aware method, and
    // the placement the quality report judges coverage on for all.
    if (options.rigid_start && query != nullptr) {
      progress("rigid start", 0, "");
      const auto ts = Clock::now();
      out.start = rigid_start(fixed, *query, options.start);
      out.seconds_start = since(ts);
    } else if (mi.overlap_aware) {
      out.error = std::string("method ") + mi.name + " needs the rigid start (it was turned off)";
      return out;
    }
    const bool started = out.start.status != StartStatus::not_run;
    const Mat3 R0 = started ? out.start.R : Mat3::Identity();
    const Vec3 t0g = started ? Vec3(out.start.centre + out.start.t - out.start.R * out.start.centre) : Vec3::Zero();

    double s = 1;
    Mat3 R = Mat3::Identity();
    Vec3 t = Vec3::Zero();
    std::shared_ptr<const LocalField> local;
    bool blend = false;
    std::optional<QualityRigid> placement;
    const auto tf = Clock::now();

    switch (options.method) {
      case RegisterMethod::cpd_rigid:
      case RegisterMethod::cpd_affine:
      case RegisterMethod::cpd: {
        // The paper's CPD on the whole sets, as it always ran; the start
        // only places the quality report's judgement of coverage.
        CpdOptions co = options.cpd;
        co.method = options.method == RegisterMethod::cpd_rigid    ? CpdMethod::rigid
                    : options.method == RegisterMethod::cpd_affine ? CpdMethod::affine
                                                                   : CpdMethod::nonrigid;
        co.threads = options.threads;
        co.cancel = options.cancel;
        if (!co.on_iteration && options.on_progress)
          co.on_iteration = [&](const CpdProgress& p) { progress("cpd", p.iteration, ""); };
        CpdResult r = cpd_register(fixed, in.moving, co);
        out.iterations = r.iterations;
        out.converged = r.converged;
        out.moving_used = static_cast<std::size_t>(in.moving.rows());
        if (r.cancelled) {
          out.error = "cancelled";
          return out;
        }
        if (co.method == CpdMethod::rigid) {
          s = r.transform.scale();
          R = r.transform.rotation();
          t = r.transform.translation();
        } else {
          local = std::make_shared<CpdField>(r.transform);
        }
        if (started)
          placement = QualityRigid{R0, t0g, 1.0};
        else if (co.method == CpdMethod::rigid)
          placement = QualityRigid{R, t, s};
        out.cpd = std::move(r);
        break;
      }
      case RegisterMethod::rigid: {
        // Two candidates, as the fits below: the start's pose and the
        // a-priori pose (the identity), by the start's own trimmed,
        // truncated cost on all scan points.
        out.moving_used = static_cast<std::size_t>(in.moving.rows());
        out.iterations = out.start.refine_iterations;
        out.converged = out.start.refine_converged;
        R = R0;
        t = t0g;
        const bool moved = R0 != Mat3::Identity() || t0g != Vec3::Zero();
        if (started && moved && out.start.apriori_cost > 0 && out.start.cost > 0) {
          const double ratio = out.start.apriori_cost / out.start.cost;
          const bool keep_prior = options.rigid_prior_preference > 0 && ratio <= options.rigid_prior_preference;
          out.apriori_kept = keep_prior;
          out.placement_cost_ratio = keep_prior ? 1.0 : ratio;
          out.alternative_cost_ratio = keep_prior ? 1 / ratio : ratio;
          if (keep_prior) R = Mat3::Identity(), t = Vec3::Zero();
          out.alternative_difference = placement_difference(in.moving, fixed, R0, t0g, options);
          out.detail = std::string("rigid: ") + (keep_prior ? "the a-priori pose kept" : "the rigid start's pose") +
                       " (the a-priori pose's cost " + fixed2(ratio) + " x the start's" +
                       (options.rigid_prior_preference > 0
                            ? std::string(", preference ") + fixed2(options.rigid_prior_preference)
                            : std::string()) +
                       ")";
        }
        placement = QualityRigid{R, t, 1.0};
        break;
      }
      case RegisterMethod::surface:
      case RegisterMethod::partial_cpd:
      case RegisterMethod::nicp: {
        const double spacing = median_spacing(fixed);
        const SupportRadii radii = support_radii(options.support, spacing);
        const double preference = options.method == RegisterMethod::surface ? options.field.prior_preference
                                  : options.method == RegisterMethod::nicp
                                      ? (options.nicp ? options.nicp->prefer_apriori : NicpOptions{}.prefer_apriori)
                                      : (options.partial ? options.partial->prefer_apriori
                                                         : PartialCpdOptions{}.prefer_apriori);
        const bool moved = R0 != Mat3::Identity() || t0g != Vec3::Zero();
        const bool both = preference > 0 && moved;
        // Each candidate's inputs: the start's placement, and the a-priori
        // one (the moving set as given).
        const Points placed = (in.moving * R0.transpose()).rowwise() + t0g.transpose();
        const Points placed_normals = normals * R0.transpose();
        const auto fit = [&](const Points& p, const Points& n, const Mat3& Rs, const Vec3& ts,
                             const RegisterOptions& o) {
          LocalFitInput li{fixed, p, n, area, in.triangles, radii, spacing, o};
          li.start_R = Rs;
          li.start_t = ts;
          LocalFitResult fr;
          try {
            if (options.method == RegisterMethod::surface)
              fr = fit_surface(li);
            else if (options.method == RegisterMethod::partial_cpd)
              fr = fit_partial_cpd(li);
            else
              fr = fit_nicp(li);
          } catch (const std::exception& e) {
            fr = LocalFitResult{};
            fr.error = e.what();
          }
          return fr;
        };
        progress(mi.name, 0, "");
        LocalFitResult start_fit, prior_fit;
        if (both && options.threads > 1) {
          // The two fits are independent: one on a second thread, each with
          // half of the threads; no progress callback from the worker.
          RegisterOptions half = options;
          half.threads = std::max(1, options.threads / 2);
          half.on_progress = nullptr;
          std::thread worker([&] { prior_fit = fit(in.moving, normals, Mat3::Identity(), Vec3::Zero(), half); });
          start_fit = fit(placed, placed_normals, R0, t0g, half);
          worker.join();
        } else {
          start_fit = fit(placed, placed_normals, R0, t0g, options);
          if (both) prior_fit = fit(in.moving, normals, Mat3::Identity(), Vec3::Zero(), options);
        }
        const bool use_prior = prior_fit.ok && (!start_fit.ok || prior_fit.cost <= preference * start_fit.cost);
        const SupportBlend support_blend(fixed, radii.inner, radii.outer);  // its tree shared by copies
        LocalFitResult& fr = use_prior ? prior_fit : start_fit;
        if (!fr.ok) {
          out.error = fr.error;
          return out;
        }
        // The kept fit's global part: its own rigid refinement composed
        // onto the placement it started from.
        const Mat3 Rb = use_prior ? Mat3::Identity() : R0;
        const Vec3 tb = use_prior ? Vec3::Zero() : t0g;
        R = fr.R * Rb;
        t = fr.R * tb + fr.t;
        local = fr.field;
        blend = fr.blend && local != nullptr;
        out.iterations = start_fit.iterations + prior_fit.iterations;
        out.converged = fr.converged;
        out.fixed_used = fr.fixed_used != 0 ? fr.fixed_used : out.fixed_used;
        out.moving_used = fr.moving_used;
        out.cpd = std::move(fr.cpd);
        out.apriori_kept = use_prior;
        std::string choice = use_prior ? "from the a-priori pose (the rigid start undone" : "from the rigid start's pose";
        if (start_fit.ok && prior_fit.ok && fr.cost > 0) {
          const LocalFitResult& other = use_prior ? start_fit : prior_fit;
          const Mat3 Ro = other.R * (use_prior ? R0 : Mat3::Identity());
          const Vec3 to = other.R * (use_prior ? t0g : Vec3::Zero()) + other.t;
          out.alternative_cost_ratio = other.cost / fr.cost;
          const RegistrationTransform mine(s, R, t, local, support_blend);
          const RegistrationTransform theirs(1, Ro, to, other.field, support_blend);
          out.alternative_difference = result_difference(in.moving, placed, fixed, radii.crop, mine, theirs);
          const double ratio = start_fit.cost > 0 ? prior_fit.cost / start_fit.cost : 0;
          choice += std::string(use_prior ? "; the a-priori placement's" : " (the a-priori pose's") + " cost " +
                    fixed2(ratio) + " x the start's, preference " + fixed2(preference) + ")";
        } else if (use_prior) {
          choice += ")";
        }
        if (!prior_fit.ok && both) choice += " (the a-priori pose's fit failed: " + prior_fit.error + ")";
        out.detail = fr.detail + "; " + choice;
        // The placement's justification, by the start's own measure for
        // every method (the fits' costs differ in kind: nicp's is capped at
        // 1 mm, which squeezes a real misplacement's ratio into 2-20).
        if (use_prior)
          out.placement_cost_ratio = 1;
        else if (started && moved && out.start.apriori_cost > 0)
          out.placement_cost_ratio =
              out.start.apriori_cost /
              std::max(R == R0 && t == t0g ? out.start.cost : pose_cost(fixed, *query, R, t, options.start), 1e-30);
        placement = QualityRigid{R, t, 1.0};
        if (blend) out.transform = RegistrationTransform(s, R, t, local, support_blend);
        break;
      }
    }
    out.seconds_fit = since(tf);
    if (!blend) out.transform = RegistrationTransform(s, R, t, local);
    out.moved = out.transform.apply(in.moving, options.threads);

    // The report, for every method alike.
    const auto tq = Clock::now();
    QualityInput qi;
    qi.fixed = &fixed;
    qi.moving_before = &in.moving;
    qi.moving_after = &out.moved;
    qi.areas = area.size() != 0 ? &area : nullptr;
    qi.rigid = placement;
    qi.start.run = started;
    qi.start.converged = out.start.status == StartStatus::converged;
    qi.start.status = name(out.start.status);
    qi.start.detail = out.start.detail;
    qi.overlap_aware = mi.overlap_aware;
    qi.converged = out.converged;
    qi.alternative_cost_ratio = out.alternative_cost_ratio;
    qi.alternative_difference = out.alternative_difference;
    qi.placement_cost_ratio = out.placement_cost_ratio;
    out.quality = assess_quality(qi, options.quality);
    out.seconds_quality = since(tq);
    out.seconds = since(t0);
    out.ok = true;
    return out;
  } catch (const std::exception& e) {
    out.ok = false;
    out.error = e.what();
    return out;
  }
}

}  // namespace vfix::reg
