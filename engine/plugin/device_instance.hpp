// A device: RAII over one device plugin instance, with the ros2_control
// lifecycle tracked host-side so that a plugin cannot be driven out of order,
// and its error path:
//   unconfigured -configure-> inactive -activate-> active -deactivate-> inactive
//   inactive -cleanup-> unconfigured
//   any -fault-> (gate closed) -recover()-> on_error, configure, activate -> active
//
// The fault is a gate the haptic thread closes with one atomic store (a
// read or write said VFIX_RW_FAULT, a state said operating_state FAULT, or
// the scene found the device lost): from then on read() and write() return
// VFIX_RW_FAULT without calling the plugin, so the main thread may run the
// plugin's on_error, configure and activate (or destroy it and create it
// anew) while the loop goes on. recover() opens the gate again once the
// device is active; the scene ramps the force back in.
#pragma once

#include "plugin/instance.hpp"
#include "plugin/rt_tally.hpp"

#include <vfix/abi.h>

#include <atomic>
#include <memory>

namespace vfix::plugin {

enum class DeviceState : uint32_t { kUnconfigured, kInactive, kActive, kFinalized };

std::string_view device_state_name(DeviceState s);  // "unconfigured", ...

// Why a device's gate closed.
enum class DeviceFault : uint32_t {
  kNone = 0,
  kReported,        // read or write returned VFIX_RW_FAULT
  kOperatingState,  // the state read said operating_state FAULT (the dVRK arm's)
  kErrors,          // read or write failed on every tick for longer than allowed
  kLost,            // no fresh sample for longer than allowed (the device stopped answering)
  kLifecycle,       // a lifecycle call returned VFIX_LIFECYCLE_ERROR
};

// "reported a fault", "operating_state FAULT", ...
std::string_view device_fault_name(DeviceFault f);

class DeviceInstance {
 public:
  // [main-thread] nullopt and a reason when the entry is not a device or the
  // plugin refuses its parameters. `host` must outlive the instance.
  static std::optional<DeviceInstance> create(const PluginEntry& entry, const ParamSet& params,
                                              const Host& host, std::string* error);

  DeviceInstance(DeviceInstance&&) noexcept = default;
  DeviceInstance& operator=(DeviceInstance&& other) noexcept;
  // Deactivates an active device (or runs on_error for a faulted one) before
  // destroying it, so the hardware is left at zero force whatever path got
  // us here.
  ~DeviceInstance();

  // [main-thread] Lifecycle steps; false with a reason naming the device
  // when called in the wrong state, refused by the plugin (FAILURE: the
  // state is unchanged) or faulted (ERROR: the gate closes, kLifecycle).
  bool configure(std::string* error);
  bool cleanup(std::string* error);
  bool activate(std::string* error);
  bool deactivate(std::string* error);  // the state is inactive afterwards even on failure

  // [haptic-thread & inactive|active] VFIX_RW_ERROR when unconfigured,
  // VFIX_RW_FAULT while the gate is closed (the plugin is not called).
  vfix_rw_status read(double t, vfix_device_state& state) noexcept {
    if (shared_->fault.load(std::memory_order_acquire) != 0) return VFIX_RW_FAULT;
    const DeviceState s = shared_->state.load(std::memory_order_acquire);
    if (s != DeviceState::kInactive && s != DeviceState::kActive) return VFIX_RW_ERROR;
    state.struct_size = sizeof state;
    const rt::Counts before = RtTally::before();
    const int32_t r = api_->read(base_.get(), t, &state);
    rt_.after(before);
    // The state's word first: the SDK turns operating_state FAULT into
    // VFIX_RW_FAULT too, and the cause is the arm's.
    if (state.operating_state == VFIX_OPSTATE_FAULT) return fault(DeviceFault::kOperatingState);
    if (r == VFIX_RW_FAULT) return fault(DeviceFault::kReported);
    return note(r);
  }
  // [haptic-thread & active] VFIX_RW_ERROR unless active, VFIX_RW_FAULT
  // while the gate is closed.
  vfix_rw_status write(double t, const vfix_device_command& cmd) noexcept {
    if (shared_->fault.load(std::memory_order_acquire) != 0) return VFIX_RW_FAULT;
    if (shared_->state.load(std::memory_order_acquire) != DeviceState::kActive) return VFIX_RW_ERROR;
    const rt::Counts before = RtTally::before();
    const int32_t r = api_->write(base_.get(), t, &cmd);
    rt_.after(before);
    if (r == VFIX_RW_FAULT) return fault(DeviceFault::kReported);
    return note(r);
  }

  // [thread-safe] Close the gate (the first cause is kept; later ones are
  // ignored until recover()). Returns VFIX_RW_FAULT. The haptic thread
  // calls no plugin function of this device after it.
  vfix_rw_status fault(DeviceFault cause) noexcept {
    uint32_t none = 0;
    if (shared_->fault.compare_exchange_strong(none, static_cast<uint32_t>(cause),
                                               std::memory_order_acq_rel))
      shared_->faults.fetch_add(1, std::memory_order_relaxed);
    return VFIX_RW_FAULT;
  }
  // [thread-safe] Why the gate is closed; kNone when it is open.
  DeviceFault fault_cause() const noexcept {
    return static_cast<DeviceFault>(shared_->fault.load(std::memory_order_acquire));
  }
  bool faulted() const noexcept { return shared_->fault.load(std::memory_order_acquire) != 0; }
  // [thread-safe] Faults since create, and recoveries from them.
  uint64_t faults() const noexcept { return shared_->faults.load(std::memory_order_relaxed); }
  uint64_t recoveries() const noexcept {
    return shared_->recoveries.load(std::memory_order_relaxed);
  }

  // [main-thread & faulted] One attempt to bring the device back, in
  // ros2_control's order: on_error (SUCCESS -> unconfigured; otherwise, or
  // for an ABI 1 device, which has none, the instance is destroyed and
  // created anew from its parameters), configure, activate. true once the
  // device is active and the gate open again; false with the reason when a
  // step refused or faulted (the next attempt goes on from where this one
  // stopped).
  bool recover(std::string* error);

  // [thread-safe] The device answered VFIX_RW_DEACTIVATE since the last
  // activate. The haptic thread cannot deactivate (main-thread work), so the
  // main thread polls this and calls deactivate().
  bool deactivate_requested() const noexcept {
    return shared_->deactivate_requested.load(std::memory_order_acquire);
  }

  // [thread-safe]
  DeviceState state() const noexcept { return shared_->state.load(std::memory_order_acquire); }
  vfix_device_info info() const;
  // [thread-safe] The plugin's link counters; false for a device without a
  // link or a plugin built before ABI 1.4.
  bool link_stats(vfix_device_link_stats& out) const;
  // [thread-safe] Built against ABI 1 (adapted): no cleanup, no on_error.
  bool legacy() const noexcept { return legacy_; }

  // [main-thread] As for fixtures; refused unless the parameter is runtime.
  bool set_param(std::string_view assignment, std::string* error) {
    return base_.set_param(api_->set_param, assignment, error);
  }
  bool set_param(std::string_view name, double value, std::string* error) {
    return base_.set_param(api_->set_param, name, value, error);
  }

  std::string_view name() const { return base_.name(); }
  const ParamSet& params() const { return base_.params(); }

  // [main-thread, after the loop] What read's and write's calls made the rt
  // guard count on an armed thread (plugin/rt_tally.hpp); a recovery that
  // creates the plugin anew keeps the sum.
  const rt::Counts& rt_counts() const noexcept { return rt_.counts(); }
  // [any thread, while the loop runs] The same so far (RtTally::counts_now).
  rt::Counts rt_counts_now() const noexcept { return rt_.counts_now(); }

 private:
  // Behind a pointer so that a DeviceInstance can move while the atomics,
  // which cannot, stay where the haptic thread reads them.
  struct Shared {
    std::atomic<DeviceState> state{DeviceState::kUnconfigured};
    std::atomic<bool> deactivate_requested{false};
    std::atomic<uint32_t> fault{0};  // DeviceFault; 0: the gate is open
    std::atomic<uint64_t> faults{0}, recoveries{0};
    // [main-thread] The plugin must go through on_error before anything else.
    bool needs_on_error = false;
    // [main-thread] recover() has begun on the current fault.
    bool recovering = false;
  };

  DeviceInstance(Instance base, const PluginEntry& entry, const Host& host);
  vfix_rw_status note(int32_t status) noexcept {
    if (status == VFIX_RW_OK) return VFIX_RW_OK;
    if (status == VFIX_RW_DEACTIVATE) {
      shared_->deactivate_requested.store(true, std::memory_order_release);
      return VFIX_RW_DEACTIVATE;
    }
    return VFIX_RW_ERROR;  // unknown codes included
  }
  // The plugin's answer to a lifecycle call as ABI 2's status (ABI 1: 0 or
  // not, no ERROR).
  vfix_lifecycle_status status_of(int32_t r) const noexcept;
  // A lifecycle call's status into the host's state: SUCCESS moves to `to`,
  // FAILURE keeps it, ERROR faults; false with the message unless SUCCESS.
  bool step(const char* name, int32_t r, DeviceState to, const std::string& why, std::string* error);
  bool expect(DeviceState wanted, const char* step, std::string* error) const;
  bool has_error_path() const noexcept;
  bool run_on_error(std::string* error);
  bool recreate(std::string* error);
  void shut_down() noexcept;

  Instance base_;
  const vfix_device_api* api_;
  std::unique_ptr<PluginEntry> entry_;  // a copy: recover() may create the instance anew
  const Host* host_;
  bool legacy_ = false;
  std::unique_ptr<Shared> shared_;
  RtTally rt_;  // [haptic] written by read and write
};

}  // namespace vfix::plugin
