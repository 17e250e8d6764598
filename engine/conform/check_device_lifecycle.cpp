// device-lifecycle: the ros2_control order (unconfigured -configure->
// inactive -activate-> active -deactivate-> inactive, destroy from any
// state). A host that calls out of order must be refused, not obeyed: an
// arm that took a command before it was enabled, or after it was stopped,
// moves when nobody expects it. Inactive reads (states are readable) and
// refuses commands; active takes a command of every mode it declares.
#include "conform/check.hpp"
#include "conform/device_clock.hpp"
#include "conform/device_rig.hpp"

namespace vfix::conform {

CheckResult check_device_lifecycle(const Context& c) {
  CheckResult why;
  std::unique_ptr<DeviceRig> d = DeviceRig::create(c, &why);
  if (d == nullptr) return why;
  DeviceClock clock;
  vfix_device_state s{};
  vfix_device_command none{};
  none.struct_size = sizeof none;
  std::string error;

  // Unconfigured: nothing but configure.
  if (d->read(clock.now(), s) == VFIX_RW_OK) return CheckResult::fail("read succeeded before configure");
  if (d->write(clock.now(), none) == VFIX_RW_OK) return CheckResult::fail("write succeeded before configure");
  if (d->activate(&error)) return CheckResult::fail("activate succeeded before configure");
  if (d->deactivate() == 0) return CheckResult::fail("deactivate succeeded before configure");
  if (!d->configure(&error))
    return CheckResult::fail("configure failed: " + error +
                             " (a networked device needs its peer up: start its emulator or the "
                             "hardware and give its address with --set)");
  if (d->configure(&error)) return CheckResult::fail("configure succeeded twice");

  // Inactive: reads, no commands.
  bool read_ok = false;
  for (int i = 0; i < 50 && !read_ok; ++i, clock.tick()) read_ok = d->read(clock.now(), s) == VFIX_RW_OK;
  if (!read_ok) return CheckResult::fail("read fails in the inactive state (states must be readable)");
  if (d->write(clock.now(), none) == VFIX_RW_OK)
    return CheckResult::fail("write succeeded in the inactive state (no commands before activate)");
  if (d->deactivate() == 0) return CheckResult::fail("deactivate succeeded in the inactive state");

  // Active: a command of each declared mode, a tenth of the force limit.
  if (!d->activate(&error)) return CheckResult::fail("activate failed: " + error);
  if (d->activate(&error)) return CheckResult::fail("activate succeeded twice");
  d->read(clock.now(), s);
  const double f = 0.1 * d->info().max_force;
  for (const vfix_device_command& cmd : d->commands(f, s.p_WT)) {
    clock.tick();
    d->read(clock.now(), s);
    if (d->write(clock.now(), cmd) != VFIX_RW_OK)
      return CheckResult::fail(std::string("write of a ") + command_mode_name(cmd.mode) +
                               " command it declares was refused in the active state");
  }
  if (d->deactivate() != 0) return CheckResult::fail("deactivate failed");
  if (d->write(clock.now(), none) == VFIX_RW_OK)
    return CheckResult::fail("write succeeded after deactivate");
  if (d->read(clock.now(), s) != VFIX_RW_OK)
    return CheckResult::fail("read fails after deactivate (inactive states must be readable)");

  // Again, and destroyed while active (its destructor must stop it).
  if (!d->activate(&error)) return CheckResult::fail("activate after deactivate failed: " + error);
  d->destroy();
  return CheckResult::pass(
      "out-of-order calls refused; inactive reads and refuses commands; every declared mode "
      "taken when active; reactivated; destroyed while active");
}

}  // namespace vfix::conform
