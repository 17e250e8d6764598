// <vfix/sdk/device.hpp>: sdk::Device, a master or slave device with the
// ros2_control lifecycle and its error path.
// Part of the vfix C++ plugin SDK: a plugin includes <vfix/sdk.hpp>, which
// includes every part.
#pragma once

#include <vfix/abi.h>
#include <vfix/sdk/plugin_base.hpp>

#include <atomic>
#include <cstdint>

namespace vfix::sdk {

// The device lifecycle as the glue tracks it (see vfix_device_api in
// <vfix/abi.h>): a call out of order is refused (VFIX_LIFECYCLE_FAILURE)
// before it reaches the device.
enum class Lifecycle : uint32_t { kUnconfigured, kInactive, kActive, kFault, kFinalized };

class Device : public PluginBase {
 public:
  using PluginBase::PluginBase;
  // [main-thread & unconfigured] -> inactive: open links, check the peer.
  // Throw sdk::Error to refuse (the device stays unconfigured), sdk::Fault
  // when the device is faulted.
  virtual void configure() {}
  // [main-thread & inactive] -> unconfigured: undo configure (close links).
  virtual void cleanup() {}
  // [main-thread & inactive] -> active. Throw sdk::Error to refuse,
  // sdk::Fault when faulted.
  virtual void activate() {}
  // [main-thread & active] -> inactive. Must leave the device at zero force.
  virtual void deactivate() {}
  // [main-thread & fault] The device faulted in state `faulted_in` (read or
  // write returned VFIX_RW_FAULT or a state with operating_state FAULT, a
  // lifecycle call threw sdk::Fault, or the host found the device lost).
  // Zero the force if the hardware still listens, release what configure
  // took, forget the fault: returning goes to unconfigured (the host then
  // configures and activates again), a throw to finalized (the host
  // destroys the instance and creates a new one). The default calls
  // deactivate() for a fault while active and cleanup() for one while
  // active or inactive: right for a device whose deactivate and cleanup
  // cope with a peer that no longer answers.
  virtual void on_error(Lifecycle faulted_in) {
    if (faulted_in == Lifecycle::kActive) deactivate();
    if (faulted_in == Lifecycle::kActive || faulted_in == Lifecycle::kInactive) cleanup();
  }
  // [haptic-thread & inactive|active] VFIX_RW_FAULT (or operating_state
  // FAULT in `state`) faults the device.
  virtual vfix_rw_status read(double t, vfix_device_state& state) = 0;
  // [haptic-thread & active] VFIX_RW_FAULT faults the device.
  virtual vfix_rw_status write(double t, const vfix_device_command& cmd) = 0;
  // [thread-safe]
  virtual vfix_device_info info() const = 0;
  // [thread-safe] A networked device's link counters: fill `out`
  // (struct_size is set by the glue) and return true; false: no link.
  virtual bool link_stats(vfix_device_link_stats& /*out*/) const { return false; }

  // [thread-safe]
  Lifecycle lifecycle() const noexcept { return state_.load(std::memory_order_acquire); }

 private:
  template <class T>
  friend struct DeviceGlue;
  std::atomic<Lifecycle> state_{Lifecycle::kUnconfigured};
  // The state the device was in when it faulted (for on_error).
  std::atomic<Lifecycle> faulted_in_{Lifecycle::kUnconfigured};
};

}  // namespace vfix::sdk
