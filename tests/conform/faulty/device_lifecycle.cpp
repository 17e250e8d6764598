// Fails device-lifecycle: it reads only when active, so an inactive device
// (enabled by nobody yet) shows the host nothing.
#include "faulty_device.hpp"

namespace {
class FaultyLifecycle final : public faulty::Device {
 public:
  static constexpr const char* kName = "faulty_device_lifecycle";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription = "A master whose states are unreadable until active.";
  using Device::Device;
  vfix_rw_status read(double t, vfix_device_state& s) override {
    if (lifecycle() != faulty::dsdk::Lifecycle::kActive) return VFIX_RW_ERROR;
    return Device::read(t, s);
  }
};
}  // namespace

VFIX_DEVICE_PLUGIN(FaultyLifecycle)
