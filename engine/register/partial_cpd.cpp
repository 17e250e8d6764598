#include "register/partial_cpd.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <optional>
#include <string>
#include <vector>

#include "explore/point_grid.hpp"
#include "register/kd_tree.hpp"

namespace vfix::reg {

namespace {

// The CPD transform in the placed frame (joint normalisation: the identity
// where its kernel sum vanishes).
class PartialCpdField final : public LocalField {
 public:
  explicit PartialCpdField(CpdTransform t) : t_(std::move(t)) {}
  Vec3 apply(const Vec3& g) const override { return t_.apply(g); }
  const char* kind() const noexcept override { return "cpd"; }
  // CPD's vectorised kernel sums (register_sets then blends row by row).
  Points apply_all(const Points& g, int threads) const override { return t_.apply(g, threads); }

 private:
  CpdTransform t_;
};

// Indices of an even thinning of `points` to at most `cap` (and not far
// below it): thin_points at a spacing adjusted by the square root of the
// count's ratio to the cap, a few passes, the largest count within the cap.
std::vector<uint32_t> thin_to(const std::vector<Vec3>& points, int cap, double spacing, double area) {
  std::vector<uint32_t> keep;
  if (spacing <= 0 && static_cast<int>(points.size()) <= cap) {
    keep.reserve(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) keep.push_back(static_cast<uint32_t>(i));
    return keep;
  }
  // The caller's spacing when it gives one and it fits; else a first guess
  // from the cropped area (a square lattice of `cap` points).
  const bool given = spacing > 0;
  if (!given) spacing = area > 0 ? std::sqrt(area / cap) : 1e-3;
  std::vector<uint32_t> best;
  for (int pass = 0; pass < 8; ++pass) {
    keep = explore::thin_points(points, spacing);
    const auto n = static_cast<double>(keep.size());
    if (n <= cap && keep.size() > best.size()) best = keep;
    if (n <= cap && (given || n >= 0.9 * cap)) break;
    spacing *= std::sqrt(n / cap) * (n > cap ? 1.03 : 0.99);
  }
  if (best.empty()) {  // still above the cap after every pass: a stride of the last
    for (int k = 0; k < cap; ++k) best.push_back(keep[static_cast<std::size_t>(k) * keep.size() / static_cast<std::size_t>(cap)]);
  }
  return best;
}

}  // namespace

namespace {

// One CPD fit from one placement of the moving vertices.
struct Attempt {
  std::string error;
  std::optional<CpdResult> cpd;
  std::size_t cropped = 0, used = 0, fixed_used = 0;
  double cost = INFINITY;  // mean over the scan of min(d, cap)^2 to the moved model, m^2
  double cost_placed = INFINITY;  // the same to the model as placed (no field)
};

Attempt fit_from(const LocalFitInput& in, const PartialCpdOptions& po, const Points& placed, double crop,
                 const explore::PointGrid& near, int threads) {
  Attempt a;
  std::vector<Vec3> cropped;
  double area = 0;
  for (Eigen::Index i = 0; i < placed.rows(); ++i) {
    const Vec3 p = placed.row(i).transpose();
    if (!near.any_within(p)) continue;
    cropped.push_back(p);
    if (in.area.size() == placed.rows()) area += in.area[i];
  }
  a.cropped = cropped.size();
  const std::vector<uint32_t> keep = thin_to(cropped, po.max_points, in.options.thin_moving, area);
  a.used = keep.size();
  if (keep.size() < 6) {
    a.error = "only " + std::to_string(keep.size()) + " moving vertices lie within " + std::to_string(crop * 1e3) +
              " mm of the data after the rigid start: is the scan of this model, in the same frame?";
    return a;
  }
  Points model(static_cast<Eigen::Index>(keep.size()), 3);
  for (std::size_t k = 0; k < keep.size(); ++k) model.row(static_cast<Eigen::Index>(k)) = cropped[keep[k]].transpose();

  // The scan, subsampled by a stride when large (the E-step's cost; a
  // stride keeps the density of a random or a line-by-line scan alike).
  Points fixed;
  if (in.fixed.rows() > po.max_fixed) {
    fixed.resize(po.max_fixed, 3);
    for (Eigen::Index k = 0; k < po.max_fixed; ++k) fixed.row(k) = in.fixed.row(k * in.fixed.rows() / po.max_fixed);
  } else {
    fixed = in.fixed;
  }
  a.fixed_used = static_cast<std::size_t>(fixed.rows());

  CpdOptions co = in.options.cpd;
  co.method = CpdMethod::nonrigid;
  co.normalisation = Normalisation::joint;
  co.w = po.w;
  co.lambda = po.lambda;
  co.adaptive_weights = true;
  co.kappa = po.kappa;
  co.max_iterations = po.max_iterations;
  co.tolerance = po.tolerance;
  co.threads = threads;
  co.cancel = in.options.cancel;
  co.on_iteration = nullptr;  // not from a second thread
  // beta in metres, into the joint frame's units (the cropped model's RMS
  // radius about its mean, normalisation.cpp).
  const double radius = std::sqrt((model.rowwise() - model.colwise().mean()).squaredNorm() /
                                  static_cast<double>(model.rows()));
  co.beta = po.beta / std::max(radius, 1e-9);
  const double auto_rank = std::clamp(80.0 * std::pow(2.0 / co.beta, 2.0), 40.0, 800.0);
  co.rank = po.rank > 0 ? po.rank : static_cast<int>(std::min(auto_rank, 300.0));
  // The sets are close after the rigid start: sigma starts at their own
  // misfit (the scan's mean squared distance to the cropped model, plus the
  // model's spacing, which the Gaussians must bridge), not at Myronenko's
  // all-pairs mean, which would first pull every centroid to the scan's
  // centroid and shrink the model onto the patch.
  const double spacing = median_spacing(model);
  {
    const KdTree tree(model);
    double sum = 0;
    for (Eigen::Index i = 0; i < fixed.rows(); ++i) sum += tree.nearest(fixed.row(i).transpose()).d2;
    const double s2 = sum / static_cast<double>(fixed.rows()) + spacing * spacing;
    co.sigma2_init = po.sigma_scale * po.sigma_scale * s2 / (radius * radius);
    // Sigma is held above a share of the sets' spacing (the sparser of the
    // two): below it the data would pick single centroids and drag them
    // along the surface onto themselves.
    const double floor = po.sigma_min_scale * std::max(spacing, in.scan_spacing);
    co.sigma2_min = floor * floor / (radius * radius);
  }
  CpdResult cr = cpd_register(fixed, model, co);
  if (cr.cancelled) {
    a.error = "cancelled";
    return a;
  }
  // The cost the placements are compared by: every scan point's distance
  // to the moved model, capped (a scan point of an uncropped part costs the
  // cap, whichever placement).
  auto cost = [&](const Points& m) {
    const KdTree tree(m);
    double sum = 0;
    for (Eigen::Index i = 0; i < in.fixed.rows(); ++i)
      sum += std::min(tree.nearest(in.fixed.row(i).transpose()).d2, crop * crop);
    return sum / static_cast<double>(in.fixed.rows());
  };
  a.cost = cost(cr.moved);
  a.cost_placed = cost(model);
  a.cpd = std::move(cr);
  return a;
}

std::string mm(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3f", v * 1e3);
  return b;
}

}  // namespace

LocalFitResult fit_partial_cpd(const LocalFitInput& in) {
  static const PartialCpdOptions kDefaults;
  const PartialCpdOptions& po = in.options.partial ? *in.options.partial : kDefaults;
  LocalFitResult r;
  if (po.max_points < 6 || po.max_fixed < 6 || !(po.beta > 0) || !(po.lambda > 0) || !(po.w >= 0 && po.w < 1) ||
      !(po.kappa > 0) || po.max_iterations < 1 || !(po.sigma_scale > 0) || !(po.sigma_min_scale >= 0) ||
      po.rank < 0 || !(po.prefer_apriori >= 0)) {
    r.error = "partial_cpd: options out of range (max_points and max_fixed >= 6, beta, lambda, kappa and "
              "sigma_scale > 0, sigma_min_scale, prefer_apriori and rank >= 0, w in [0, 1), max_iterations >= 1)";
    return r;
  }
  const double crop = po.crop > 0 ? po.crop : std::max(in.radii.crop, 0.010);
  std::vector<Vec3> scan(static_cast<std::size_t>(in.fixed.rows()));
  for (Eigen::Index i = 0; i < in.fixed.rows(); ++i) scan[static_cast<std::size_t>(i)] = in.fixed.row(i).transpose();
  const explore::PointGrid near(crop, scan);

  Attempt chosen;
  try {
    chosen = fit_from(in, po, in.placed, crop, near, in.options.threads);
  } catch (const std::exception& e) {
    chosen.error = e.what();
  }
  if (!chosen.cpd) {
    r.error = chosen.error;
    return r;
  }
  CpdResult& cr = *chosen.cpd;
  // A field that does not bring the data nearer than the placement alone
  // is left out (a rigidly moved, fully scanned model: at the sigma floor
  // CPD's Gaussians round a curved surface off by a few hundredths of a mm).
  const bool field = chosen.cost < chosen.cost_placed;
  if (field) r.field = std::make_shared<PartialCpdField>(cr.transform);
  // CPD's fit, field or not, as the choice between placements has always compared.
  r.cost = chosen.cost;
  r.iterations = cr.iterations;
  r.converged = cr.converged;
  r.moving_used = chosen.used;
  r.fixed_used = chosen.fixed_used;
  r.detail = "partial cpd: " + std::to_string(chosen.used) + " of " + std::to_string(chosen.cropped) +
             " cropped vertices (" + mm(crop) + " mm), " + std::to_string(chosen.fixed_used) + " scan points, " +
             std::to_string(cr.iterations) + " iterations, " + cr.m_step_used + ", cost " +
             mm(std::sqrt(r.cost)) + " mm";
  if (!field)
    r.detail += "; the field left out (it fit the data no better than the placement: " + mm(std::sqrt(chosen.cost)) +
                " against " + mm(std::sqrt(chosen.cost_placed)) + " mm)";
  r.cpd = std::move(cr);
  r.ok = true;
  return r;
}

}  // namespace vfix::reg
