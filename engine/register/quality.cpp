#include "register/quality.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <Eigen/Eigenvalues>

#include "core/json_writer.hpp"
#include "register/kd_tree.hpp"

namespace vfix::reg {
namespace {

constexpr double kMm = 1e3;

// A tree on a set and the median nearest-neighbour spacing of it, which
// seeds the radius of the k-nearest searches (KdTree has radius queries and
// nearest; k-nearest is a radius query grown until it holds k points).
struct Indexed {
  const Points* points;
  KdTree tree;
  double spacing;
};

void k_nearest(const KdTree& tree, const Vec3& q, int k, double r0, std::vector<Neighbour>& out) {
  const int want = std::min(k, tree.size());
  double r = std::max(r0, 1e-9);
  for (int grow = 0;; ++grow) {
    out.clear();
    tree.radius(q, r * r, out);
    if (static_cast<int>(out.size()) >= want || grow > 60) break;
    r *= 2;
  }
  const auto by_d2 = [](const Neighbour& a, const Neighbour& b) {
    return a.d2 < b.d2 || (a.d2 == b.d2 && a.index < b.index);
  };
  if (static_cast<int>(out.size()) > want) {
    std::partial_sort(out.begin(), out.begin() + want, out.end(), by_d2);
    out.resize(static_cast<std::size_t>(want));
  } else {
    std::sort(out.begin(), out.end(), by_d2);
  }
}

// Median distance to the nearest other point, on at most ~2 000 points
// strided through the set (the figure only scales a search radius and the
// default coverage distance; it need not see every point).
double median_spacing(const Points& p, const KdTree& tree) {
  if (p.rows() < 2) return 0;
  const Vec3 lo = p.colwise().minCoeff(), hi = p.colwise().maxCoeff();
  // A surface of extent L with n points has spacing ~ L / sqrt(n).
  const double guess = (hi - lo).norm() / std::sqrt(static_cast<double>(p.rows()));
  const Eigen::Index step = std::max<Eigen::Index>(1, p.rows() / 2000);
  std::vector<double> d;
  std::vector<Neighbour> nb;
  for (Eigen::Index i = 0; i < p.rows(); i += step) {
    k_nearest(tree, p.row(i).transpose(), 2, guess, nb);
    // Coincident points (an STL's repeated corners) say nothing of spacing.
    for (const Neighbour& n : nb)
      if (n.d2 > 0) {
        d.push_back(std::sqrt(n.d2));
        break;
      }
  }
  if (d.empty()) return 0;
  auto mid = d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2);
  std::nth_element(d.begin(), mid, d.end());
  return *mid;
}

Indexed index(const Points& p) {
  Indexed ix{&p, KdTree(p), 0};
  ix.spacing = median_spacing(p, ix.tree);
  return ix;
}

struct Distance {
  double nearest;  // to the nearest point of the set
  double plane;    // to the PCA plane of the k nearest, never above `nearest`
  double spacing;  // the set's median spacing
  // Within d of the set's surface: the plane within d, and the point not
  // beyond the sampled part (a lateral allowance of two spacings, so that
  // a hole of random sampling, or a coarse mesh's vertex spacing, does not
  // count as "no data").
  bool within(double d) const noexcept { return plane <= d && nearest <= d + 2 * spacing; }
};

// Point to plane, so that the spacing of the target set does not inflate
// the residual; the plane of the k nearest points by PCA. Degenerate
// neighbourhoods (fewer than 3 points, collinear) fall back to the nearest
// point.
Distance distance_to(const Indexed& s, const Vec3& q, int k, std::vector<Neighbour>& nb) {
  const Neighbour n0 = s.tree.nearest(q);
  const double d0 = std::sqrt(n0.d2);
  k_nearest(s.tree, q, k, d0 + 2 * s.spacing, nb);
  if (nb.size() < 3) return {d0, d0, s.spacing};
  Vec3 mean = Vec3::Zero();
  for (const Neighbour& n : nb) mean += s.points->row(n.index).transpose();
  mean /= static_cast<double>(nb.size());
  Mat3 C = Mat3::Zero();
  for (const Neighbour& n : nb) {
    const Vec3 e = s.points->row(n.index).transpose() - mean;
    C += e * e.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Mat3> eig(C);
  const Eigen::Vector3d lambda = eig.eigenvalues();  // ascending
  if (!(lambda[2] > 0) || lambda[1] < 1e-4 * lambda[2]) return {d0, d0, s.spacing};
  const double plane = std::abs(eig.eigenvectors().col(0).dot(q - mean));
  return {d0, std::min(plane, d0), s.spacing};
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const auto rank = static_cast<std::size_t>(std::ceil(p * static_cast<double>(v.size())));
  return v[std::min(v.size() - 1, rank == 0 ? 0 : rank - 1)];
}

// Stats of the plane distances of the points within dc; the truncated RMS
// over all of them.
ResidualStats stats(const std::vector<Distance>& d, double dc) {
  ResidualStats r;
  std::vector<double> in;
  double s2 = 0, t2 = 0;
  for (const Distance& x : d) {
    const double capped = std::min(x.plane, dc);
    t2 += capped * capped;
    if (!x.within(dc)) continue;
    in.push_back(x.plane);
    s2 += x.plane * x.plane;
    r.max = std::max(r.max, x.plane);
  }
  r.count = in.size();
  if (!d.empty()) {
    r.inlier_share = static_cast<double>(in.size()) / static_cast<double>(d.size());
    r.truncated_rms = std::sqrt(t2 / static_cast<double>(d.size()));
  }
  if (!in.empty()) {
    r.rms = std::sqrt(s2 / static_cast<double>(in.size()));
    r.p50 = percentile(in, 0.50);
    r.p95 = percentile(in, 0.95);
  }
  return r;
}

std::vector<Distance> set_to_set(const Points& from, const Indexed& to, int k) {
  std::vector<Distance> d(static_cast<std::size_t>(from.rows()));
  std::vector<Neighbour> nb;
  for (Eigen::Index i = 0; i < from.rows(); ++i)
    d[static_cast<std::size_t>(i)] = distance_to(to, from.row(i).transpose(), k, nb);
  return d;
}

double naive_rms(const Points& moving, const KdTree& fixed) {
  double s2 = 0;
  for (Eigen::Index i = 0; i < moving.rows(); ++i) s2 += fixed.nearest(moving.row(i).transpose()).d2;
  return std::sqrt(s2 / static_cast<double>(moving.rows()));
}

std::string mm(double metres) {
  char b[32];
  const double v = metres * kMm;
  std::snprintf(b, sizeof b, v < 10 ? "%.2f mm" : "%.1f mm", v);
  return b;
}

std::string ratio2(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", v);
  return b;
}

std::string pct(double share) {
  char b[32];
  std::snprintf(b, sizeof b, "%.0f %%", share * 100);
  return b;
}

void check_input(const QualityInput& in) {
  if (!in.fixed || !in.moving_before || !in.moving_after)
    throw std::invalid_argument("assess_quality: fixed, moving_before and moving_after are required");
  if (in.fixed->rows() < 1 || in.moving_before->rows() < 1)
    throw std::invalid_argument("assess_quality: the fixed and moving sets must not be empty");
  if (in.moving_after->rows() != in.moving_before->rows())
    throw std::invalid_argument("assess_quality: moving_after has " +
                                std::to_string(in.moving_after->rows()) + " rows, moving_before " +
                                std::to_string(in.moving_before->rows()));
  const auto finite = [](const Points& p, const char* what) {
    if (!p.allFinite())
      throw std::invalid_argument(std::string("assess_quality: ") + what +
                                  " has a non-finite coordinate");
  };
  finite(*in.fixed, "fixed");
  finite(*in.moving_before, "moving_before");
  finite(*in.moving_after, "moving_after");
  if (in.areas) {
    if (in.areas->size() != in.moving_before->rows())
      throw std::invalid_argument("assess_quality: areas has " + std::to_string(in.areas->size()) +
                                  " entries for " + std::to_string(in.moving_before->rows()) +
                                  " moving vertices");
    if (!(in.areas->minCoeff() >= 0) || !(in.areas->sum() > 0))
      throw std::invalid_argument("assess_quality: areas must be >= 0 and not all 0");
  }
}

}  // namespace

QualityReport assess_quality(const QualityInput& in, const QualityOptions& o) {
  check_input(in);
  const Points& X = *in.fixed;
  const Points& Y = *in.moving_before;
  const Points& TY = *in.moving_after;
  const Eigen::Index M = Y.rows();
  const int k = std::max(3, o.plane_neighbours);
  QualityReport r;
  r.start = in.start;

  Eigen::VectorXd w = in.areas ? *in.areas : Eigen::VectorXd::Ones(M);
  const double wsum = w.sum();
  const Vec3 c = (Y.transpose() * w) / wsum;

  // The placement: the rigid part without its scale, about the centroid.
  Points PY = Y;
  if (in.rigid) {
    const QualityRigid& g = *in.rigid;
    const Vec3 Gc = g.scale * g.R * c + g.t;
    for (Eigen::Index m = 0; m < M; ++m)
      PY.row(m) = (g.R * (Y.row(m).transpose() - c) + Gc).transpose();
    r.scale = g.scale;
    r.rigid_angle = std::acos(std::clamp((g.R.trace() - 1) / 2, -1.0, 1.0));
    r.rigid_offset = (Gc - c).norm();
  }

  const Indexed ix = index(X);
  r.coverage_distance =
      o.coverage_distance > 0 ? o.coverage_distance : std::max(0.002, 2 * ix.spacing);
  r.nodata_distance = std::max(o.nodata_distance, r.coverage_distance);
  const double dc = r.coverage_distance;

  // Support: on the placed a-priori model, never on the result. `support`
  // is the distance to the nearest data point (for "no data" at 10 mm);
  // `supported` the within-d_c test on the data's surface.
  std::vector<double> support(static_cast<std::size_t>(M));
  std::vector<bool> supported(static_cast<std::size_t>(M));
  std::vector<Distance> moved_to_fixed(static_cast<std::size_t>(M));
  double covered = 0, moved_covered = 0;
  {
    std::vector<Neighbour> nb;
    for (Eigen::Index m = 0; m < M; ++m) {
      const auto i = static_cast<std::size_t>(m);
      const Distance d = distance_to(ix, PY.row(m).transpose(), k, nb);
      support[i] = d.nearest;
      supported[i] = d.within(dc);
      if (supported[i]) {
        covered += w[m];
        ++r.supported;
      }
      moved_to_fixed[i] = distance_to(ix, TY.row(m).transpose(), k, nb);
      if (moved_to_fixed[i].within(dc)) moved_covered += w[m];
    }
  }
  r.coverage = covered / wsum;
  r.moved_coverage = moved_covered / wsum;

  // Residuals, fixed -> moving (every scan point has a counterpart on the
  // whole model, so this direction is fair on a partial scan).
  const Indexed iy = index(Y);
  const Indexed it = index(TY);
  r.fixed_to_moving_before = stats(set_to_set(X, iy, k), dc);
  r.fixed_to_moving = stats(set_to_set(X, it, k), dc);
  {
    const std::vector<Distance> placed =
        in.rigid ? set_to_set(X, index(PY), k) : set_to_set(X, iy, k);
    r.fixed_to_moving_placed = stats(placed, dc);
    std::vector<double> all;
    all.reserve(placed.size());
    for (const Distance& d : placed) all.push_back(d.plane);
    r.placed_p95_all = percentile(std::move(all), 0.95);
  }

  // Moving -> fixed over the supported vertices only.
  {
    std::vector<Distance> d;
    for (std::size_t i = 0; i < moved_to_fixed.size(); ++i)
      if (supported[i]) d.push_back(moved_to_fixed[i]);
    r.moving_to_fixed = stats(d, dc);
  }

  // Displacements.
  double nodata2 = 0, nodata_weight = 0, placement2 = 0;
  for (Eigen::Index m = 0; m < M; ++m) {
    const auto i = static_cast<std::size_t>(m);
    r.max_displacement = std::max(r.max_displacement, (TY.row(m) - Y.row(m)).norm());
    const double nonrigid = (TY.row(m) - PY.row(m)).norm();
    if (support[i] > r.nodata_distance) {
      ++r.unsupported;
      nodata_weight += w[m];
      r.nodata_displacement_max = std::max(r.nodata_displacement_max, nonrigid);
      nodata2 += nonrigid * nonrigid;
      const double placed = (PY.row(m) - Y.row(m)).norm();
      r.placement_nodata_max = std::max(r.placement_nodata_max, placed);
      placement2 += placed * placed;
    } else {
      r.max_nonrigid_displacement = std::max(r.max_nonrigid_displacement, nonrigid);
    }
  }
  if (r.unsupported > 0) {
    r.nodata_displacement_rms = std::sqrt(nodata2 / static_cast<double>(r.unsupported));
    r.placement_nodata_rms = std::sqrt(placement2 / static_cast<double>(r.unsupported));
  }
  r.placement_cost_ratio = in.placement_cost_ratio;
  r.nodata_share = nodata_weight / wsum;

  r.naive_rms_before = naive_rms(Y, ix.tree);
  r.naive_rms_after = naive_rms(TY, ix.tree);

  // Findings.
  const auto add = [&](const char* code, bool bad, std::string text) {
    r.findings.push_back({code, bad, std::move(text)});
    if (bad) r.trustworthy = false;
  };
  // Partial overlap is a part of the model with no data near it at all
  // (beyond the no-data distance), not the band between d_c and it: a
  // full scan of a model deformed by a few mm leaves vertices 2-3 mm from
  // the data at the rigid placement (the phantom's 3 mm: 86 % within 2 mm,
  // none beyond 10 mm), and that is what a non-rigid method is for.
  const bool partial = r.nodata_share > 1 - o.full_coverage;
  if (partial && !in.overlap_aware)
    add("partial-overlap-unsupported", true,
        pct(r.nodata_share) + " of the moving model has no data within " + mm(r.nodata_distance) +
            " (" + pct(r.coverage) + " lies within " + mm(dc) +
            " of it), and the method assumes full overlap.");
  const std::size_t min_supported =
      std::min<std::size_t>(static_cast<std::size_t>(std::max(0, o.min_supported)),
                            static_cast<std::size_t>(M));
  if (r.coverage < o.min_coverage || r.supported < min_supported)
    add("too-little-data", true,
        "only " + std::to_string(r.supported) + " moving vertices (" + pct(r.coverage) +
            ") lie within " + mm(dc) + " of the data.");
  if (in.start.run && !in.start.converged)
    add("rigid-start-failed", true,
        "the rigid start did not converge (" + (in.start.status.empty() ? "no status" : in.start.status) +
            ")" + (in.start.detail.empty() ? std::string(".") : ": " + in.start.detail));
  const double justified =
      std::max(o.justify_factor * r.placed_p95_all, r.placed_p95_all + o.justify_margin);
  if (r.max_nonrigid_displacement > justified)
    add("displacement-unjustified", true,
        "the model moved up to " + mm(r.max_nonrigid_displacement) +
            " beyond its rigid placement where there are data, while the data lie within " +
            mm(r.placed_p95_all) + " (p95) of that placement; at most " + mm(justified) +
            " is justified.");
  // Without data a field may carry on smoothly what the data asked for
  // (the support blend fades it out over tens of mm), but not grow beyond
  // it: a no-data motion larger than any motion where there are data was
  // invented, not extrapolated.
  if (r.unsupported > 0 &&
      r.nodata_displacement_max > std::max(o.nodata_motion, r.max_nonrigid_displacement))
    add("moved-without-data", true,
        std::to_string(r.unsupported) + " vertices farther than " + mm(r.nodata_distance) +
            " from any data moved up to " + mm(r.nodata_displacement_max) + " (RMS " +
            mm(r.nodata_displacement_rms) + ") beyond the rigid placement, more than the " +
            mm(r.max_nonrigid_displacement) + " the data asked for where there are data.");
  if (r.moved_coverage > o.pulled_ratio * r.coverage && r.moved_coverage > r.coverage + o.pulled_gain)
    add("pulled-onto-data", true,
        pct(r.moved_coverage) + " of the result lies within " + mm(dc) +
            " of the data against " + pct(r.coverage) +
            " of the placed model: the model was pulled onto the data.");
  if (partial && std::abs(r.scale - 1) > o.scale_tolerance) {
    char b[48];
    std::snprintf(b, sizeof b, "%.3f", r.scale);
    add("scale-on-partial", true,
        std::string("the transform scales the model by ") + b + " on a partial scan (" +
            pct(r.coverage) + " coverage), where size is not observable.");
  }
  if (r.fixed_to_moving.inlier_share < o.min_inlier_share)
    add("data-off-model", true,
        "only " + pct(r.fixed_to_moving.inlier_share) + " of the data lie within " + mm(dc) +
            " of the result.");
  // The truncated RMS against the placement: did the non-rigid part make the
  // fit worse? (1 um absorbs rounding when both are ~0.)
  if (r.fixed_to_moving.truncated_rms >
      o.residual_worse * r.fixed_to_moving_placed.truncated_rms + 1e-6)
    add("residual-worse", true,
        "the data fit the result worse than the rigid placement (truncated RMS " +
            mm(r.fixed_to_moving.truncated_rms) + " against " +
            mm(r.fixed_to_moving_placed.truncated_rms) + ").");
  // A placement is motion of the whole organ, carried by the lever arm to
  // where there are no data. A rigid fit to a deformed patch slides and
  // tilts to absorb the deformation, and fits the patch about as well as the
  // a-priori pose does with a field; a real misplacement leaves the a-priori
  // pose far worse. Motion of the unscanned part that the data do not
  // clearly ask for is a guess, not a measurement.
  if (in.placement_cost_ratio > 0 && in.placement_cost_ratio < o.placement_ratio &&
      r.placement_nodata_max > o.placement_motion) {
    char b[32];
    std::snprintf(b, sizeof b, "%.2f", in.placement_cost_ratio);
    char lim[32];
    std::snprintf(lim, sizeof lim, "%.2f", o.placement_ratio);
    add("placement-unjustified", true,
        "the placement moves the " + std::to_string(r.unsupported) + " vertices without data up to " +
            mm(r.placement_nodata_max) + " (RMS " + mm(r.placement_nodata_rms) +
            "), while the a-priori pose fits the data at only " + b + " x its cost (at least " + lim +
            " would justify it).");
  }
  if (!in.converged)
    add("not-converged", false, "the method stopped at its iteration limit.");
  r.alternative_cost_ratio = in.alternative_cost_ratio;
  r.alternative_difference = in.alternative_difference;
  // A warning, not a refusal: the data fit both about as well, so the kept
  // one rests on the method's prior, and the region may be off by as much.
  if (in.alternative_cost_ratio > 0 && in.alternative_cost_ratio < o.ambiguity_ratio &&
      in.alternative_difference > o.ambiguity_distance) {
    char b[32];
    std::snprintf(b, sizeof b, "%.2f", in.alternative_cost_ratio);
    add("ambiguous-fit", false,
        std::string("a second solution fits the data at ") + b + " x this one's cost and lies " +
            mm(in.alternative_difference) +
            " (RMS) from this one near the data: the data barely tell them apart, so the result may be off by as "
            "much there.");
  }
  return r;
}

namespace {
void residual_json(JsonWriter& w, const char* key, const ResidualStats& s) {
  w.key(key).begin_object();
  // No point in the overlap: no figure (null), not a perfect 0.
  const auto over = [&](const char* k, double v) {
    if (s.count > 0) w.field(k, v * kMm);
    else w.key(k).null();
  };
  over("rms_mm", s.rms);
  over("p50_mm", s.p50);
  over("p95_mm", s.p95);
  over("max_mm", s.max);
  w.field("count", static_cast<uint64_t>(s.count));
  w.field("inlier_share", s.inlier_share).field("truncated_rms_mm", s.truncated_rms * kMm);
  w.end_object();
}
}  // namespace

void write_quality_json(JsonWriter& w, const char* key, const QualityReport& r) {
  w.key(key).begin_object();
  w.field("coverage_distance_mm", r.coverage_distance * kMm);
  w.field("nodata_distance_mm", r.nodata_distance * kMm);
  w.field("coverage", r.coverage).field("moved_coverage", r.moved_coverage);
  w.field("supported", static_cast<uint64_t>(r.supported));
  w.field("unsupported", static_cast<uint64_t>(r.unsupported));
  w.field("nodata_share", r.nodata_share);
  residual_json(w, "fixed_to_moving", r.fixed_to_moving);
  residual_json(w, "fixed_to_moving_before", r.fixed_to_moving_before);
  residual_json(w, "fixed_to_moving_placed", r.fixed_to_moving_placed);
  w.field("placed_p95_all_mm", r.placed_p95_all * kMm);
  residual_json(w, "moving_to_fixed", r.moving_to_fixed);
  w.field("max_displacement_mm", r.max_displacement * kMm);
  w.field("max_nonrigid_displacement_mm", r.max_nonrigid_displacement * kMm);
  w.field("nodata_displacement_max_mm", r.nodata_displacement_max * kMm);
  w.field("nodata_displacement_rms_mm", r.nodata_displacement_rms * kMm);
  w.field("scale", r.scale).field("rigid_angle_deg", r.rigid_angle * (180 / 3.14159265358979323846));
  w.field("rigid_offset_mm", r.rigid_offset * kMm);
  w.key("alternative").begin_object();
  if (r.alternative_cost_ratio > 0)
    w.field("cost_ratio", r.alternative_cost_ratio).field("difference_mm", r.alternative_difference * kMm);
  else
    w.key("cost_ratio").null().key("difference_mm").null();
  w.end_object();
  w.key("placement").begin_object();
  if (r.placement_cost_ratio > 0) w.field("cost_ratio", r.placement_cost_ratio);
  else w.key("cost_ratio").null();
  w.field("nodata_max_mm", r.placement_nodata_max * kMm).field("nodata_rms_mm", r.placement_nodata_rms * kMm);
  w.end_object();
  w.key("rigid_start").begin_object();
  w.field("run", r.start.run);
  if (r.start.run) w.field("status", r.start.status).field("detail", r.start.detail);
  else w.key("status").null().key("detail").null();
  w.end_object();
  w.field("naive_rms_before_mm", r.naive_rms_before * kMm);
  w.field("naive_rms_after_mm", r.naive_rms_after * kMm);
  w.field("verdict", r.trustworthy ? "trustworthy" : "untrustworthy");
  w.key("findings").begin_array();
  for (const Finding& f : r.findings) {
    w.begin_object();
    w.field("code", f.code).field("untrustworthy", f.untrustworthy).field("message", f.text);
    w.end_object();
  }
  w.end_array();
  w.end_object();
}

std::string quality_line(const QualityReport& r) {
  // An empty overlap has no residual; "0 mm" would read as a perfect fit.
  const auto res = [](const ResidualStats& x) { return x.count > 0 ? mm(x.rms) : std::string("none"); };
  const std::string p95 = r.fixed_to_moving.count > 0 ? mm(r.fixed_to_moving.p95) : std::string("none");
  std::string s = "coverage " + pct(r.coverage) + " within " + mm(r.coverage_distance) +
                  "; residual " + res(r.fixed_to_moving) + " (data->model, p95 " + p95 + "), " +
                  res(r.moving_to_fixed) + " (model->data); displacement max " + mm(r.max_displacement) + ", non-rigid " +
                  mm(r.max_nonrigid_displacement) + ", without data " +
                  mm(r.nodata_displacement_max) + "; placement without data " + mm(r.placement_nodata_max) +
                  (r.placement_cost_ratio > 0 ? " (a-priori cost " + ratio2(r.placement_cost_ratio) + " x)" : std::string()) +
                  "; verdict " +
                  (r.trustworthy ? "trustworthy" : "UNTRUSTWORTHY");
  if (!r.findings.empty()) {
    s += " [";
    for (std::size_t i = 0; i < r.findings.size(); ++i) {
      if (i) s += ", ";
      s += r.findings[i].code;
    }
    s += "]";
  }
  return s;
}

}  // namespace vfix::reg
