// Fails device-lifecycle-status: cleanup refuses (it keeps its link open),
// so an inactive device can never return to unconfigured.
#include "faulty_device.hpp"

namespace {
class FaultyLifecycleStatus final : public faulty::Device {
 public:
  static constexpr const char* kName = "faulty_device_lifecycle_status";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription = "A master whose cleanup always refuses.";
  using Device::Device;
  void cleanup() override { throw faulty::dsdk::Error("cleanup: the link stays open"); }
  // Its error path does not need cleanup (so only the status check fails).
  void on_error(faulty::dsdk::Lifecycle faulted_in) override {
    if (faulted_in == faulty::dsdk::Lifecycle::kActive) deactivate();
  }
};
}  // namespace

VFIX_DEVICE_PLUGIN(FaultyLifecycleStatus)
