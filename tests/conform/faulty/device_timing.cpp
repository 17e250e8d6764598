// Fails device-timing (under --strict; WARNs at level 1): every 20th write
// spins for 500 us, as a blocking send to a slow peer would.
#include <chrono>

#include "faulty_device.hpp"

namespace {
class FaultyTiming final : public faulty::Device {
 public:
  static constexpr const char* kName = "faulty_device_timing";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription = "A master whose writes sometimes block 500 us.";
  using Device::Device;
  vfix_rw_status write(double t, const vfix_device_command& cmd) override {
    if (++calls_ % 20 == 0) {
      const auto end = std::chrono::steady_clock::now() + std::chrono::microseconds(500);
      while (std::chrono::steady_clock::now() < end) {
      }
    }
    return Device::write(t, cmd);
  }

 private:
  uint64_t calls_ = 0;
};
}  // namespace

VFIX_DEVICE_PLUGIN(FaultyTiming)
