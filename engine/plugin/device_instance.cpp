#include "plugin/device_instance.hpp"

#include "plugin/text.hpp"

#include <cstddef>

namespace vfix::plugin {

std::string_view device_state_name(DeviceState s) {
  switch (s) {
    case DeviceState::kUnconfigured: return "unconfigured";
    case DeviceState::kInactive: return "inactive";
    case DeviceState::kActive: return "active";
  }
  return "unknown";
}

DeviceInstance::DeviceInstance(Instance base, const vfix_device_api* api)
    : base_(std::move(base)), api_(api), shared_(std::make_unique<Shared>()) {}

std::optional<DeviceInstance> DeviceInstance::create(const PluginEntry& entry,
                                                     const ParamSet& params, const Host& host,
                                                     std::string* error) {
  std::optional<Instance> base = Instance::create(entry, VFIX_KIND_DEVICE, params, host, error);
  if (!base) return std::nullopt;
  return DeviceInstance(std::move(*base), static_cast<const vfix_device_api*>(entry.api));
}

DeviceInstance& DeviceInstance::operator=(DeviceInstance&& other) noexcept {
  if (this != &other) {
    shut_down();
    base_ = std::move(other.base_);
    api_ = other.api_;
    shared_ = std::move(other.shared_);
  }
  return *this;
}

DeviceInstance::~DeviceInstance() { shut_down(); }

void DeviceInstance::shut_down() noexcept {
  if (shared_ == nullptr || base_.get() == nullptr) return;  // moved from
  if (state() == DeviceState::kActive) {
    shared_->state.store(DeviceState::kInactive, std::memory_order_release);
    api_->deactivate(base_.get());
  }
}

bool DeviceInstance::expect(DeviceState wanted, const char* step, std::string* error) const {
  const DeviceState now = state();
  if (now == wanted) return true;
  return set_error(error, cat("device '", name(), "': ", step, " needs the ",
                              device_state_name(wanted), " state, but it is ",
                              device_state_name(now)));
}

bool DeviceInstance::configure(std::string* error) {
  if (!expect(DeviceState::kUnconfigured, "configure", error)) return false;
  ErrorBuffer why;
  if (api_->configure(base_.get(), why.data(), why.size()) != 0)
    return set_error(error, cat("device '", name(), "': configure failed: ", why.reason()));
  shared_->state.store(DeviceState::kInactive, std::memory_order_release);
  return true;
}

bool DeviceInstance::activate(std::string* error) {
  if (!expect(DeviceState::kInactive, "activate", error)) return false;
  ErrorBuffer why;
  if (api_->activate(base_.get(), why.data(), why.size()) != 0)
    return set_error(error, cat("device '", name(), "': activate failed: ", why.reason()));
  shared_->deactivate_requested.store(false, std::memory_order_release);
  shared_->state.store(DeviceState::kActive, std::memory_order_release);
  return true;
}

bool DeviceInstance::deactivate(std::string* error) {
  if (!expect(DeviceState::kActive, "deactivate", error)) return false;
  // Inactive first: from here write() refuses, so the haptic thread cannot
  // command a force after the plugin has zeroed it.
  shared_->state.store(DeviceState::kInactive, std::memory_order_release);
  if (api_->deactivate(base_.get()) != 0)
    return set_error(error, cat("device '", name(), "': deactivate reported a failure"));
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
  // A plugin's table from before ABI 1.4 ends at set_param.
  if (api_->struct_size < offsetof(vfix_device_api, get_link_stats) + sizeof(api_->get_link_stats) ||
      api_->get_link_stats == nullptr)
    return false;
  return api_->get_link_stats(base_.get(), &out) == 0;
}

}  // namespace vfix::plugin
