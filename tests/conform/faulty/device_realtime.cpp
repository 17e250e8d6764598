// Fails device-realtime: every read appends to a growing history.
#include <vector>

#include "faulty_device.hpp"

namespace {
class FaultyRealtime final : public faulty::Device {
 public:
  static constexpr const char* kName = "faulty_device_realtime";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription = "A master that logs every sample to the heap.";
  using Device::Device;
  vfix_rw_status read(double t, vfix_device_state& s) override {
    history_.push_back(t);
    if (history_.size() > 100000) history_.clear();
    return Device::read(t, s);
  }

 private:
  std::vector<double> history_;
};
}  // namespace

VFIX_DEVICE_PLUGIN(FaultyRealtime)
