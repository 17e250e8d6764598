// timing: the haptic loop has 1 ms a tick (less at higher rates) for the
// devices, every fixture and the renderer; a slow evaluate is a missed
// deadline, felt as a buzz or a loss of stiffness. Calls follow the closed
// paths tick by tick (coherent, as a hand moves) after kWarmup unmeasured
// calls; each call is timed on the steady clock and the 99th percentile
// must be within --budget-us (20 us by default). A shared machine makes
// this noisy, so over budget WARNs, and FAILs only under --strict (level
// 2). The spread of a fixed reference workload timed the same way is
// reported alongside as the machine's noise.
#include <chrono>

#include "conform/check.hpp"
#include "conform/probe.hpp"
#include "conform/timing_stats.hpp"

namespace vfix::conform {

namespace {
using Clock = std::chrono::steady_clock;
}  // namespace

CheckResult check_timing(const Context& c) {
  CheckResult skip;
  std::unique_ptr<Instance> f = default_instance(c, &skip);
  if (f == nullptr) return skip;
  Elements out(element_capacity(f->info()));
  std::vector<vfix_fixture_input> inputs;
  for (const Path& path : c.ref.workspace.loops)
    for (std::size_t k = 1; k < path.points.size(); ++k)
      inputs.push_back(make_input(0, path.points[k], (path.points[k] - path.points[k - 1]) / kTickSeconds));
  if (inputs.empty()) return CheckResult::skip("no workspace paths");
  std::vector<double> us;
  us.reserve(kTimingCalls);
  double t = 0;
  for (int i = 0; i < kTimingWarmup + kTimingCalls; ++i) {
    vfix_fixture_input in = inputs[static_cast<std::size_t>(i) % inputs.size()];
    in.t = t;
    t += kTickSeconds;
    const auto t0 = Clock::now();
    out.evaluate(*f, in);
    const auto t1 = Clock::now();
    if (i >= kTimingWarmup) us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
  }
  return timing_verdict(c, us);
}

}  // namespace vfix::conform
