// force-limit: vfix_fixture_info's bounds are what the host sizes its
// saturation and stability margins by; an element past them pushes the
// hand harder or more stiffly than the fixture promised. For each element
// over the workspace samples (at rest, 50 mm/s and 0.5 m/s) and along the
// closed paths: 0 <= k <= max_stiffness and 0 <= b <= max_damping per axis
// and sign; the bias at the frame origin at rest, |(max(|a+_i|, |a-_i|))_i|
// <= max_force; R_WC a rotation (|R^T R - I| <= 1e-6, det > 0); deadbands
// finite and >= 0; the count <= max_elements; and nothing written past the
// capacity given (a sentinel element after it, and capacity 0). Then the
// renderer's force on a tool at rest is bounded by
// max_elements * (max_force + max_stiffness * |e|).
#include <Eigen/Core>

#include <cmath>
#include <cstring>

#include "conform/check.hpp"
#include "conform/probe.hpp"
#include "conform/rng.hpp"

namespace vfix::conform {
namespace {

std::string element_problem(const vfix_vf_element& e, const vfix_fixture_info& info, bool has_damping,
                            double& worst_k, double& worst_b, double& worst_a) {
  for (int i = 0; i < 3; ++i) {
    for (double k : {e.k_pos[i], e.k_neg[i]}) {
      if (!(k >= 0)) return "stiffness " + num(k) + " N/m on axis " + std::to_string(i) + " is negative";
      worst_k = std::max(worst_k, k / std::max(info.max_stiffness, 1e-300));
      if (k > info.max_stiffness)
        return "stiffness " + num(k) + " N/m on axis " + std::to_string(i) + " exceeds max_stiffness " +
               num(info.max_stiffness) + " N/m";
    }
    for (double b : {e.b_pos[i], e.b_neg[i]}) {
      if (!(b >= 0)) return "damping " + num(b) + " N*s/m on axis " + std::to_string(i) + " is negative";
      if (has_damping) {
        worst_b = std::max(worst_b, b / std::max(info.max_damping, 1e-300));
        if (b > info.max_damping)
          return "damping " + num(b) + " N*s/m on axis " + std::to_string(i) + " exceeds max_damping " +
                 num(info.max_damping) + " N*s/m";
      }
    }
    for (double d : {e.deadband_pos[i], e.deadband_neg[i]})
      if (!(d >= 0) || !std::isfinite(d)) return "deadband " + num(d) + " m is negative or not finite";
  }
  const Eigen::Vector3d a(std::max(std::abs(e.a_pos[0]), std::abs(e.a_neg[0])),
                          std::max(std::abs(e.a_pos[1]), std::abs(e.a_neg[1])),
                          std::max(std::abs(e.a_pos[2]), std::abs(e.a_neg[2])));
  worst_a = std::max(worst_a, a.norm() / std::max(info.max_force, 1e-300));
  if (!(a.norm() <= info.max_force))
    return "bias " + num(a.norm()) + " N at the frame origin exceeds max_force " + num(info.max_force) + " N";
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(e.R_WC);
  const double orth = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (!(orth <= 1e-6) || !(R.determinant() > 0))
    return "R_WC is not a rotation (|R^T R - I| = " + num(orth) + ", det " + num(R.determinant()) + ")";
  return {};
}

}  // namespace

CheckResult check_force_limit(const Context& c) {
  CheckResult skip;
  std::unique_ptr<Instance> f = default_instance(c, &skip);
  if (f == nullptr) return skip;
  const vfix_fixture_info info = f->info();
  const bool has_damping = info.struct_size >= sizeof(vfix_fixture_info);
  for (auto [value, name] : {std::pair{info.max_stiffness, "max_stiffness"}, {info.max_force, "max_force"},
                             {has_damping ? info.max_damping : 0.0, "max_damping"}})
    if (!std::isfinite(value) || value < 0)
      return CheckResult::fail(std::string("get_info: ") + name + " " + num(value) +
                               " is not a finite non-negative bound");
  if (info.max_elements == 0) return CheckResult::fail("get_info: max_elements is 0");

  const uint32_t cap = element_capacity(info);
  std::vector<vfix_vf_element> buf(cap + 1);
  vfix_vf_element sentinel;
  std::memset(&sentinel, 0xA5, sizeof sentinel);

  Rng rng(c.options.seed, "force-limit");
  std::vector<vfix_fixture_input> inputs;
  double t = 0;
  for (const Vec3& p : c.ref.workspace.all()) {
    for (double speed : {0.0, 0.05, 0.5}) {
      const Vec3 dir = Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)).normalized();
      inputs.push_back(make_input(t, p, speed * dir));
      t += kTickSeconds;
    }
  }
  for (const Path& path : c.ref.workspace.loops)
    for (std::size_t i = 10; i < path.points.size(); i += 10) {
      inputs.push_back(make_input(t, path.points[i], (path.points[i] - path.points[i - 1]) / kTickSeconds));
      t += kTickSeconds;
    }

  double worst_k = 0, worst_b = 0, worst_a = 0;
  uint32_t most = 0;
  for (std::size_t n = 0; n < inputs.size(); ++n) {
    const vfix_fixture_input& in = inputs[n];
    const Vec3 p(in.p_WT[0], in.p_WT[1], in.p_WT[2]);
    // Capacity cap, and every 16th call exactly max_elements and 0, each
    // with the sentinel right after.
    const uint32_t room = n % 16 == 1 ? 0 : (n % 16 == 2 ? std::min(info.max_elements, cap) : cap);
    std::memcpy(&buf[room], &sentinel, sizeof sentinel);
    const uint32_t k = f->evaluate(in, buf.data(), room);
    if (std::memcmp(&buf[room], &sentinel, sizeof sentinel) != 0)
      return CheckResult::fail("evaluate wrote past the capacity it was given (" + std::to_string(room) +
                               ") at " + mm(p));
    if (k > room)
      return CheckResult::fail("evaluate returned " + std::to_string(k) + " elements for a capacity of " +
                               std::to_string(room) + " at " + mm(p));
    most = std::max(most, k);
    if (k > info.max_elements)
      return CheckResult::fail("evaluate returned " + std::to_string(k) + " elements, more than "
                               "max_elements " + std::to_string(info.max_elements) + ", at " + mm(p));
    for (uint32_t e = 0; e < k; ++e) {
      if (!all_finite(buf[e])) continue;  // finite-output's business
      const std::string why = element_problem(buf[e], info, has_damping, worst_k, worst_b, worst_a);
      if (!why.empty())
        return CheckResult::fail("element " + std::to_string(e) + " at " + mm(p) + ": " + why);
    }
  }
  CheckResult r = CheckResult::pass(
      std::to_string(inputs.size()) + " calls within the declared bounds: k up to " +
      num(worst_k * 100) + "%, b up to " + num(worst_b * 100) + "%, bias up to " + num(worst_a * 100) +
      "% of the limits, up to " + std::to_string(most) + " of " + std::to_string(info.max_elements) +
      " elements" + (has_damping ? "" : " (ABI 1.0 info: damping unbounded, not checked)"));
  return r.metric("worst_stiffness_ratio", worst_k)
      .metric("worst_damping_ratio", worst_b)
      .metric("worst_bias_ratio", worst_a)
      .metric("max_elements_seen", most);
}

}  // namespace vfix::conform
