// The dvrk_mtm plugin (the built .so, through the C ABI as the engine
// drives it) facing the in-process MTM emulator on loopback, and a small
// haptic loop to run them together. Waits poll with generous timeouts:
// nothing here asserts timing.
#pragma once

#include "devio/cartesian_impedance.hpp"
#include "devio/udp_link.hpp"
#include "emulate/mtm_emulator.hpp"
#include "../log_capture.hpp"
#include "plugin_harness.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <thread>

namespace vfix::mtmtest {

using devtest::LogCapture;

inline std::string dvrk_mtm_path() { return VFIX_DVRK_MTM_SO; }

// A free loopback UDP port (bound and released: the plugin binds it next).
inline uint16_t free_port() {
  devio::UdpLink probe;
  std::string error;
  EXPECT_TRUE(probe.open(devio::Endpoint{0x7f000001u, 0}, false, error)) << error;
  return probe.local().port;
}

inline double steady_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// An element around p0: a spring of k on every axis, no bias.
inline vfix_vf_element spring_at(const Vec3& p0, double k, double b = 0.0) {
  vfix_vf_element e{};
  store_identity(e.R_WC);
  store(p0, e.p_WC);
  for (int i = 0; i < 3; ++i) {
    e.k_pos[i] = e.k_neg[i] = k;
    e.b_pos[i] = e.b_neg[i] = b;
  }
  return e;
}

inline vfix_device_command servo_ci(std::initializer_list<vfix_vf_element> elements, const Vec3& f,
                                    uint32_t flags = VFIX_CI_EXACT) {
  vfix_device_command c = simtest::blank_command();
  c.mode = VFIX_CMD_SERVO_CI;
  c.ci_flags = flags;
  for (const vfix_vf_element& e : elements) c.ci[c.ci_count++] = e;
  store(f, c.f_T_W);
  return c;
}

// The rig's emulator: its options, and whether the operator enabled and
// homed the arm at the dVRK console before the session (the default: a
// stock streamer cannot enable it, so every test about anything else
// starts from there). RigArm(o, false): a freshly powered arm, DISABLED
// and not homed (overrides o.start_homed either way).
struct RigArm {
  RigArm(emulate::MtmEmulatorOptions options = {}, bool homed = true)  // NOLINT: implicit on purpose
      : o(std::move(options)), console_homed(homed) {}
  emulate::MtmEmulatorOptions o;
  bool console_homed;
};

class Rig {
 public:
  // port: vfix's (0: a free one); log: where the plugin's lines go (none).
  explicit Rig(RigArm arm = {}, std::function<void(simtest::Values&)> params = nullptr, uint16_t port = 0,
               const LogCapture* log = nullptr)
      : lib_(dvrk_mtm_path()), values_(lib_.descriptor()) {
    emulate::MtmEmulatorOptions o = std::move(arm.o);
    port_ = port != 0 ? port : free_port();
    o.destination = devio::Endpoint{0x7f000001u, port_};
    o.start_homed = arm.console_homed;
    emu_ = std::make_unique<emulate::MtmEmulator>(o);
    std::string error;
    EXPECT_TRUE(emu_->open(error)) << error;
    emu_->start();
    values_.set("port", static_cast<double>(port_));
    if (params) params(values_);
    dev_ = std::make_unique<simtest::Device>(lib_, values_, log != nullptr ? log->host() : nullptr);
    t0_ = steady_s();
  }
  ~Rig() {
    dev_.reset();
    emu_->stop();
  }

  emulate::MtmEmulator& emu() { return *emu_; }
  simtest::Device& dev() { return *dev_; }
  uint16_t port() const { return port_; }
  double now() const { return steady_s() - t0_; }
  void destroy() { dev_.reset(); }

  int32_t configure(std::string* why = nullptr) {
    char error[512] = {0};
    const int32_t r = dev_->api().configure(dev_->get(), error, sizeof error);
    if (why != nullptr) *why = error;
    return r;
  }
  int32_t activate(std::string* why = nullptr) {
    char error[512] = {0};
    const int32_t r = dev_->api().activate(dev_->get(), error, sizeof error);
    if (why != nullptr) *why = error;
    return r;
  }
  void start() {
    std::string why;
    ASSERT_EQ(configure(&why), 0) << why;
    ASSERT_EQ(activate(&why), 0) << why;
  }

  vfix_device_link_stats stats() const {
    vfix_device_link_stats s{};
    s.struct_size = sizeof s;
    EXPECT_EQ(dev_->api().get_link_stats(dev_->get(), &s), 0);
    return s;
  }

  // The haptic loop at about 1 kHz: read, then write cmd(state) unless
  // cmd is empty; until done(state) or the timeout. Returns done's last value.
  bool loop(double timeout, const std::function<bool(const vfix_device_state&)>& done,
            const std::function<vfix_device_command(const vfix_device_state&)>& cmd = nullptr) {
    const double until = now() + timeout;
    vfix_device_state s = simtest::blank_state();
    while (true) {
      const double t = now();
      EXPECT_EQ(dev_->read(t, s), VFIX_RW_OK);
      last_ = s;
      if (cmd) dev_->write(t, cmd(s));
      if (done(s)) return true;
      if (t > until) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
  // Run the loop for a while (no condition).
  void run(double seconds,
           const std::function<vfix_device_command(const vfix_device_state&)>& cmd = nullptr) {
    const double until = now() + seconds;
    loop(seconds + 1.0, [&](const vfix_device_state&) { return now() > until; }, cmd);
  }
  // Wait (looping) until the emulator's impedance is `ci`.
  bool until_impedance(const devio::CartesianImpedance& ci, double timeout,
                       const std::function<vfix_device_command(const vfix_device_state&)>& cmd = nullptr) {
    return loop(timeout, [&](const vfix_device_state&) { return emu_->impedance() == ci; }, cmd);
  }
  const vfix_device_state& last() const { return last_; }

 private:
  simtest::Library lib_;
  simtest::Values values_;
  uint16_t port_ = 0;
  std::unique_ptr<emulate::MtmEmulator> emu_;
  std::unique_ptr<simtest::Device> dev_;
  double t0_ = 0.0;
  vfix_device_state last_ = simtest::blank_state();
};

}  // namespace vfix::mtmtest
