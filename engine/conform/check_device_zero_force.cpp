// device-zero-force: the dVRK keeps the last command forever, so a device
// must itself put zero on the wire when the host says so: on a NONE
// command (the engine's watchdog fired, or no mode), on deactivate, and in
// place of any command it refuses; and it never commands more than its
// declared max_force, whatever it is asked. Observed through the force the
// device reports it last commanded (vfix_device_link_stats.last_force,
// ABI 1.4); a device that reports no link stats is SKIPped. The wire
// itself is the device's own tests' business (its emulator records it).
#include <cmath>
#include <limits>

#include "conform/check.hpp"
#include "conform/device_clock.hpp"
#include "conform/device_rig.hpp"
#include "conform/probe.hpp"

namespace vfix::conform {

namespace {

// Write `cmd`, then a few ticks of reads (a device may send on read).
double commanded(DeviceRig& d, DeviceClock& clock, const vfix_device_command& cmd) {
  vfix_device_state s{};
  d.read(clock.now(), s);
  d.write(clock.now(), cmd);
  for (int i = 0; i < 3; ++i, clock.tick()) d.read(clock.now(), s);
  vfix_device_link_stats st{};
  d.stats(st);
  return st.last_force;
}

}  // namespace

CheckResult check_device_zero_force(const Context& c) {
  CheckResult why;
  std::unique_ptr<DeviceRig> d = DeviceRig::active(c, /*needs_stats=*/true, &why);
  if (d == nullptr) return why;
  vfix_device_link_stats st{};
  DeviceClock clock;
  vfix_device_state s{};
  d->read(clock.now(), s);
  const double limit = d->info().max_force;
  const double tol = 1e-9 * std::max(1.0, limit);
  std::vector<vfix_device_command> cmds = d->commands(0.5 * limit, s.p_WT);
  const vfix_device_command none = cmds.front();
  bool any_force = false;
  for (std::size_t i = 1; i < cmds.size(); ++i) {
    const uint32_t mode = cmds[i].mode;
    if (mode == VFIX_CMD_SERVO_CP) continue;  // no force in it
    const std::string m = command_mode_name(mode);
    const double f = commanded(*d, clock, cmds[i]);
    if (!(f <= limit + tol)) return CheckResult::fail(m + " of half the limit commanded " + num(f) + " N");
    any_force = any_force || f > 0;
    const double z = commanded(*d, clock, none);
    if (z != 0) return CheckResult::fail("NONE after " + m + " left " + num(z) + " N commanded");

    // Ten times the limit, and a NaN one.
    vfix_device_command big = cmds[i];
    for (double& x : big.f_T_W) x *= 20;
    big.f_des *= 20;
    for (uint32_t e = 0; e < big.ci_count; ++e)
      for (double& k : big.ci[e].k_neg) k *= 20;
    const double fb = commanded(*d, clock, big);
    if (!(fb <= limit + tol))
      return CheckResult::fail(m + " of ten times the limit commanded " + num(fb) + " N (limit " +
                               num(limit) + " N)");
    vfix_device_command bad = cmds[i];
    bad.f_T_W[0] = std::numeric_limits<double>::quiet_NaN();
    if (mode == VFIX_CMD_ADMITTANCE) bad.f_des = std::numeric_limits<double>::quiet_NaN();
    if (bad.ci_count > 0) bad.ci[0].p_WC[0] = std::numeric_limits<double>::quiet_NaN();
    const double fn = commanded(*d, clock, bad);
    if (!(fn <= limit + tol) || !std::isfinite(fn))
      return CheckResult::fail(m + " with a NaN commanded " + num(fn) + " N");
  }
  // cmds: NONE, then the force modes, SERVO_CP last.
  const bool has_force_mode = cmds.size() > 1 && cmds[1].mode != VFIX_CMD_SERVO_CP;
  if (!any_force && has_force_mode)
    return CheckResult::fail("no force command raised last_force above 0: the device does not "
                             "report what it commands");

  // Deactivate with a force applied.
  if (has_force_mode) commanded(*d, clock, cmds[1]);
  if (d->deactivate() != 0) return CheckResult::fail("deactivate failed");
  d->stats(st);
  if (st.last_force != 0)
    return CheckResult::fail("deactivate left " + num(st.last_force) + " N commanded");
  return CheckResult::pass("zero on NONE and on deactivate; |f| <= " + num(limit) +
                           " N for ten times the limit and for NaN commands");
}

}  // namespace vfix::conform
