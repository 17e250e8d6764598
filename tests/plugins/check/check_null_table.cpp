// A device that hands out "vfix.device-check/1" with check_scene NULL: the
// loader refuses it ("vfix.device-check/1: check_scene is null"), since
// the compiler would call it for every scene.
#include <vfix/sdk.hpp>

#include <cstring>

namespace {

class NullCheck final : public vfix::sdk::Device {
 public:
  static constexpr const char* kName = "check_null_table";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription = "A master whose scene check table is unusable.";
  static constexpr auto kParams = vfix::sdk::schema();
  using Device::Device;
  vfix_rw_status read(double, vfix_device_state&) override { return VFIX_RW_OK; }
  vfix_rw_status write(double, const vfix_device_command&) override { return VFIX_RW_OK; }
  vfix_device_info info() const override { return vfix_device_info{}; }
};

const void* interface(const char* id) {
  static const vfix_device_check_api check{sizeof(vfix_device_check_api), 0, nullptr};
  if (std::strcmp(id, VFIX_DEVICE_CHECK_INTERFACE) == 0) return &check;
  return vfix::sdk::DeviceGlue<NullCheck>::get_interface(id);
}

}  // namespace

VFIX_PLUGIN_INTERFACE(NullCheck, interface)
VFIX_PLUGINS(NullCheck)
