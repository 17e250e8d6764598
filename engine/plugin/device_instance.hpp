// A device: RAII over one device plugin instance, with the ros2_control
// lifecycle tracked host-side so that a plugin cannot be driven out of order:
//   unconfigured -configure-> inactive -activate-> active -deactivate-> inactive
#pragma once

#include "plugin/instance.hpp"

#include <vfix/abi.h>

#include <atomic>
#include <memory>

namespace vfix::plugin {

enum class DeviceState : uint32_t { kUnconfigured, kInactive, kActive };

std::string_view device_state_name(DeviceState s);  // "unconfigured", ...

class DeviceInstance {
 public:
  // [main-thread] nullopt and a reason when the entry is not a device or the
  // plugin refuses its parameters. `host` must outlive the instance.
  static std::optional<DeviceInstance> create(const PluginEntry& entry, const ParamSet& params,
                                              const Host& host, std::string* error);

  DeviceInstance(DeviceInstance&&) noexcept = default;
  DeviceInstance& operator=(DeviceInstance&& other) noexcept;
  // Deactivates an active device before destroying it, so the hardware is
  // left at zero force whatever path got us here.
  ~DeviceInstance();

  // [main-thread] Lifecycle steps; false with a reason naming the device
  // when called in the wrong state or refused by the plugin.
  bool configure(std::string* error);
  bool activate(std::string* error);
  bool deactivate(std::string* error);  // the state is inactive afterwards even on failure

  // [haptic-thread & inactive|active] VFIX_RW_ERROR when unconfigured.
  vfix_rw_status read(double t, vfix_device_state& state) noexcept {
    if (shared_->state.load(std::memory_order_acquire) == DeviceState::kUnconfigured)
      return VFIX_RW_ERROR;
    state.struct_size = sizeof state;
    return note(api_->read(base_.get(), t, &state));
  }
  // [haptic-thread & active] VFIX_RW_ERROR unless active.
  vfix_rw_status write(double t, const vfix_device_command& cmd) noexcept {
    if (shared_->state.load(std::memory_order_acquire) != DeviceState::kActive) return VFIX_RW_ERROR;
    return note(api_->write(base_.get(), t, &cmd));
  }

  // [thread-safe] The device answered VFIX_RW_DEACTIVATE since the last
  // activate. The haptic thread cannot deactivate (main-thread work), so the
  // main thread polls this and calls deactivate().
  bool deactivate_requested() const noexcept {
    return shared_->deactivate_requested.load(std::memory_order_acquire);
  }

  // [thread-safe]
  DeviceState state() const noexcept { return shared_->state.load(std::memory_order_acquire); }
  vfix_device_info info() const;
  // [thread-safe] The plugin's link counters (ABI 1.4); false for a device
  // without a link or a plugin built before 1.4.
  bool link_stats(vfix_device_link_stats& out) const;

  // [main-thread] As for fixtures; refused unless the parameter is runtime.
  bool set_param(std::string_view assignment, std::string* error) {
    return base_.set_param(api_->set_param, assignment, error);
  }
  bool set_param(std::string_view name, double value, std::string* error) {
    return base_.set_param(api_->set_param, name, value, error);
  }

  std::string_view name() const { return base_.name(); }
  const ParamSet& params() const { return base_.params(); }

 private:
  // Behind a pointer so that a DeviceInstance can move while the atomics,
  // which cannot, stay where the haptic thread reads them.
  struct Shared {
    std::atomic<DeviceState> state{DeviceState::kUnconfigured};
    std::atomic<bool> deactivate_requested{false};
  };

  DeviceInstance(Instance base, const vfix_device_api* api);
  vfix_rw_status note(int32_t status) noexcept {
    if (status == VFIX_RW_OK) return VFIX_RW_OK;
    if (status == VFIX_RW_DEACTIVATE) {
      shared_->deactivate_requested.store(true, std::memory_order_release);
      return VFIX_RW_DEACTIVATE;
    }
    return VFIX_RW_ERROR;  // unknown codes included
  }
  bool expect(DeviceState wanted, const char* step, std::string* error) const;
  void shut_down() noexcept;

  Instance base_;
  const vfix_device_api* api_;
  std::unique_ptr<Shared> shared_;
};

}  // namespace vfix::plugin
