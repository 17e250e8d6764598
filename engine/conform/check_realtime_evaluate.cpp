// realtime-evaluate: evaluate runs on the haptic thread, where an
// allocation, a lock or a throw can cost a deadline. The rt guard (the
// interposer linked into the vfix executable) is armed around each call on
// this thread and counts malloc/new, pthread locks and __cxa_throw (which
// sees a throw even when the SDK glue catches it at the ABI boundary).
// Inputs: every workspace sample with a random velocity, then two closed
// paths tick by tick; the very first call is armed too (a lazy first-call
// allocation is still one on the haptic thread). Under ASan/TSan only
// allocations are counted: a clean run then WARNs that locks and throws
// were not checked.
#include "conform/rt_counts_text.hpp"
#include "conform/check.hpp"
#include "conform/probe.hpp"
#include "conform/rng.hpp"
#include "core/rt_guard.hpp"

namespace vfix::conform {

CheckResult check_realtime_evaluate(const Context& c) {
  const rt::Features feats = rt::features();
  if (!feats.allocations)
    return CheckResult::skip("the rt guard is not in this process: run the vfix executable");
  CheckResult skip;
  std::unique_ptr<Instance> f = default_instance(c, &skip);
  if (f == nullptr) return skip;
  Elements out(element_capacity(f->info()));

  std::vector<vfix_fixture_input> inputs;
  Rng rng(c.options.seed, "realtime-evaluate");
  double t = 0;
  for (const Vec3& p : c.ref.workspace.all()) {
    inputs.push_back(make_input(t, p, Vec3(rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1),
                                           rng.uniform(-0.1, 0.1))));
    t += kTickSeconds;
  }
  for (std::size_t k = 0; k < 2 && k < c.ref.workspace.loops.size(); ++k) {
    const auto& pts = c.ref.workspace.loops[k * 3].points;
    for (std::size_t i = 1; i < pts.size(); ++i) {
      inputs.push_back(make_input(t, pts[i], (pts[i] - pts[i - 1]) / kTickSeconds));
      t += kTickSeconds;
    }
  }

  rt::Counts total;
  std::size_t first_bad = inputs.size();
  rt::Counts first;
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    rt::reset();
    rt::arm();
    out.evaluate(*f, inputs[i]);
    rt::disarm();
    const rt::Counts k = rt::counts();
    total += k;
    if (first_bad == inputs.size() && rt::any(k)) {
      first_bad = i;
      first = k;
    }
  }
  const std::string n = std::to_string(inputs.size());
  if (first_bad < inputs.size()) {
    const std::string what = describe(total);
    const Vec3 p(inputs[first_bad].p_WT[0], inputs[first_bad].p_WT[1], inputs[first_bad].p_WT[2]);
    return CheckResult::fail(what + " in " + n + " evaluate calls; the first at call #" +
                             std::to_string(first_bad + 1) + " " + mm(p) +
                             (first_bad == 0 ? " (the first call)" : "") + replay(c))
        .metric("allocations", static_cast<double>(total.allocations))
        .metric("locks", static_cast<double>(total.locks))
        .metric("throws", static_cast<double>(total.throws));
  }
  if (!feats.locks || !feats.throws)
    return CheckResult::warn("no allocation in " + n +
                             " evaluate calls; locks and throws are not counted in this build "
                             "(sanitizers own those hooks)");
  return CheckResult::pass("no allocation, lock or throw in " + n + " evaluate calls")
      .metric("calls", static_cast<double>(inputs.size()));
}

}  // namespace vfix::conform
