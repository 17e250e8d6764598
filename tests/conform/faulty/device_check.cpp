// Fails device-check: its scene check refuses a button with a reason copied
// whole, whatever error_size says (an overrun of the host's buffer).
#include "faulty_device.hpp"

#include <cstring>

namespace {

class FaultyCheck final : public faulty::Device {
 public:
  static constexpr const char* kName = "faulty_device_check";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription = "A master whose scene check overruns its buffer.";
  using Device::Device;
};

int32_t check_scene(const vfix_param_value*, uint32_t, uint32_t buttons, char* error,
                    std::size_t) {
  if (buttons == 0) return 0;
  std::strcpy(error, "faulty_device_check sees no button at all");  // ignores error_size
  return 1;
}

const void* get_interface(const char* id) {
  static const vfix_device_check_api check{sizeof(vfix_device_check_api), 0, &check_scene};
  if (std::strcmp(id, VFIX_DEVICE_CHECK_INTERFACE) == 0) return &check;
  return vfix::sdk::DeviceGlue<FaultyCheck>::get_interface(id);
}

}  // namespace

VFIX_PLUGIN_INTERFACE(FaultyCheck, get_interface)
VFIX_DEVICE_PLUGIN(FaultyCheck)
