#include "plugin/device_instance.hpp"

#include "plugin/text.hpp"

#include <cstddef>

namespace vfix::plugin {

std::string_view device_state_name(DeviceState s) {
  switch (s) {
    case DeviceState::kUnconfigured: return "unconfigured";
    case DeviceState::kInactive: return "inactive";
    case DeviceState::kActive: return "active";
    case DeviceState::kFinalized: return "finalized";
  }
  return "unknown";
}

std::string_view device_fault_name(DeviceFault f) {
  switch (f) {
    case DeviceFault::kNone: return "none";
    case DeviceFault::kReported: return "the device reported a fault";
    case DeviceFault::kOperatingState: return "operating_state FAULT";
    case DeviceFault::kErrors: return "read or write failing on every tick";
    case DeviceFault::kLost: return "the device stopped answering";
    case DeviceFault::kLifecycle: return "a lifecycle call reported ERROR";
  }
  return "unknown";
}

DeviceInstance::DeviceInstance(Instance base, const PluginEntry& entry, const Host& host)
    : base_(std::move(base)),
      api_(static_cast<const vfix_device_api*>(entry.api)),
      entry_(std::make_unique<PluginEntry>(entry)),
      host_(&host),
      legacy_(entry.abi.major < 2),
      shared_(std::make_unique<Shared>()) {}

std::optional<DeviceInstance> DeviceInstance::create(const PluginEntry& entry,
                                                     const ParamSet& params, const Host& host,
                                                     std::string* error) {
  std::optional<Instance> base = Instance::create(entry, VFIX_KIND_DEVICE, params, host, error);
  if (!base) return std::nullopt;
  return DeviceInstance(std::move(*base), entry, host);
}

DeviceInstance& DeviceInstance::operator=(DeviceInstance&& other) noexcept {
  if (this != &other) {
    shut_down();
    base_ = std::move(other.base_);
    api_ = other.api_;
    entry_ = std::move(other.entry_);
    host_ = other.host_;
    legacy_ = other.legacy_;
    shared_ = std::move(other.shared_);
    rt_ = other.rt_;
  }
  return *this;
}

DeviceInstance::~DeviceInstance() { shut_down(); }

bool DeviceInstance::has_error_path() const noexcept {
  return !legacy_ && api_->struct_size >= sizeof(vfix_device_api) && api_->on_error != nullptr;
}

void DeviceInstance::shut_down() noexcept {
  if (shared_ == nullptr || base_.get() == nullptr) return;  // moved from
  if (faulted()) {
    // No deactivate for a faulted device: on_error is its way to zero force
    // (destroy, which follows, must zero it too).
    if (has_error_path() && state() != DeviceState::kFinalized) {
      ErrorBuffer why;
      api_->on_error(base_.get(), why.data(), why.size());
    }
    shared_->state.store(DeviceState::kFinalized, std::memory_order_release);
    return;
  }
  if (state() == DeviceState::kActive) {
    shared_->state.store(DeviceState::kInactive, std::memory_order_release);
    api_->deactivate(base_.get());
  }
}

vfix_lifecycle_status DeviceInstance::status_of(int32_t r) const noexcept {
  if (r == VFIX_LIFECYCLE_SUCCESS) return VFIX_LIFECYCLE_SUCCESS;
  if (!legacy_ && r == VFIX_LIFECYCLE_ERROR) return VFIX_LIFECYCLE_ERROR;
  return VFIX_LIFECYCLE_FAILURE;  // ABI 1's non-zero, and unknown codes
}

bool DeviceInstance::expect(DeviceState wanted, const char* step, std::string* error) const {
  const DeviceState now = state();
  if (now == wanted) return true;
  return set_error(error, cat("device '", name(), "': ", step, " needs the ",
                              device_state_name(wanted), " state, but it is ",
                              device_state_name(now)));
}

bool DeviceInstance::step(const char* name_of_step, int32_t r, DeviceState to,
                          const std::string& why, std::string* error) {
  switch (status_of(r)) {
    case VFIX_LIFECYCLE_SUCCESS:
      shared_->state.store(to, std::memory_order_release);
      return true;
    case VFIX_LIFECYCLE_ERROR:
      fault(DeviceFault::kLifecycle);
      shared_->needs_on_error = true;
      return set_error(error, cat("device '", name(), "': ", name_of_step, " faulted: ", why));
    default:
      return set_error(error, cat("device '", name(), "': ", name_of_step, " failed: ", why));
  }
}

bool DeviceInstance::configure(std::string* error) {
  if (!expect(DeviceState::kUnconfigured, "configure", error)) return false;
  ErrorBuffer why;
  const int32_t r = api_->configure(base_.get(), why.data(), why.size());
  return step("configure", r, DeviceState::kInactive, r != 0 ? why.reason() : "", error);
}

bool DeviceInstance::cleanup(std::string* error) {
  if (!expect(DeviceState::kInactive, "cleanup", error)) return false;
  if (legacy_ || api_->struct_size < sizeof(vfix_device_api) || api_->cleanup == nullptr)
    return set_error(error, cat("device '", name(),
                                "': cleanup: the plugin was built against ABI 1, which has none"));
  ErrorBuffer why;
  const int32_t r = api_->cleanup(base_.get(), why.data(), why.size());
  return step("cleanup", r, DeviceState::kUnconfigured, r != 0 ? why.reason() : "", error);
}

bool DeviceInstance::activate(std::string* error) {
  if (!expect(DeviceState::kInactive, "activate", error)) return false;
  ErrorBuffer why;
  const int32_t r = api_->activate(base_.get(), why.data(), why.size());
  if (status_of(r) == VFIX_LIFECYCLE_SUCCESS)
    shared_->deactivate_requested.store(false, std::memory_order_release);
  return step("activate", r, DeviceState::kActive, r != 0 ? why.reason() : "", error);
}

bool DeviceInstance::deactivate(std::string* error) {
  if (faulted()) {
    // The haptic thread no longer calls it; on_error zeroes the force.
    const DeviceState s = state();
    if (has_error_path() && (shared_->needs_on_error || !shared_->recovering) &&
        s != DeviceState::kFinalized)
      return run_on_error(error);
    shared_->state.store(DeviceState::kInactive, std::memory_order_release);
    return true;
  }
  if (!expect(DeviceState::kActive, "deactivate", error)) return false;
  // Inactive first: from here write() refuses, so the haptic thread cannot
  // command a force after the plugin has zeroed it.
  shared_->state.store(DeviceState::kInactive, std::memory_order_release);
  const int32_t r = api_->deactivate(base_.get());
  if (status_of(r) == VFIX_LIFECYCLE_ERROR) {
    fault(DeviceFault::kLifecycle);
    shared_->needs_on_error = true;
    return set_error(error, cat("device '", name(), "': deactivate faulted"));
  }
  if (r != 0) return set_error(error, cat("device '", name(), "': deactivate reported a failure"));
  return true;
}

bool DeviceInstance::run_on_error(std::string* error) {
  ErrorBuffer why;
  const int32_t r = api_->on_error(base_.get(), why.data(), why.size());
  shared_->needs_on_error = false;
  if (r == VFIX_LIFECYCLE_SUCCESS) {
    shared_->state.store(DeviceState::kUnconfigured, std::memory_order_release);
    return true;
  }
  shared_->state.store(DeviceState::kFinalized, std::memory_order_release);
  return set_error(error, cat("device '", name(), "': on_error failed: ", why.reason()));
}

bool DeviceInstance::recreate(std::string* error) {
  // The gate is closed: the haptic thread touches neither base_ nor the
  // plugin until recover() opens it (a release store it acquires).
  std::string why;
  std::optional<Instance> fresh =
      Instance::create(*entry_, VFIX_KIND_DEVICE, base_.params(), *host_, &why);
  if (!fresh) return set_error(error, cat("device '", name(), "': re-creating it: ", why));
  base_ = std::move(*fresh);  // destroys the old instance first
  shared_->state.store(DeviceState::kUnconfigured, std::memory_order_release);
  shared_->needs_on_error = false;
  return true;
}

bool DeviceInstance::recover(std::string* error) {
  if (!faulted()) return set_error(error, cat("device '", name(), "': recover: it is not faulted"));
  // A fault the main thread sees for the first time: on_error comes first,
  // unless the plugin has no error path (ABI 1), which is re-created.
  if (!shared_->recovering) {
    shared_->recovering = true;
    shared_->needs_on_error = true;
  }
  if (shared_->needs_on_error) {
    if (has_error_path()) {
      std::string why;
      if (!run_on_error(&why) && state() != DeviceState::kFinalized) return set_error(error, why);
    } else {
      shared_->needs_on_error = false;
      shared_->state.store(DeviceState::kFinalized, std::memory_order_release);
    }
  }
  if (state() == DeviceState::kFinalized && !recreate(error)) return false;
  if (state() == DeviceState::kUnconfigured && !configure(error)) return false;
  if (state() == DeviceState::kInactive && !activate(error)) return false;
  if (state() != DeviceState::kActive)
    return set_error(error, cat("device '", name(), "': recover ended ",
                                device_state_name(state())));
  shared_->deactivate_requested.store(false, std::memory_order_release);
  shared_->recovering = false;
  shared_->recoveries.fetch_add(1, std::memory_order_relaxed);
  shared_->fault.store(0, std::memory_order_release);  // the haptic thread may call it again
  return true;
}

vfix_device_info DeviceInstance::info() const {
  vfix_device_info out{};
  out.struct_size = sizeof out;
  api_->get_info(base_.get(), &out);
  return out;
}

bool DeviceInstance::link_stats(vfix_device_link_stats& out) const {
  out = vfix_device_link_stats{};
  out.struct_size = sizeof out;
  // A plugin built before ABI 2.1 fills its smaller struct only (its glue
  // copies as far as its own size goes): what it leaves stays "not counted".
  out.kernel_dropped = VFIX_LINK_NOT_COUNTED;
  // A plugin's table from before ABI 1.4 ends at set_param.
  if (api_->struct_size < offsetof(vfix_device_api, get_link_stats) + sizeof(api_->get_link_stats) ||
      api_->get_link_stats == nullptr)
    return false;
  return api_->get_link_stats(base_.get(), &out) == 0;
}

}  // namespace vfix::plugin
