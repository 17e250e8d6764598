// device-watchdog: the dVRK has no command timeout and keeps the last
// wrench forever, so a device whose host stops writing (the engine
// stalled, or died between two ticks) must fall to zero force by itself
// within its declared watchdog. The host keeps reading but stops writing
// after a force command; the force the device reports it commands
// (link_stats.last_force) must be zero within twice the watchdog, with a
// silent trip counted, and a new command must be taken afterwards.
#include "conform/check.hpp"
#include "conform/device_clock.hpp"
#include "conform/device_rig.hpp"
#include "conform/probe.hpp"

namespace vfix::conform {

CheckResult check_device_watchdog(const Context& c) {
  CheckResult why;
  std::unique_ptr<DeviceRig> d = DeviceRig::active(c, /*needs_stats=*/true, &why);
  if (d == nullptr) return why;
  vfix_device_link_stats st{};
  DeviceClock clock;
  vfix_device_state s{};
  d->read(clock.now(), s);
  const vfix_device_info info = d->info();
  const std::vector<vfix_device_command> cmds = d->commands(0.5 * info.max_force, s.p_WT);
  // cmds: NONE, then the force modes (SERVO_CF, SERVO_CI, ADMITTANCE), SERVO_CP last.
  if (cmds.size() < 2 || cmds[1].mode == VFIX_CMD_SERVO_CP)
    return CheckResult::skip("the device declares no force command (SERVO_CF, SERVO_CI or ADMITTANCE)");
  const vfix_device_command& force = cmds[1];
  const double watchdog = info.watchdog > 0 ? info.watchdog : 0.030;

  for (int i = 0; i < 20; ++i, clock.tick()) {
    d->read(clock.now(), s);
    d->write(clock.now(), force);
  }
  d->stats(st);
  const uint64_t trips0 = st.silent_trips;
  if (st.last_force == 0)
    return CheckResult::fail("a force command left last_force at 0: nothing to watch");
  const double t_stop = clock.now();
  double t_zero = -1;
  while (clock.now() - t_stop < 4 * watchdog + 0.05) {
    d->read(clock.now(), s);
    d->stats(st);
    if (st.last_force == 0) {
      t_zero = clock.now() - t_stop;
      break;
    }
    clock.tick();
  }
  if (t_zero < 0)
    return CheckResult::fail("no write for " + num(4e3 * watchdog + 50) + " ms and the device still "
                             "commands " + num(st.last_force) + " N (watchdog " +
                             num(1e3 * watchdog) + " ms)");
  if (t_zero > 2 * watchdog + 0.005)
    return CheckResult::fail("zero force " + num(1e3 * t_zero) + " ms after the last write, over twice "
                             "the watchdog (" + num(1e3 * watchdog) + " ms)");
  if (st.silent_trips <= trips0)
    return CheckResult::fail("the force fell to zero but no silent trip was counted");
  // It recovers.
  for (int i = 0; i < 5; ++i, clock.tick()) {
    d->read(clock.now(), s);
    d->write(clock.now(), force);
  }
  d->stats(st);
  d->deactivate();
  if (st.last_force == 0)
    return CheckResult::fail("after the watchdog a new command was not taken");
  return CheckResult::pass("zero force " + num(1e3 * t_zero) + " ms after the last write (watchdog " +
                           num(1e3 * watchdog) + " ms); recovers on the next command")
      .metric("zero_after_ms", 1e3 * t_zero);
}

}  // namespace vfix::conform
