// force-limit, for a behaviour: vfix_behavior_info's bounds are what the
// host sizes the master's saturation and the slave's force control by. For
// the defaults and kRandomSets random parameter sets, over random ticks
// (with silent flags) and a smooth trajectory: |master_f_W| <=
// max_master_force; an ADMITTANCE command's |f_des| <= max_slave_force;
// every element the behaviour wrote (any not bitwise the one preloaded at
// its index) has 0 <= k <= max_stiffness, 0 <= b <= max_damping, finite
// non-negative deadbands and a rotation frame; it wrote at most
// max_master_elements and master_count <= preloaded + max_master_elements;
// nothing was written past master_capacity (a sentinel element after it).
// Tolerance: 1e-9 relative on the two forces (a force scaled down to its
// limit lands within rounding of it), none elsewhere. Non-finite values
// are finite-output's business and skipped here.
#include <Eigen/Core>

#include <algorithm>
#include <cmath>

#include "conform/behavior_samples.hpp"
#include "conform/check.hpp"
#include "conform/probe.hpp"
#include "conform/rng.hpp"

namespace vfix::conform {
namespace {

constexpr int kRandomSets = 8;
constexpr std::size_t kTicksPerSet = 384;
constexpr double kRelTolerance = 1e-9;

struct Worst {
  double master = 0, slave = 0, k = 0, b = 0;
  uint32_t written = 0;
};

std::string element_problem(const vfix_vf_element& e, const vfix_behavior_info& info, Worst& w) {
  for (int i = 0; i < 3; ++i) {
    for (double k : {e.k_pos[i], e.k_neg[i]}) {
      if (!(k >= 0)) return "stiffness " + num(k) + " N/m on axis " + std::to_string(i) + " is negative";
      w.k = std::max(w.k, k / std::max(info.max_stiffness, 1e-300));
      if (k > info.max_stiffness)
        return "stiffness " + num(k) + " N/m on axis " + std::to_string(i) +
               " exceeds max_stiffness " + num(info.max_stiffness) + " N/m";
    }
    for (double b : {e.b_pos[i], e.b_neg[i]}) {
      if (!(b >= 0)) return "damping " + num(b) + " N*s/m on axis " + std::to_string(i) + " is negative";
      w.b = std::max(w.b, b / std::max(info.max_damping, 1e-300));
      if (b > info.max_damping)
        return "damping " + num(b) + " N*s/m on axis " + std::to_string(i) + " exceeds max_damping " +
               num(info.max_damping) + " N*s/m";
    }
    for (double d : {e.deadband_pos[i], e.deadband_neg[i]})
      if (!(d >= 0)) return "deadband " + num(d) + " m is negative";
  }
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(e.R_WC);
  const double orth = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (!(orth <= 1e-6) || !(R.determinant() > 0))
    return "R_WC is not a rotation (|R^T R - I| = " + num(orth) + ", det " + num(R.determinant()) + ")";
  return {};
}

std::string tick_problem(const BehaviorRig& rig, const vfix_behavior_info& info, Worst& w) {
  const vfix_behavior_output& o = rig.out();
  if (!rig.sentinel_intact())
    return "evaluate wrote past master_capacity (" + std::to_string(o.master_capacity) + ")";
  const uint32_t limit = rig.preloaded() + info.max_master_elements;
  if (o.master_count > limit)
    return "master_count " + std::to_string(o.master_count) + " with " +
           std::to_string(rig.preloaded()) + " preloaded: more than max_master_elements " +
           std::to_string(info.max_master_elements) + " added";
  const double fm = rig.master_f().norm();
  if (std::isfinite(fm)) {
    w.master = std::max(w.master, fm / std::max(info.max_master_force, 1e-300));
    if (fm > info.max_master_force * (1 + kRelTolerance))
      return "|master_f_W| " + num(fm) + " N exceeds max_master_force " + num(info.max_master_force) + " N";
  }
  if (const vfix_device_command* s = rig.slave(); s != nullptr && s->mode == VFIX_CMD_ADMITTANCE &&
                                                  std::isfinite(s->f_des)) {
    w.slave = std::max(w.slave, std::abs(s->f_des) / std::max(info.max_slave_force, 1e-300));
    if (std::abs(s->f_des) > info.max_slave_force * (1 + kRelTolerance))
      return "admittance |f_des| " + num(std::abs(s->f_des)) + " N exceeds max_slave_force " +
             num(info.max_slave_force) + " N";
  }
  uint32_t written = 0;
  for (uint32_t e = 0; e < std::min(o.master_count, o.master_capacity); ++e) {
    if (rig.kept(e)) continue;
    ++written;
    if (!all_finite(rig.element(e))) continue;  // finite-output's business
    const std::string why = element_problem(rig.element(e), info, w);
    if (!why.empty()) return "element " + std::to_string(e) + " (written by the behaviour): " + why;
  }
  w.written = std::max(w.written, written);
  if (written > info.max_master_elements)
    return std::to_string(written) + " elements written, more than max_master_elements " +
           std::to_string(info.max_master_elements);
  return {};
}

}  // namespace

CheckResult check_force_limit_behavior(const Context& c) {
  const Subject& s = c.subject;
  Rng rng(c.options.seed, "force-limit");
  std::vector<std::pair<std::string, plugin::ParamSet>> sets;
  sets.emplace_back("the defaults", s.defaults());
  for (int i = 0; i < kRandomSets; ++i)
    sets.emplace_back("random set #" + std::to_string(i + 1), s.random_params(rng));

  Worst w;
  std::size_t ticks = 0;
  int created = 0;
  double t0 = 0;
  for (const auto& [set_name, params] : sets) {
    std::string error;
    std::unique_ptr<Instance> b = Instance::create(s, params, &error);
    if (b == nullptr) {
      if (created == 0 && set_name == "the defaults")
        return CheckResult::skip("cannot be created with its defaults (see create-destroy): " + error);
      continue;  // create-destroy's business
    }
    ++created;
    const vfix_behavior_info info = b->behavior_info();
    for (auto [value, name] : {std::pair{info.max_master_force, "max_master_force"},
                               {info.max_slave_force, "max_slave_force"},
                               {info.max_stiffness, "max_stiffness"},
                               {info.max_damping, "max_damping"}})
      if (!std::isfinite(value) || value < 0)
        return CheckResult::fail(std::string("get_info: ") + name + " " + num(value) +
                                 " is not a finite non-negative bound");
    const std::string where = set_name == "the defaults" ? "" : " {" + Subject::describe(params) + "}";
    BehaviorRig rig(info, c.ref.workspace.origin_probe);
    const std::vector<BehaviorSample> random = random_ticks(c.ref.workspace, rng, kTicksPerSet, t0, true);
    for (std::size_t i = 0; i < random.size(); ++i) {
      rig.tick(*b, random[i], i % 64 == 0);
      ++ticks;
      const std::string why = tick_problem(rig, info, w);
      if (!why.empty())
        return CheckResult::fail(why + " at " + describe_tick(random[i]) + ", " + set_name + where);
    }
    t0 += static_cast<double>(kTicksPerSet + 1) * kTickSeconds;
    const std::vector<Trajectory> trs = smooth_trajectories(c.ref.workspace, rng, 1, 600);
    const Trajectory& tr = trs.back();
    for (std::size_t i = 0; i < tr.ticks.size(); ++i) {
      BehaviorSample k = tr.ticks[i];
      k.t += t0;
      rig.tick(*b, k, i == 0);
      ++ticks;
      const std::string why = tick_problem(rig, info, w);
      if (!why.empty())
        return CheckResult::fail(why + " on " + tr.name + " at " + describe_tick(k) + ", " + set_name + where);
    }
    t0 += static_cast<double>(tr.ticks.size() + 1) * kTickSeconds;
  }
  return CheckResult::pass(std::to_string(ticks) + " ticks over " + std::to_string(created) +
                           " parameter sets within the declared bounds: master force up to " +
                           num(w.master * 100) + "%, f_des up to " + num(w.slave * 100) +
                           "%, k up to " + num(w.k * 100) + "%, b up to " + num(w.b * 100) +
                           "%, up to " + std::to_string(w.written) + " elements written")
      .metric("worst_master_force_ratio", w.master)
      .metric("worst_slave_force_ratio", w.slave)
      .metric("worst_stiffness_ratio", w.k)
      .metric("worst_damping_ratio", w.b)
      .metric("max_elements_written", w.written);
}

}  // namespace vfix::conform
