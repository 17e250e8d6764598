// timing, for a behaviour: as for fixtures, one evaluate (not the
// engine's output preset, done before the clock starts) along the smooth
// trajectories tick by tick, entered at each trajectory's start (enter not
// timed); kTimingWarmup unmeasured calls, then kTimingCalls timed. Over
// budget WARNs, FAILs only under --strict.
#include <chrono>

#include "conform/behavior_samples.hpp"
#include "conform/check.hpp"
#include "conform/probe.hpp"
#include "conform/rng.hpp"
#include "conform/timing_stats.hpp"

namespace vfix::conform {
namespace {
using Clock = std::chrono::steady_clock;
}  // namespace

CheckResult check_timing_behavior(const Context& c) {
  CheckResult skip;
  std::unique_ptr<Instance> b = default_instance(c, &skip);
  if (b == nullptr) return skip;
  BehaviorRig rig(b->behavior_info(), c.ref.workspace.origin_probe);
  Rng rng(c.options.seed, "timing");
  const std::vector<Trajectory> trs = smooth_trajectories(c.ref.workspace, rng, 4, 1000);
  std::vector<double> us;
  us.reserve(kTimingCalls);
  double t0 = 0;
  int i = 0;
  while (i < kTimingWarmup + kTimingCalls) {
    for (const Trajectory& tr : trs) {
      for (std::size_t k = 0; k < tr.ticks.size() && i < kTimingWarmup + kTimingCalls; ++k, ++i) {
        BehaviorSample s = tr.ticks[k];
        s.t += t0;
        rig.prepare(s);
        if (k == 0) rig.enter(*b);
        const auto start = Clock::now();
        rig.evaluate(*b);
        const auto end = Clock::now();
        if (i >= kTimingWarmup) us.push_back(std::chrono::duration<double, std::micro>(end - start).count());
      }
      t0 += static_cast<double>(tr.ticks.size() + 1) * kTickSeconds;
    }
  }
  return timing_verdict(c, us);
}

}  // namespace vfix::conform
