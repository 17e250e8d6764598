// Passes every device check: the base of the faulty devices as it is, plus
// a scene check (vfix.device-check/1) that refuses the buttons it does not
// have, so that device-check sees a table that keeps its promises.
#include "faulty_device.hpp"

#include <string>

namespace {
class GoodDevice final : public faulty::Device {
 public:
  static constexpr const char* kName = "good_device";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription = "A conformant master with no hardware.";
  using Device::Device;
  // It has the clutch pedal only.
  static bool check_scene(const vfix::sdk::Params&, uint32_t buttons, std::string& why) {
    if ((buttons & ~VFIX_BUTTON_CLUTCH) == 0) return true;
    why = "good_device has a clutch pedal and no other button";
    return false;
  }
};
}  // namespace

VFIX_DEVICE_PLUGIN(GoodDevice)
