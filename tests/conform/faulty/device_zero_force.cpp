// Fails device-zero-force: a NONE command leaves the last force in place
// (what the dVRK itself does with a silent client).
#include "faulty_device.hpp"

namespace {
class FaultyZeroForce final : public faulty::Device {
 public:
  static constexpr const char* kName = "faulty_device_zero_force";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription = "A master that holds its last force on NONE.";
  using Device::Device;
  vfix_rw_status write(double t, const vfix_device_command& cmd) override {
    if (cmd.mode == VFIX_CMD_NONE) {
      t_write_ = t;
      have_write_ = true;
      return VFIX_RW_OK;
    }
    return Device::write(t, cmd);
  }
};
}  // namespace

VFIX_DEVICE_PLUGIN(FaultyZeroForce)
