// Passes every device check: the base of the faulty devices as it is.
#include "faulty_device.hpp"

namespace {
class GoodDevice final : public faulty::Device {
 public:
  static constexpr const char* kName = "good_device";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription = "A conformant master with no hardware.";
  using Device::Device;
};
}  // namespace

VFIX_DEVICE_PLUGIN(GoodDevice)
