// The base of the deliberately faulty devices: a master that is
// conformant in every respect the device checks look at. It applies
// servo_cf to nothing (it has no hardware) but keeps what it would command,
// reports it as link_stats.last_force, zeroes it on NONE, on a refused
// command, on deactivate and when no write came within its watchdog (a
// real networked device needs a thread for that, since a stalled host may
// not read either; the checks keep reading, so read() is enough here).
// Each faulty_device_*.cpp changes it in exactly one way, so that
// `vfix conform` fails exactly one check on it.
#pragma once

#include <vfix/sdk.hpp>

#include <atomic>
#include <cmath>

namespace faulty {

namespace dsdk = vfix::sdk;

inline constexpr auto kDeviceParams = dsdk::schema(
    dsdk::real("max_force", "N", 4, 0.1, 20, "Force limit."),
    dsdk::real("watchdog", "s", 0.03, 0.005, 1, "No write for this long: zero force."));

class Device : public dsdk::Device {
 public:
  static constexpr auto kParams = kDeviceParams;
  using dsdk::Device::Device;

  void deactivate() override { zero(); }

  vfix_rw_status read(double t, vfix_device_state& s) override {
    if (!std::isfinite(t)) return VFIX_RW_ERROR;
    if (have_write_ && t - t_write_ > params().number(1) && force_.load() != 0) {
      zero();
      silent_trips_.fetch_add(1);
    }
    fill(t, s);
    return VFIX_RW_OK;
  }

  vfix_rw_status write(double t, const vfix_device_command& cmd) override {
    t_write_ = t;
    have_write_ = true;
    if (cmd.mode == VFIX_CMD_NONE) {
      zero();
      return VFIX_RW_OK;
    }
    if (cmd.mode != VFIX_CMD_SERVO_CF) {
      zero();
      return VFIX_RW_ERROR;
    }
    const vfix::Vec3 f = vfix::as_vec3(cmd.f_T_W);
    if (!f.allFinite()) {
      zero();
      return VFIX_RW_ERROR;
    }
    force_.store(std::fmin(f.norm(), params().number(0)));
    return VFIX_RW_OK;
  }

  vfix_device_info info() const override {
    return vfix_device_info{sizeof(vfix_device_info), VFIX_ROLE_MASTER, VFIX_CMD_SERVO_CF, 0,
                            params().number(0), params().number(1)};
  }

  bool link_stats(vfix_device_link_stats& out) const override {
    out.silent_trips = silent_trips_.load();
    out.last_force = force_.load();
    return true;
  }

 protected:
  void fill(double t, vfix_device_state& s) const noexcept {
    s.valid = VFIX_MEASURED_CP | VFIX_MEASURED_CV;
    s.t_sample = t;
    vfix::store_identity(s.R_WT);
    s.operating_state = lifecycle() == dsdk::Lifecycle::kActive ? VFIX_OPSTATE_ENABLED
                                                                 : VFIX_OPSTATE_DISABLED;
    s.is_homed = 1;
  }
  void zero() noexcept { force_.store(0.0); }

  std::atomic<double> force_{0.0};
  std::atomic<uint64_t> silent_trips_{0};
  double t_write_ = 0;
  bool have_write_ = false;
};

}  // namespace faulty
