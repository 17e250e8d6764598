// A master that faults on a schedule, for the error-state tests: it holds
// the tool at a fixed point (inside the test wall, so the scene commands a
// force), and at loop time fault_at it goes wrong one of five ways:
//   mode 0  read returns VFIX_RW_FAULT (the device says so)
//   mode 1  its state says operating_state FAULT (a dVRK arm in FAULT)
//   mode 2  write returns VFIX_RW_ERROR on every tick (a refusing link)
//   mode 3  its samples stop: t_sample no longer advances (it stopped answering)
//   mode 4  as 0, and on_error fails, so the host must create it anew
// A fault lasts until on_error; it comes once per window
// [fault_at + k * fault_every, + 5 ms), k = 0, 1, ... (fault_every 0: once).
// Its link stats report the force it was last commanded (last_force) and
// how many commands it took (sent), so a test sees what reached it.
#include <vfix/sdk.hpp>

#include <atomic>
#include <cmath>

namespace {

using vfix::sdk::integer;
using vfix::sdk::real;

class FaultDevice final : public vfix::sdk::Device {
 public:
  static constexpr const char* kName = "fault_device";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription = "A master that faults on a schedule, for tests.";
  static constexpr auto kParams = vfix::sdk::schema(
      integer("mode", 0, 0, 4, "How it faults: 0 says FAULT, 1 operating_state FAULT, 2 write "
                               "errors, 3 stops answering, 4 as 0 and on_error fails."),
      real("fault_at", "s", 0.3, 0, 1e6, "Loop time of the first fault.", 0),
      real("fault_every", "s", 0, 0, 1e6, "Period of later faults; 0: one fault.", 0),
      real("z", "m", -0.001, -1, 1, "Height at which it holds the tool.", 0));
  static constexpr uint32_t kMode = vfix::sdk::index_of(kParams, "mode");
  static constexpr uint32_t kFaultAt = vfix::sdk::index_of(kParams, "fault_at");
  static constexpr uint32_t kFaultEvery = vfix::sdk::index_of(kParams, "fault_every");
  static constexpr uint32_t kZ = vfix::sdk::index_of(kParams, "z");
  static constexpr double kWindow = 0.005;  // s: shorter than the recovery takes

  using Device::Device;

  void on_error(vfix::sdk::Lifecycle faulted_in) override {
    last_force_.store(0.0, std::memory_order_relaxed);
    broken_ = false;
    ++recoveries_;
    if (params().number(kMode) == 4) throw vfix::sdk::Error("fault_device: mode 4 never recovers");
    Device::on_error(faulted_in);
  }

  vfix_rw_status read(double t, vfix_device_state& s) override {
    if (!std::isfinite(t)) return VFIX_RW_ERROR;
    if (!broken_ && due(t)) {
      broken_ = true;
      frozen_t_ = t;
    }
    const int mode = static_cast<int>(params().number(kMode));
    s.valid = VFIX_MEASURED_CP | VFIX_MEASURED_CV;
    s.t_sample = broken_ && mode == 3 ? frozen_t_ : t;
    s.p_WT[0] = s.p_WT[1] = 0.0;
    s.p_WT[2] = params().number(kZ);
    vfix::store_identity(s.R_WT);
    for (int i = 0; i < 3; ++i) s.v_WT_W[i] = s.w_WT_W[i] = 0.0;
    s.operating_state = broken_ && mode == 1 ? VFIX_OPSTATE_FAULT : VFIX_OPSTATE_ENABLED;
    s.is_homed = 1;
    if (broken_ && (mode == 0 || mode == 4)) return VFIX_RW_FAULT;
    return VFIX_RW_OK;
  }

  vfix_rw_status write(double, const vfix_device_command& c) override {
    sent_.fetch_add(1, std::memory_order_relaxed);
    const double f = c.mode == VFIX_CMD_NONE ? 0.0 : vfix::as_vec3(c.f_T_W).norm();
    last_force_.store(f, std::memory_order_relaxed);
    if (broken_ && params().number(kMode) == 2) return VFIX_RW_ERROR;
    return VFIX_RW_OK;
  }

  vfix_device_info info() const override {
    vfix_device_info i{};
    i.struct_size = sizeof i;
    i.role = VFIX_ROLE_MASTER;
    i.command_modes = VFIX_CMD_SERVO_CF;
    i.max_force = 10.0;
    i.watchdog = 0.03;
    return i;
  }

  bool link_stats(vfix_device_link_stats& out) const override {
    out.sent = sent_.load(std::memory_order_relaxed);
    out.received = recoveries_;  // on_error calls, for the tests
    out.last_force = last_force_.load(std::memory_order_relaxed);
    return true;
  }

 private:
  bool due(double t) {
    const double at = params().number(kFaultAt);
    const double every = params().number(kFaultEvery);
    if (t < at) return false;
    const double k = every > 0 ? std::floor((t - at) / every) : 0.0;
    if (every <= 0 && t - at >= kWindow) return false;
    if (k < next_window_) return false;
    if (t - (at + k * every) >= kWindow) return false;
    next_window_ = k + 1;
    return true;
  }

  bool broken_ = false;  // haptic thread; on_error (main) runs while it is parked
  double frozen_t_ = 0;
  double next_window_ = 0;
  uint64_t recoveries_ = 0;
  std::atomic<uint64_t> sent_{0};
  std::atomic<double> last_force_{0.0};
};

}  // namespace

VFIX_DEVICE_PLUGIN(FaultDevice)
