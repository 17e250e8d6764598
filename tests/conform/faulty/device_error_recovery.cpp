// Fails device-error-recovery: on_error forgets to zero the force (it
// closes nothing and commands what it last did).
#include "faulty_device.hpp"

namespace {
class FaultyErrorRecovery final : public faulty::Device {
 public:
  static constexpr const char* kName = "faulty_device_error_recovery";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription = "A master whose on_error leaves the force on.";
  using Device::Device;
  void on_error(faulty::dsdk::Lifecycle) override {}
};
}  // namespace

VFIX_DEVICE_PLUGIN(FaultyErrorRecovery)
