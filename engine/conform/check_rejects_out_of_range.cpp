// rejects-out-of-range: the schema's range is a promise the plugin keeps
// too. For every runtime parameter the plugin's own set_param (called
// directly, with no host check before it) must refuse values just and far
// below the minimum, just and far above the maximum, NaN and the
// infinities (and, for INT and BOOL, a fraction), return non-zero and
// write a message naming the parameter; an index past the schema must be
// refused too, and a refused value must leave the output as it was. The
// host side: ParamSet refuses the same values for creation with a message
// naming the parameter.
#include <cmath>
#include <limits>

#include "conform/check.hpp"
#include "conform/fixed_probe.hpp"
#include "conform/probe.hpp"

namespace vfix::conform {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

bool ranged(uint32_t type) {
  return type == VFIX_PARAM_REAL || type == VFIX_PARAM_INT || type == VFIX_PARAM_BOOL ||
         type == VFIX_PARAM_VEC3;
}

std::vector<double> bad_values(const vfix_param_desc& q) {
  const double lo = q.type == VFIX_PARAM_BOOL ? 0.0 : q.min;
  const double hi = q.type == VFIX_PARAM_BOOL ? 1.0 : q.max;
  const double far = std::max(1.0, hi - lo);
  std::vector<double> v = {std::nextafter(lo, -kInf), lo - far, std::nextafter(hi, kInf), hi + far,
                           std::numeric_limits<double>::quiet_NaN(), kInf, -kInf};
  if ((q.type == VFIX_PARAM_INT || q.type == VFIX_PARAM_BOOL) && hi - lo >= 1) v.push_back(lo + 0.5);
  return v;
}

bool names(const std::string& message, const char* name) {
  return !message.empty() && message.find(name) != std::string::npos;
}

}  // namespace

CheckResult check_rejects_out_of_range(const Context& c) {
  const Subject& s = c.subject;
  const vfix_plugin_descriptor& d = s.desc();

  // The host: ParamSet, for creation values.
  int host_refusals = 0;
  for (uint32_t i = 0; i < d.param_count; ++i) {
    const vfix_param_desc& q = d.params[i];
    if (!ranged(q.type)) continue;
    for (double bad : bad_values(q)) {
      plugin::ParamSet p = s.defaults();
      std::string error;
      const bool accepted = q.type == VFIX_PARAM_VEC3
                                ? p.set_vec3(q.name, {bad, q.default_vec[1], q.default_vec[2]}, &error)
                                : p.set(q.name, bad, &error);
      if (accepted)
        return CheckResult::fail("the host accepted " + num(bad) + " for creation parameter '" +
                                 q.name + "' (range " + num(q.min) + " to " + num(q.max) + ")");
      if (!names(error, q.name))
        return CheckResult::fail("the host refused " + num(bad) + " for '" + q.name +
                                 "' with a message that does not name it: \"" + error + "\"");
      ++host_refusals;
    }
  }

  CheckResult skip;
  std::unique_ptr<Instance> f = default_instance(c, &skip);
  if (f == nullptr) return skip;

  // What the output was before, if it is repeatable at a fixed input (a
  // fixture's elements, a behaviour's whole output).
  const bool evaluates = s.is_fixture() || s.is_behavior();
  const Vec3 p0 = c.ref.workspace.surface.front();
  FixedProbe probe(c, *f);
  std::string before, again;
  bool repeatable = false;
  if (evaluates) {
    // Three equal probes: an output that drifts by itself (a clock, a
    // counter) can repeat twice by chance and then look changed by a
    // refused set_param; deterministic is the check that reports drift.
    probe.at(p0, before);
    repeatable = true;
    for (int k = 0; k < 2 && repeatable; ++k) {
      probe.at(p0, again);
      repeatable = before == again;
    }
  }

  int plugin_refusals = 0;
  int runtime = 0;
  for (uint32_t i = 0; i < d.param_count; ++i) {
    const vfix_param_desc& q = d.params[i];
    if ((q.flags & VFIX_PARAM_FLAG_RUNTIME) == 0 || !ranged(q.type)) continue;
    ++runtime;
    if (!f->has_set_param())
      return CheckResult::fail(std::string("parameter '") + q.name +
                               "' is flagged runtime but the plugin has no set_param");
    const int components = q.type == VFIX_PARAM_VEC3 ? 3 : 1;
    for (int comp = 0; comp < components; ++comp) {
      for (double bad : bad_values(q)) {
        vfix_param_value v{};
        v.number = bad;
        for (int k = 0; k < 3; ++k) v.vec[k] = q.default_vec[k];
        v.vec[comp] = bad;
        std::string error;
        const std::string what = (components == 3 ? "component " + std::to_string(comp) + " = " : "") +
                                 num(bad) + " for '" + q.name + "' (range " + num(q.min) + " to " +
                                 num(q.max) + ")";
        if (f->set_param(i, v, &error) == 0)
          return CheckResult::fail("set_param accepted " + what);
        if (!names(error, q.name))
          return CheckResult::fail("set_param refused " + what + " with a message that does not name "
                                   "the parameter: \"" + error + "\"");
        ++plugin_refusals;
      }
    }
  }
  if (f->has_set_param()) {
    vfix_param_value v{};
    std::string error;
    if (f->set_param(d.param_count, v, &error) == 0)
      return CheckResult::fail("set_param accepted index " + std::to_string(d.param_count) +
                               ", past the last parameter");
  }
  if (repeatable) {
    std::string after;
    probe.at(p0, after);
    if (after != before) {
      // Changed, and repeatably so: the refusal left a trace. A new output
      // that does not repeat is drift (deterministic's to report).
      std::string after2, after3;
      probe.at(p0, after2);
      probe.at(p0, after3);
      if (after2 == after && after3 == after)
        return CheckResult::fail("a refused set_param changed the output at " + mm(p0));
    }
  }
  return CheckResult::pass(std::to_string(plugin_refusals) + " bad values refused by set_param over " +
                           std::to_string(runtime) + " runtime parameters, " +
                           std::to_string(host_refusals) + " by the host")
      .metric("plugin_refusals", plugin_refusals)
      .metric("host_refusals", host_refusals);
}

}  // namespace vfix::conform
