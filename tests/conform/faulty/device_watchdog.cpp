// Fails device-watchdog: it has none, so when the host stops writing the
// last force stays forever.
#include "faulty_device.hpp"

namespace {
class FaultyWatchdog final : public faulty::Device {
 public:
  static constexpr const char* kName = "faulty_device_watchdog";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription = "A master with no watchdog of its own.";
  using Device::Device;
  vfix_rw_status read(double t, vfix_device_state& s) override {
    fill(t, s);
    return VFIX_RW_OK;
  }
};
}  // namespace

VFIX_DEVICE_PLUGIN(FaultyWatchdog)
