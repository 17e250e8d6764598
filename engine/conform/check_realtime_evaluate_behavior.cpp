// realtime-evaluate, for a behaviour: enter and evaluate run on the haptic
// thread. The rt guard is armed around each call (the output preset, the
// engine's work, outside it): enter at the first of 512 random ticks (with
// silent flags) and again every 64 ticks, evaluate at each; then enter and
// evaluate tick by tick along four smooth trajectories. Under ASan/TSan
// only allocations are counted: a clean run then WARNs.
#include "conform/rt_counts_text.hpp"
#include "conform/behavior_samples.hpp"
#include "conform/check.hpp"
#include "conform/probe.hpp"
#include "conform/rng.hpp"
#include "core/rt_guard.hpp"

namespace vfix::conform {
namespace {

constexpr std::size_t kRandomTicks = 512;
constexpr std::size_t kReenterEvery = 64;
constexpr std::size_t kTrajectories = 4;

}  // namespace

CheckResult check_realtime_evaluate_behavior(const Context& c) {
  const rt::Features feats = rt::features();
  if (!feats.allocations)
    return CheckResult::skip("the rt guard is not in this process: run the vfix executable");
  CheckResult skip;
  std::unique_ptr<Instance> b = default_instance(c, &skip);
  if (b == nullptr) return skip;
  BehaviorRig rig(b->behavior_info(), c.ref.workspace.origin_probe);

  Rng rng(c.options.seed, "realtime-evaluate");
  struct Call {
    BehaviorSample s;
    bool enter;
  };
  std::vector<Call> calls;
  for (const BehaviorSample& s : random_ticks(c.ref.workspace, rng, kRandomTicks, 0, true))
    calls.push_back({s, calls.size() % kReenterEvery == 0});
  const std::vector<Trajectory> trs = smooth_trajectories(c.ref.workspace, rng, 1, 400);
  double t = static_cast<double>(kRandomTicks) * kTickSeconds;
  for (std::size_t k = 0; k < kTrajectories && k < trs.size(); ++k) {
    const Trajectory& tr = trs[(k * trs.size()) / kTrajectories];
    for (std::size_t i = 0; i < tr.ticks.size(); ++i) {
      Call call{tr.ticks[i], i == 0};
      call.s.t += t;
      calls.push_back(call);
    }
    t += static_cast<double>(tr.ticks.size() + 1) * kTickSeconds;
  }

  rt::Counts total;
  std::size_t first_bad = calls.size();
  std::string first_in;
  std::size_t enters = 0;
  for (std::size_t i = 0; i < calls.size(); ++i) {
    rig.prepare(calls[i].s);
    for (int phase = calls[i].enter ? 0 : 1; phase < 2; ++phase) {
      rt::reset();
      rt::arm();
      if (phase == 0)
        rig.enter(*b);
      else
        rig.evaluate(*b);
      rt::disarm();
      const rt::Counts k = rt::counts();
      total += k;
      if (phase == 0) ++enters;
      if (first_bad == calls.size() && rt::any(k)) {
        first_bad = i;
        first_in = phase == 0 ? "enter" : "evaluate";
      }
    }
  }
  const std::string n = std::to_string(calls.size()) + " evaluate and " + std::to_string(enters) + " enter calls";
  if (first_bad < calls.size()) {
    const std::string what = describe(total);
    return CheckResult::fail(what + " in " + n + "; the first in " + first_in + " at tick #" +
                             std::to_string(first_bad + 1) + ", master at " + mm(calls[first_bad].s.p_m) +
                             (first_bad == 0 ? " (the first call)" : "") + replay(c))
        .metric("allocations", static_cast<double>(total.allocations))
        .metric("locks", static_cast<double>(total.locks))
        .metric("throws", static_cast<double>(total.throws));
  }
  if (!feats.locks || !feats.throws)
    return CheckResult::warn("no allocation in " + n +
                             "; locks and throws are not counted in this build "
                             "(sanitizers own those hooks)");
  return CheckResult::pass("no allocation, lock or throw in " + n)
      .metric("calls", static_cast<double>(calls.size()))
      .metric("enters", static_cast<double>(enters));
}

}  // namespace vfix::conform
