// device-lifecycle-status and device-error-recovery: ABI 2's statuses and
// error path (ros2_control's CallbackReturn and on_error).
//
// device-lifecycle-status: an out-of-order call is a refusal, not a fault:
// it returns VFIX_LIFECYCLE_FAILURE and leaves the state as it was (the
// next in-order call succeeds); cleanup takes an inactive device back to
// unconfigured, from where it configures again.
//
// device-error-recovery: the host's error path on a device that is active
// and commanding a force (what follows a fault): on_error must leave the
// force at zero and refuse commands; returning SUCCESS it must configure,
// activate and take a command again, without a new instance (a device that
// returns FAILURE is re-created by the host instead: a WARN).
#include "conform/check.hpp"
#include "conform/device_clock.hpp"
#include "conform/device_rig.hpp"
#include "plugin/instance.hpp"

namespace vfix::conform {

namespace {

const char* status_name(int32_t s) {
  switch (s) {
    case VFIX_LIFECYCLE_SUCCESS: return "SUCCESS";
    case VFIX_LIFECYCLE_FAILURE: return "FAILURE";
    case VFIX_LIFECYCLE_ERROR: return "ERROR";
    default: return "an unknown status";
  }
}

std::optional<CheckResult> abi1_skip(const Context& c) {
  if (c.subject.entry().abi.major >= 2) return std::nullopt;
  return CheckResult::skip(
      "built against ABI 1: no statuses, cleanup or on_error (the host recovers it by "
      "creating it anew); rebuild against ABI 2 for this check");
}

}  // namespace

CheckResult check_device_lifecycle_status(const Context& c) {
  if (auto skip = abi1_skip(c)) return *skip;
  CheckResult why;
  std::unique_ptr<DeviceRig> d = DeviceRig::create(c, &why);
  if (d == nullptr) return why;
  const vfix_device_api& api = d->api();
  plugin::ErrorBuffer buf;
  auto refused = [&](const char* call, int32_t got) -> std::optional<CheckResult> {
    if (got == VFIX_LIFECYCLE_FAILURE) return std::nullopt;
    return CheckResult::fail(std::string(call) + " out of order returned " + status_name(got) +
                             ", not FAILURE (a refusal leaves the state unchanged; ERROR says "
                             "the device is faulted)");
  };
  void* self = d->self();
  auto activate = [&] { return api.activate(self, buf.data(), buf.size()); };
  auto cleanup = [&] { return api.cleanup(self, buf.data(), buf.size()); };
  auto configure = [&] { return api.configure(self, buf.data(), buf.size()); };
  // Unconfigured.
  if (auto f = refused("activate (unconfigured)", activate())) return *f;
  if (auto f = refused("cleanup (unconfigured)", cleanup())) return *f;
  if (auto f = refused("deactivate (unconfigured)", api.deactivate(self))) return *f;
  std::string error;
  if (!d->configure(&error))
    return CheckResult::fail("configure failed after refused calls: " + error +
                             " (a networked device needs its peer: --set)");
  // Inactive.
  if (auto f = refused("configure (inactive)", configure())) return *f;
  if (auto f = refused("deactivate (inactive)", api.deactivate(self))) return *f;
  int32_t r = cleanup();
  if (r != VFIX_LIFECYCLE_SUCCESS)
    return CheckResult::fail(std::string("cleanup of an inactive device returned ") +
                             status_name(r) + ": " + buf.reason());
  if (!d->configure(&error)) return CheckResult::fail("configure after cleanup failed: " + error);
  if (!d->activate(&error)) return CheckResult::fail("activate failed: " + error);
  // Active.
  if (auto f = refused("activate (active)", activate())) return *f;
  if (auto f = refused("cleanup (active)", cleanup())) return *f;
  r = api.deactivate(self);
  if (r != VFIX_LIFECYCLE_SUCCESS)
    return CheckResult::fail(std::string("deactivate returned ") + status_name(r));
  return CheckResult::pass(
      "out-of-order calls return FAILURE with the state unchanged; cleanup returns an inactive "
      "device to unconfigured, and it configures again");
}

CheckResult check_device_error_recovery(const Context& c) {
  if (auto skip = abi1_skip(c)) return *skip;
  CheckResult why;
  std::unique_ptr<DeviceRig> d = DeviceRig::active(c, /*needs_stats=*/true, &why);
  if (d == nullptr) return why;
  DeviceClock clock;
  vfix_device_state s{};
  d->read(clock.now(), s);
  const double f = 0.5 * d->info().max_force;
  // Commanding a force when the fault comes: the last command of a force mode.
  const std::vector<vfix_device_command> cmds = d->commands(f, s.p_WT);
  for (int i = 0; i < 20; ++i) {
    clock.tick();
    d->read(clock.now(), s);
    d->write(clock.now(), cmds.back());
  }
  vfix_device_link_stats st{};
  d->stats(st);
  const double before = st.last_force;

  plugin::ErrorBuffer buf;
  const int32_t r = d->api().on_error(d->self(), buf.data(), buf.size());
  d->stats(st);
  if (st.last_force != 0.0)
    return CheckResult::fail("after on_error the device still commands " +
                             std::to_string(st.last_force) + " N (it must zero the force)");
  if (d->write(clock.now(), cmds.back()) == VFIX_RW_OK)
    return CheckResult::fail("write succeeded after on_error (commands must wait for activate)");
  if (r != VFIX_LIFECYCLE_SUCCESS)
    return CheckResult::warn(std::string("on_error returned ") + status_name(r) + " (" +
                             buf.reason() +
                             "): the host must destroy the device and create it anew after "
                             "every fault");
  std::string error;
  if (!d->configure(&error))
    return CheckResult::fail("configure after on_error failed: " + error +
                             " (SUCCESS means unconfigured, ready to configure)");
  if (!d->activate(&error)) return CheckResult::fail("activate after on_error failed: " + error);
  bool read_ok = false;
  for (int i = 0; i < 50 && !read_ok; ++i, clock.tick())
    read_ok = d->read(clock.now(), s) == VFIX_RW_OK;
  if (!read_ok) return CheckResult::fail("read fails after the recovery");
  if (d->write(clock.now(), cmds.back()) != VFIX_RW_OK)
    return CheckResult::fail("a command was refused after the recovery");
  d->deactivate();
  char text[200];
  std::snprintf(text, sizeof text,
                "on_error zeroed the force (%.3g N before) and refused commands; configure, "
                "activate and a command worked again on the same instance",
                before);
  return CheckResult::pass(text);
}

}  // namespace vfix::conform
