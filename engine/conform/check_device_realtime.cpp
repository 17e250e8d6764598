// device-realtime: read and write run on the haptic thread each tick. The
// rt guard counts allocations, locks and throws in each call over two
// seconds of ticks at 1 kHz (real time: a networked device's datagrams
// arrive and are parsed in these calls), cycling through every command
// mode the device declares. --device-ticks changes the count (the
// suite's own tests under a sanitizer); a twentieth of it goes to each
// command in turn, so that every declared mode is still driven.
#include "conform/check.hpp"
#include "conform/device_clock.hpp"
#include "conform/device_rig.hpp"
#include "conform/rt_counts_text.hpp"
#include "core/rt_guard.hpp"

namespace vfix::conform {

CheckResult check_device_realtime(const Context& c) {
  const rt::Features feats = rt::features();
  if (!feats.allocations)
    return CheckResult::skip("the rt guard is not in this process: run the vfix executable");
  CheckResult why;
  std::unique_ptr<DeviceRig> d = DeviceRig::active(c, /*needs_stats=*/false, &why);
  if (d == nullptr) return why;
  DeviceClock clock;
  vfix_device_state s{};
  d->read(clock.now(), s);
  const std::vector<vfix_device_command> cmds = d->commands(0.1 * d->info().max_force, s.p_WT);

  const int ticks = c.options.device_ticks;
  const int per_command = ticks / 20;
  rt::Counts total;
  int first_bad = -1;
  const char* where = "";
  for (int k = 0; k < ticks; ++k) {
    const double t = clock.now();
    s = vfix_device_state{};
    s.struct_size = sizeof s;
    rt::reset();
    rt::arm();
    d->api().read(d->self(), t, &s);
    rt::disarm();
    rt::Counts rc = rt::counts();
    rt::reset();
    rt::arm();
    d->write(t, cmds[static_cast<std::size_t>(k / per_command) % cmds.size()]);
    rt::disarm();
    const rt::Counts wc = rt::counts();
    total += rc;
    total += wc;
    if (first_bad < 0 && (rt::any(rc) || rt::any(wc))) {
      first_bad = k;
      where = rt::any(rc) ? "read" : "write";
    }
    clock.tick();
  }
  d->deactivate();
  const std::string n = std::to_string(ticks);
  if (first_bad >= 0)
    return CheckResult::fail(describe(total) + " in " + n + " ticks of read and write; the first in " +
                             where + " at tick #" + std::to_string(first_bad + 1))
        .metric("allocations", static_cast<double>(total.allocations))
        .metric("locks", static_cast<double>(total.locks))
        .metric("throws", static_cast<double>(total.throws));
  if (!feats.locks || !feats.throws)
    return CheckResult::warn("no allocation in " + n +
                             " ticks of read and write; locks and throws are not counted in this "
                             "build (sanitizers own those hooks)");
  return CheckResult::pass("no allocation, lock or throw in " + n + " ticks of read and write")
      .metric("ticks", ticks);
}

}  // namespace vfix::conform
