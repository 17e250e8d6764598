// Built against the frozen ABI 1.4 headers: an ABI 1 master device (no
// cleanup, no on_error, lifecycle calls returning 0 or 1). It holds the
// tool at z = -1 mm and, from loop time fault_at for 50 ms, reports
// operating_state FAULT: vfix 2 recovers it by creating it anew.
#include <vfix/sdk.hpp>

#include <atomic>
#include <cmath>

namespace {

class Abi1Device final : public vfix::sdk::Device {
 public:
  static constexpr const char* kName = "abi1_device";
  static constexpr const char* kVersion = "1.4.0";
  static constexpr const char* kDescription = "A master built against ABI 1.4.";
  static constexpr auto kParams = vfix::sdk::schema(
      vfix::sdk::real("fault_at", "s", 1e6, 0, 1e6, "Loop time of its FAULT.", 0),
      vfix::sdk::boolean("fail_configure", false, "Refuse configure.", 0));
  static constexpr uint32_t kFaultAt = vfix::sdk::index_of(kParams, "fault_at");
  static constexpr uint32_t kFailConfigure = vfix::sdk::index_of(kParams, "fail_configure");
  using Device::Device;

  void configure() override {
    if (params().flag(kFailConfigure)) throw vfix::sdk::Error("abi1_device: fail_configure");
  }
  vfix_rw_status read(double t, vfix_device_state& s) override {
    if (!std::isfinite(t)) return VFIX_RW_ERROR;
    const double at = params().number(kFaultAt);
    s.valid = VFIX_MEASURED_CP;
    s.t_sample = t;
    s.p_WT[0] = s.p_WT[1] = 0.0;
    s.p_WT[2] = -0.001;
    vfix::store_identity(s.R_WT);
    s.operating_state =
        t >= at && t < at + 0.05 ? VFIX_OPSTATE_FAULT : VFIX_OPSTATE_ENABLED;
    return VFIX_RW_OK;
  }
  vfix_rw_status write(double, const vfix_device_command& c) override {
    last_force_.store(c.mode == VFIX_CMD_NONE ? 0.0 : vfix::as_vec3(c.f_T_W).norm(),
                      std::memory_order_relaxed);
    return VFIX_RW_OK;
  }
  vfix_device_info info() const override {
    return vfix_device_info{sizeof(vfix_device_info), VFIX_ROLE_MASTER, VFIX_CMD_SERVO_CF, 0,
                            10.0, 0.03};
  }
  bool link_stats(vfix_device_link_stats& out) const override {
    out.last_force = last_force_.load(std::memory_order_relaxed);
    return true;
  }

 private:
  std::atomic<double> last_force_{0.0};
};

}  // namespace

VFIX_DEVICE_PLUGIN(Abi1Device)
