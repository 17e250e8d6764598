#include "render/priority_probe.hpp"

#include <algorithm>
#include <cmath>

namespace vfix::render {

namespace {

std::vector<Vec3> sample_points(Vec3 lo, Vec3 hi, const PriorityProbeOptions& o) {
  if (!(lo.array() <= hi.array()).all() || !lo.allFinite() || !hi.allFinite()) {
    lo = Vec3::Constant(-0.05);
    hi = Vec3::Constant(0.05);
  }
  std::vector<Vec3> points;
  const uint32_t n = std::max<uint32_t>(2, o.grid);
  for (uint32_t i = 0; i < n; ++i)
    for (uint32_t j = 0; j < n; ++j)
      for (uint32_t k = 0; k < n; ++k) {
        const Vec3 t(static_cast<double>(i) / (n - 1), static_cast<double>(j) / (n - 1),
                     static_cast<double>(k) / (n - 1));
        points.push_back(lo + t.cwiseProduct(hi - lo));
      }
  // Far from every model: where no fixture bound to a model applies.
  const Vec3 centre = 0.5 * (lo + hi);
  const double r = 0.5 * (hi - lo).norm() + std::max(o.far_m, 0.0);
  for (int a = 0; a < 3; ++a)
    for (const double s : {-1.0, 1.0}) {
      Vec3 d = Vec3::Zero();
      d[a] = s;
      points.push_back(centre + r * d);
    }
  for (const double x : {-1.0, 1.0})
    for (const double y : {-1.0, 1.0})
      for (const double z : {-1.0, 1.0}) points.push_back(centre + r * Vec3(x, y, z).normalized());
  return points;
}

std::string quoted(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) s.append(i + 1 == names.size() ? " and " : ", ");
    s.append("'").append(names[i]).append("'");
  }
  return s;
}

}  // namespace

std::vector<PriorityProbeFinding> probe_priorities(Composition& c, const Vec3& lo, const Vec3& hi,
                                                   const PriorityProbeOptions& options) {
  std::vector<PriorityProbeFinding> found;
  const std::vector<Vec3> points = sample_points(lo, hi, options);
  std::vector<vfix_vf_element> out(std::max<uint32_t>(1, options.max_elements));
  for (uint32_t p = 0; p < c.priority_count(); ++p) {
    const Composition::NodeId node = c.priority_node(p);
    const auto children = c.children(node);
    for (uint32_t k = 0; k + 1 < children.size(); ++k) {
      uint32_t returned = 0, inert = 0;
      for (const Vec3& at : points) {
        vfix_fixture_input in{};
        in.struct_size = sizeof in;
        for (int a = 0; a < 3; ++a) in.p_WT[a] = at[a];
        store_identity(in.R_WT);
        const uint32_t n = c.evaluate_from(children[k], in, out);
        if (n == 0) break;  // it does not apply somewhere: fine
        ++returned;
        bool all_inert = true;
        for (uint32_t i = 0; i < n && all_inert; ++i) all_inert = element_inert(out[i]);
        if (all_inert) ++inert;
      }
      if (returned < points.size()) continue;
      PriorityProbeFinding f;
      f.priority = node;
      f.child = k;
      f.priority_text = c.describe(node);
      f.child_text = c.describe(children[k]);
      for (uint32_t j = k + 1; j < children.size(); ++j) f.starved.push_back(c.describe(children[j]));
      f.points = returned;
      f.inert_points = inert;
      f.message = f.priority_text + ": '" + f.child_text + "' returned an element at every one of " +
                  std::to_string(f.points) +
                  " points probed (a grid over the models and points far from them), so " +
                  quoted(f.starved) + " can never render";
      if (inert > 0)
        f.message += "; its elements were inert (every gain and bias zero) at " +
                     std::to_string(inert) + " of them";
      f.message += ". Is '" + f.child_text +
                   "' returning an element outside its region? A fixture that does not apply "
                   "returns no element.";
      found.push_back(std::move(f));
    }
  }
  return found;
}

}  // namespace vfix::render
