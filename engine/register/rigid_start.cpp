#include "register/rigid_start.hpp"

#include <nlopt.h>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

namespace vfix::reg {

const char* name(StartStatus s) noexcept {
  switch (s) {
    case StartStatus::converged: return "converged";
    case StartStatus::ambiguous: return "ambiguous";
    case StartStatus::on_bound: return "on_bound";
    case StartStatus::poor_fit: return "poor_fit";
    case StartStatus::not_run: return "not_run";
  }
  return "unknown";
}

const char* name(StartAlgorithm a) noexcept {
  switch (a) {
    case StartAlgorithm::mlsl_lds_bobyqa: return "mlsl_lds_bobyqa";
    case StartAlgorithm::direct_l: return "direct_l";
    case StartAlgorithm::crs2_lm: return "crs2_lm";
    case StartAlgorithm::local_only: return "local_only";
  }
  return "unknown";
}

namespace {

using Clock = std::chrono::steady_clock;

Mat3 rotation_of(const Vec3& w) {
  const double a = w.norm();
  if (a < 1e-300) return Mat3::Identity();
  return Eigen::AngleAxisd(a, w / a).toRotationMatrix();
}

Vec3 rotation_vector(const Mat3& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

// The pose as the inverse map the queries need: A(x) = Ri x + b takes a
// scan point into the model frame. T(y) = R (y - c) + c + t gives Ri = R^T,
// b = c - R^T (c + t).
struct Pose {
  Mat3 R = Mat3::Identity();
  Vec3 t = Vec3::Zero();
};

struct Inverse {
  Mat3 Ri;
  Vec3 b;
};

Inverse inverse_of(const Pose& p, const Vec3& c) {
  return {p.R.transpose(), c - p.R.transpose() * (c + p.t)};
}

Pose pose_of(const Inverse& a, const Vec3& c) {
  Pose p;
  p.R = a.Ri.transpose();
  p.t = p.R * (c - a.b) - c;
  return p;
}

// The scan points with a query state each: a point's consecutive queries
// (evaluations of nearby poses) are coherent, which is what the
// CoherentClosest walk is for.
struct PointSet {
  std::vector<Vec3> x;
  std::vector<geometry::QueryState> state;
};

PointSet make_set(std::vector<Vec3> pts) {
  PointSet s;
  s.state.resize(pts.size());
  s.x = std::move(pts);
  return s;
}

// Farthest-point subsample: spreads the global phase's points over the
// whole patch, so a dense corner of the scan does not dominate the cost.
std::vector<Vec3> farthest_points(const std::vector<Vec3>& all, const Vec3& c, int count) {
  const size_t n = all.size();
  if (count <= 0 || static_cast<size_t>(count) >= n) return all;
  std::vector<double> d2(n, std::numeric_limits<double>::infinity());
  size_t next = 0;
  double best = -1;
  for (size_t i = 0; i < n; ++i) {  // start from the point farthest from the centroid: deterministic
    const double d = (all[i] - c).squaredNorm();
    if (d > best) best = d, next = i;
  }
  std::vector<Vec3> out;
  out.reserve(static_cast<size_t>(count));
  for (int k = 0; k < count; ++k) {
    out.push_back(all[next]);
    const Vec3 p = all[next];
    size_t arg = 0;
    double far = -1;
    for (size_t i = 0; i < n; ++i) {
      d2[i] = std::min(d2[i], (all[i] - p).squaredNorm());
      if (d2[i] > far) far = d2[i], arg = i;
    }
    next = arg;
  }
  return out;
}

// Trimmed, truncated mean of squared distances: the (1 - trim) smallest of
// min(d^2, cap^2). `d2` is scratch, reordered.
double trimmed_cost(std::vector<double>& d2, double trim, double cap) {
  const double cap2 = cap * cap;
  for (double& v : d2) v = std::min(v, cap2);
  const size_t keep = std::max<size_t>(1, static_cast<size_t>(std::ceil((1.0 - trim) * static_cast<double>(d2.size()))));
  if (keep < d2.size()) std::nth_element(d2.begin(), d2.begin() + static_cast<std::ptrdiff_t>(keep - 1), d2.end());
  double s = 0;
  for (size_t i = 0; i < keep; ++i) s += d2[i];
  return s / static_cast<double>(keep);
}

struct Context {
  const geometry::ClosestPointQuery* query = nullptr;
  const RigidStartOptions* o = nullptr;
  Vec3 c = Vec3::Zero();
  double box_angle = 0, box_offset = 0;  // half-widths of the NLopt box
  PointSet* sub = nullptr;
  std::vector<double> d2;
  struct Sample {
    double p[6];
    double f;
  };
  std::vector<Sample> log;  // every global evaluation: the candidates are picked from it
  int evaluations = 0;
};

Pose pose_from_box(const double* p, const Context& ctx) {
  Pose q;
  q.R = rotation_of(Vec3(p[0], p[1], p[2]) * ctx.box_angle);
  q.t = Vec3(p[3], p[4], p[5]) * ctx.box_offset;
  return q;
}

double cost_at(const Pose& pose, PointSet& s, const Context& ctx, std::vector<double>& d2, double cap) {
  const Inverse a = inverse_of(pose, ctx.c);
  d2.resize(s.x.size());
  for (size_t i = 0; i < s.x.size(); ++i) {
    const geometry::ClosestPoint cp = ctx.query->closest(Vec3(a.Ri * s.x[i] + a.b), s.state[i]);
    d2[i] = cp.valid() ? cp.distance * cp.distance : cap * cap;
  }
  return trimmed_cost(d2, ctx.o->trim, cap);
}

double objective(unsigned n, const double* p, double* grad, void* data) {
  (void)n;
  (void)grad;  // derivative-free algorithms only
  auto& ctx = *static_cast<Context*>(data);
  ++ctx.evaluations;
  const double f = cost_at(pose_from_box(p, ctx), *ctx.sub, ctx, ctx.d2, ctx.o->truncate);
  Context::Sample s;
  std::copy(p, p + 6, s.p);
  s.f = f;
  ctx.log.push_back(s);
  return f;
}

bool same_minimum(const Pose& a, const Pose& b, const RigidStartOptions& o) {
  const double angle = Eigen::AngleAxisd(a.R * b.R.transpose()).angle();
  return angle < o.distinct_angle && (a.t - b.t).norm() < o.distinct_offset;
}

struct Refined {
  Pose pose;
  double cost = 0;   // trimmed, truncated at `truncate`, on the set refined
  double rms = 0;    // of the kept residuals
  int iterations = 0;
  bool converged = false;
};

// A refined pose into the list of distinct minima: a pose at the same
// minimum as one listed replaces every such entry it beats; otherwise it is
// added.
void merge_minimum(std::vector<Refined>& minima, const Refined& r, const RigidStartOptions& o) {
  bool dup = false;
  for (Refined& q : minima)
    if (same_minimum(r.pose, q.pose, o)) {
      dup = true;
      if (r.cost < q.cost) q = r;
    }
  if (!dup) minima.push_back(r);
}

// Trimmed point-to-plane Gauss-Newton ICP. The step moves the scan points in
// the model frame, q' = q + w x (q - c) + v, and composes onto the inverse
// map; the inlier distance shrinks with the fit (2.5 x the trimmed RMS, not
// below refine_truncate) so that a start a few mm off still has inliers.
// With rotate = false only the translation moves: the a-priori
// orientation's own minimum, for the tie rule (on a faceted sphere a full
// ICP from the identity slides into a facet's minimum degrees away).
Refined refine(const Pose& start, PointSet& s, const Context& ctx, int max_iterations, bool rotate = true) {
  const RigidStartOptions& o = *ctx.o;
  Inverse a = inverse_of(start, ctx.c);
  const size_t n = s.x.size();
  std::vector<Vec3> q(n), p(n), nrm(n);
  std::vector<double> d(n), sorted(n);
  Refined r;
  double gate = o.truncate;
  for (int it = 0; it < max_iterations; ++it) {
    for (size_t i = 0; i < n; ++i) {
      q[i] = a.Ri * s.x[i] + a.b;
      const geometry::ClosestPoint cp = ctx.query->closest(q[i], s.state[i]);
      if (!cp.valid()) {
        d[i] = std::numeric_limits<double>::infinity();
        continue;
      }
      p[i] = cp.point;
      nrm[i] = cp.normal;
      d[i] = cp.distance;
    }
    sorted = d;
    const size_t keep = std::max<size_t>(6, static_cast<size_t>(std::ceil((1.0 - o.trim) * static_cast<double>(n))));
    const size_t k = std::min(keep, n) - 1;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(k), sorted.end());
    const double trim_d = sorted[k];
    Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
    double ss = 0;
    size_t used = 0;
    for (size_t i = 0; i < n; ++i) {
      if (!(d[i] <= trim_d) || d[i] > gate) continue;
      const Vec3 arm = q[i] - ctx.c;
      Eigen::Matrix<double, 6, 1> J;
      J.head<3>() = arm.cross(nrm[i]);
      J.tail<3>() = nrm[i];
      const double res = nrm[i].dot(q[i] - p[i]);
      H.noalias() += J * J.transpose();
      g.noalias() += J * res;
      ss += d[i] * d[i];
      ++used;
    }
    r.iterations = it + 1;
    if (used < 6) break;
    r.rms = std::sqrt(ss / static_cast<double>(used));
    gate = std::max(o.refine_truncate, 2.5 * r.rms);
    // A whisper of damping: on a sphere or a plane some directions have no
    // data at all, and they must stay where they are, not go to infinity.
    const double damp = 1e-9 * (H.trace() + 1e-30);
    for (int j = 0; j < 6; ++j) H(j, j) += damp;
    Eigen::Matrix<double, 6, 1> step = Eigen::Matrix<double, 6, 1>::Zero();
    if (rotate)
      step = -H.ldlt().solve(g);
    else
      step.tail<3>() = -H.bottomRightCorner<3, 3>().ldlt().solve(g.tail<3>());
    if (!step.allFinite()) break;
    const Mat3 Rd = rotation_of(step.head<3>());
    const Vec3 v = step.tail<3>();
    a.Ri = Rd * a.Ri;
    a.b = Rd * (a.b - ctx.c) + ctx.c + v;
    if (step.head<3>().norm() < 1e-5 && v.norm() < 1e-5) {  // 0.0006 deg, 0.01 mm: far below the noise
      r.converged = true;
      break;
    }
  }
  r.pose = pose_of(a, ctx.c);
  std::vector<double> d2;
  r.cost = cost_at(r.pose, s, ctx, d2, o.truncate);
  return r;
}

bool options_ok(const RigidStartOptions& o, std::string& why) {
  auto bad = [&](const char* field, const char* expected) {
    why = std::string("rigid start: option ") + field + " must be " + expected;
    return false;
  };
  if (!(o.max_angle > 0 && o.max_angle <= 3.0)) return bad("max_angle", "in (0, 3] rad");
  if (!(o.max_offset > 0 && std::isfinite(o.max_offset))) return bad("max_offset", "> 0 m");
  if (!(o.trim >= 0 && o.trim <= 0.9)) return bad("trim", "in [0, 0.9]");
  if (!(o.truncate > 0 && std::isfinite(o.truncate))) return bad("truncate", "> 0 m");
  if (o.global_points < 16) return bad("global_points", ">= 16");
  if (o.max_evaluations < 50) return bad("max_evaluations", ">= 50");
  if (!(o.max_seconds >= 0)) return bad("max_seconds", ">= 0 s");
  if (o.candidates < 1) return bad("candidates", ">= 1");
  if (!(o.refine_truncate > 0)) return bad("refine_truncate", "> 0 m");
  if (o.max_refine_iterations < 1) return bad("max_refine_iterations", ">= 1");
  if (!(o.inlier_distance > 0)) return bad("inlier_distance", "> 0 m");
  if (!(o.ambiguity_ratio >= 1)) return bad("ambiguity_ratio", ">= 1");
  return true;
}

std::string mm(double m) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f mm", m * 1e3);
  return buf;
}

std::string deg(double rad) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f deg", rad * 180.0 / 3.14159265358979323846);
  return buf;
}

}  // namespace

RigidStartResult rigid_start(const Points& fixed, const geometry::ClosestPointQuery& moving,
                             const RigidStartOptions& o) {
  const Clock::time_point t0 = Clock::now();
  RigidStartResult res;
  auto done = [&](RigidStartResult& r) -> RigidStartResult& {
    r.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    return r;
  };
  if (!options_ok(o, res.detail)) return done(res);
  std::vector<Vec3> all;
  all.reserve(static_cast<size_t>(fixed.rows()));
  for (Eigen::Index i = 0; i < fixed.rows(); ++i) {
    const Vec3 x = fixed.row(i).transpose();
    if (x.allFinite()) all.push_back(x);
  }
  if (all.size() < 6) {
    res.detail = "rigid start: " + std::to_string(all.size()) + " finite scan points; at least 6 are needed";
    return done(res);
  }
  Vec3 c = Vec3::Zero();
  for (const Vec3& x : all) c += x;
  c /= static_cast<double>(all.size());
  res.centre = c;

  Context ctx;
  ctx.query = &moving;
  ctx.o = &o;
  ctx.c = c;
  // The box holds the balls with 10 % to spare, so a true pose at the
  // stated range is not flagged on_bound.
  ctx.box_angle = 1.1 * o.max_angle;
  ctx.box_offset = 1.1 * o.max_offset;
  PointSet sub = make_set(farthest_points(all, c, o.global_points));
  ctx.sub = &sub;
  ctx.log.reserve(static_cast<size_t>(o.max_evaluations) + 64);

  // 1. The global phase, in the unit box.
  if (o.algorithm != StartAlgorithm::local_only) {
    const nlopt_algorithm alg = o.algorithm == StartAlgorithm::direct_l ? NLOPT_GN_DIRECT_L
                                : o.algorithm == StartAlgorithm::crs2_lm ? NLOPT_GN_CRS2_LM
                                                                         : NLOPT_G_MLSL_LDS;
    nlopt_opt opt = nlopt_create(alg, 6);
    nlopt_opt local = nullptr;
    if (opt == nullptr) {
      res.detail = "rigid start: NLopt could not start";
      return done(res);
    }
    const double lb[6] = {-1, -1, -1, -1, -1, -1};
    const double ub[6] = {1, 1, 1, 1, 1, 1};
    nlopt_set_lower_bounds(opt, lb);
    nlopt_set_upper_bounds(opt, ub);
    nlopt_set_min_objective(opt, objective, &ctx);
    nlopt_set_maxeval(opt, o.max_evaluations);
    if (o.max_seconds > 0) nlopt_set_maxtime(opt, o.max_seconds);
    if (alg == NLOPT_G_MLSL_LDS) {
      local = nlopt_create(NLOPT_LN_BOBYQA, 6);
      // Local searches to about 0.5 deg / 0.5 mm: the ICP refinement does the rest.
      const double xtol = 0.5 * 3.14159265358979323846 / 180.0 / ctx.box_angle;
      double xt[6];
      for (int j = 0; j < 3; ++j) xt[j] = xtol, xt[j + 3] = 0.0005 / ctx.box_offset;
      nlopt_set_xtol_abs(local, xt);
      nlopt_set_maxeval(local, 150);
      const double step[6] = {0.15, 0.15, 0.15, 0.15, 0.15, 0.15};
      nlopt_set_initial_step(local, step);
      nlopt_set_local_optimizer(opt, local);
    }
    // The same search on every run (CRS2's population and MLSL's
    // tie-breaks draw from NLopt's generator; NLopt keeps it per thread).
    nlopt_srand(1);
    double x[6] = {0, 0, 0, 0, 0, 0};
    double fbest = 0;
    const nlopt_result rc = nlopt_optimize(opt, x, &fbest);
    nlopt_destroy(opt);
    if (local != nullptr) nlopt_destroy(local);
    res.evaluations = ctx.evaluations;
    if (rc < 0 && rc != NLOPT_ROUNDOFF_LIMITED && ctx.log.empty()) {
      res.detail = "rigid start: NLopt failed (code " + std::to_string(static_cast<int>(rc)) + ")";
      return done(res);
    }
  }

  // 2. Candidates: the identity (the a-priori placement) and the best
  // evaluations that are distinct from each other.
  std::vector<Pose> cand;
  cand.push_back(Pose{});
  std::sort(ctx.log.begin(), ctx.log.end(), [](const Context::Sample& a, const Context::Sample& b) { return a.f < b.f; });
  for (const Context::Sample& s : ctx.log) {
    if (static_cast<int>(cand.size()) > o.candidates) break;
    const Pose p = pose_from_box(s.p, ctx);
    bool dup = false;
    for (const Pose& q : cand) dup = dup || same_minimum(p, q, o);
    if (!dup) cand.push_back(p);
  }
  std::vector<Refined> coarse;
  for (const Pose& p : cand) merge_minimum(coarse, refine(p, sub, ctx, 12), o);
  res.local_searches = static_cast<int>(cand.size());
  std::sort(coarse.begin(), coarse.end(), [](const Refined& a, const Refined& b) { return a.cost < b.cost; });

  // The best three on all points (and the identity's minimum, if the
  // a-priori placement is among the coarse minima: the tie rule needs it).
  PointSet full = make_set(all);
  std::vector<Refined> fine;
  for (size_t k = 0; k < coarse.size(); ++k) {
    const bool is_identity = same_minimum(coarse[k].pose, Pose{}, o);
    // Only contenders: a coarse minimum far worse than the best cannot come
    // within the ambiguity ratio on all points (the sets sample one patch).
    const bool contender = k == 0 || coarse[k].cost < 3 * o.ambiguity_ratio * coarse[0].cost;
    if (!contender || (k >= 3 && !(o.prefer_identity && is_identity))) continue;
    merge_minimum(fine, refine(coarse[k].pose, full, ctx, o.max_refine_iterations), o);
  }
  if (o.prefer_identity)  // the a-priori orientation's minimum, translation only
    merge_minimum(fine, refine(refine(Pose{}, sub, ctx, 12, false).pose, full, ctx, o.max_refine_iterations, false),
                  o);
  std::sort(fine.begin(), fine.end(), [](const Refined& a, const Refined& b) { return a.cost < b.cost; });
  res.distinct_minima = static_cast<int>(fine.size());
  if (fine.empty()) {
    res.detail = "rigid start: no candidate could be refined (no scan point near the model)";
    res.status = StartStatus::poor_fit;
    return done(res);
  }

  // 3. The verdict. Ambiguity before the bound: on a symmetric patch the
  // best of the equal minima may lie anywhere, the edge included.
  const double best_cost = fine[0].cost;
  const auto tie = [&](const Refined& r) { return r.cost < o.ambiguity_ratio * std::max(best_cost, 1e-30); };
  size_t chosen = 0;
  bool identity_tie = false;
  if (o.prefer_identity)
    for (size_t k = 0; k < fine.size(); ++k)
      if (tie(fine[k]) && same_minimum(fine[k].pose, Pose{}, o)) {
        chosen = k;
        identity_tie = k != 0;
        break;
      }
  const Refined& win = fine[chosen];
  double second = 0;
  for (size_t k = 0; k < fine.size(); ++k)
    if (k != chosen && (second == 0 || fine[k].cost < second)) second = fine[k].cost;
  if (second == 0)  // no other contender: the best other coarse minimum, on the subsample
    for (const Refined& q : coarse)
      if (!same_minimum(q.pose, win.pose, o)) {
        second = q.cost;
        break;
      }
  res.R = win.pose.R;
  res.t = win.pose.t;
  res.cost = win.cost;
  res.second_cost = second;
  res.rms = win.rms;
  res.refine_iterations = win.iterations;
  res.refine_converged = win.converged;
  const Vec3 w = rotation_vector(win.pose.R);
  res.angle = w.norm();
  {
    const Inverse a = inverse_of(win.pose, c);
    size_t in = 0;
    for (size_t i = 0; i < full.x.size(); ++i) {
      const geometry::ClosestPoint cp = moving.closest(Vec3(a.Ri * full.x[i] + a.b), full.state[i]);
      if (cp.valid() && cp.distance <= o.inlier_distance) ++in;
    }
    res.inlier_share = static_cast<double>(in) / static_cast<double>(full.x.size());
  }
  {
    // The a-priori pose itself, unrefined, by the same cost on all points
    // (after the verdict's own queries, which it must not change):
    // what a caller weighs the start's pose against.
    std::vector<double> d2;
    res.apriori_cost = cost_at(Pose{}, full, ctx, d2, o.truncate);
  }
  const double edge = 1.0 - o.bound_margin;
  const bool at_bound = w.cwiseAbs().maxCoeff() >= edge * ctx.box_angle ||
                        win.pose.t.cwiseAbs().maxCoeff() >= edge * ctx.box_offset;
  const std::string pose_text = deg(res.angle) + ", " + mm(res.t.norm());
  char share[64];
  std::snprintf(share, sizeof share, "%.0f %% of the scan within %s", 100.0 * res.inlier_share,
                mm(o.inlier_distance).c_str());
  if (res.inlier_share < o.min_inlier_share) {
    res.status = StartStatus::poor_fit;
    res.detail = std::string("only ") + share + " at the best pose (" + pose_text + "); at least " +
                 std::to_string(static_cast<int>(std::lround(100 * o.min_inlier_share))) + " % are needed";
  } else if (!identity_tie && second > 0 && second < o.ambiguity_ratio * std::max(best_cost, 1e-30)) {
    char ratio[32];
    std::snprintf(ratio, sizeof ratio, "%.3f", second / std::max(best_cost, 1e-30));
    res.status = StartStatus::ambiguous;
    res.detail = std::string("a distinct pose fits nearly as well (cost ratio ") + ratio + " < " +
                 std::to_string(o.ambiguity_ratio).substr(0, 4) + "): the patch does not fix the pose";
  } else if (at_bound) {
    res.status = StartStatus::on_bound;
    res.detail = "the best pose (" + pose_text + ") is at the edge of the search box (" + deg(ctx.box_angle) +
                 ", " + mm(ctx.box_offset) + " per axis): the misalignment is probably larger";
  } else {
    res.status = StartStatus::converged;
    res.detail = "one clear minimum (" + pose_text + "), " + share +
                 (identity_tie ? "; the a-priori placement is among the equal minima and was kept" : "") +
                 (win.converged ? "" : "; the refinement stopped at its iteration limit");
  }
  return done(res);
}

double pose_cost(const Points& fixed, const geometry::ClosestPointQuery& moving, const Mat3& R, const Vec3& t,
                 const RigidStartOptions& o) {
  std::vector<double> d2;
  d2.reserve(static_cast<size_t>(fixed.rows()));
  geometry::QueryState state;
  const Mat3 Ri = R.transpose();
  for (Eigen::Index i = 0; i < fixed.rows(); ++i) {
    const Vec3 x = fixed.row(i).transpose();
    if (!x.allFinite()) continue;
    const geometry::ClosestPoint cp = moving.closest(Vec3(Ri * (x - t)), state);
    d2.push_back(cp.valid() ? cp.distance * cp.distance : o.truncate * o.truncate);
  }
  if (d2.size() < 6) return 0;
  return trimmed_cost(d2, o.trim, o.truncate);
}

}  // namespace vfix::reg
