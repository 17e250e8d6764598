// device-timing: read and write share the tick with every fixture and the
// renderer, so each must take bounded time: a non-blocking socket call and
// a parse, never a wait. Each call of a second of 1 kHz ticks is timed on
// the steady clock; the 99th percentile of read + write must be within
// --device-budget-us (100 us by default; WARN over it, FAIL under
// --strict), the slowest call is reported alongside. The count is half of
// --device-ticks (1000 by default), each command a tenth of them in turn.
#include <chrono>

#include "conform/check.hpp"
#include "conform/device_clock.hpp"
#include "conform/device_rig.hpp"
#include "conform/timing_stats.hpp"

namespace vfix::conform {

namespace {
using DeviceTimingClock = std::chrono::steady_clock;
constexpr int kDeviceTimingWarmup = 100;
}  // namespace

CheckResult check_device_timing(const Context& c) {
  CheckResult why;
  std::unique_ptr<DeviceRig> d = DeviceRig::active(c, /*needs_stats=*/false, &why);
  if (d == nullptr) return why;
  DeviceClock clock;
  vfix_device_state s{};
  d->read(clock.now(), s);
  const std::vector<vfix_device_command> cmds = d->commands(0.1 * d->info().max_force, s.p_WT);
  const int ticks = c.options.device_ticks / 2;
  const int per_command = ticks / 10;
  std::vector<double> us;
  us.reserve(static_cast<std::size_t>(ticks));
  for (int k = 0; k < kDeviceTimingWarmup + ticks; ++k) {
    const double t = clock.now();
    const auto t0 = DeviceTimingClock::now();
    s = vfix_device_state{};
    s.struct_size = sizeof s;
    d->api().read(d->self(), t, &s);
    d->write(t, cmds[static_cast<std::size_t>(k / per_command) % cmds.size()]);
    const auto t1 = DeviceTimingClock::now();
    if (k >= kDeviceTimingWarmup) us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    clock.tick();
  }
  d->deactivate();
  return timing_verdict(c, us, c.options.device_budget_us);
}

}  // namespace vfix::conform
