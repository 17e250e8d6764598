// The attacks of issue 17 against cartesian_slave, each shown to fail: a
// second sender of forged states (the hijack), with the peer's port fixed
// and with it learnt (slave_send_port 0); a stale emulator streaming to
// vfix's port; sequences far ahead in the slave's own stream (in lock
// step: every genuine state taken at its own tick). Waits are for counts,
// never for time.
#include "slave_rig.hpp"

#include "../log_capture.hpp"
#include "../../support/wait.hpp"
#include "emulate/slave_emulator.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <thread>

namespace vfix::slavetest {
namespace {

using devtest::LogCapture;
using test::wait_until;

constexpr uint32_t kLoopback = 0x7f000001u;

std::string endpoint(uint16_t port) { return "127.0.0.1:" + std::to_string(port); }

uint16_t free_port() {
  devio::UdpLink probe;
  std::string error;
  EXPECT_TRUE(probe.open(devio::Endpoint{kLoopback, 0}, false, error)) << error;
  return probe.local().port;
}

// The plugin against an emulator on its own thread, in a loop of the
// test's (read, then hold the probe where it starts).
struct Session {
  explicit Session(emulate::SlaveEmulatorConfig cfg, const std::function<void(simtest::Values&)>& params = nullptr)
      : emu(cfg) {
    std::string error;
    EXPECT_TRUE(emu.open(error)) << error;
    emu.start();
    values = std::make_unique<simtest::Values>(slave_values(lib, emu.local().port, 2.0));
    if (params) params(*values);
  }
  ~Session() {
    dev.reset();
    emu.stop();
  }
  int32_t start(std::string* why = nullptr) {
    dev = std::make_unique<simtest::Device>(lib, *values, log.host());
    char error[512] = {0};
    int32_t r = dev->api().configure(dev->get(), error, sizeof error);
    if (r == 0) r = dev->api().activate(dev->get(), error, sizeof error);
    if (why != nullptr) *why = error;
    return r;
  }
  double now() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  // Until done(state) or the timeout; every state seen goes to `each`.
  bool loop(double timeout, const std::function<bool(const vfix_device_state&)>& done,
            const std::function<void(const vfix_device_state&)>& each = nullptr) {
    const double until = now() + timeout;
    vfix_device_state s = simtest::blank_state();
    while (now() < until) {
      const double t = now();
      EXPECT_EQ(dev->read(t, s), VFIX_RW_OK);
      if (each && s.valid != 0) each(s);
      dev->write(t, simtest::servo_cp(Vec3(0, 0, 0.01)));
      if (done(s)) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return false;
  }

  simtest::Library lib{cartesian_slave_path()};
  emulate::SlaveEmulator emu;
  std::unique_ptr<simtest::Values> values;
  LogCapture log;
  std::unique_ptr<simtest::Device> dev;
  std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
};

void hijack_is_refused(Session& s) {
  std::string why;
  ASSERT_EQ(s.start(&why), 0) << why;
  ASSERT_TRUE(s.loop(5.0, [](const vfix_device_state& st) { return st.valid != 0; }));
  const uint64_t applied_before = s.emu.counters().commands_applied;
  std::string error;
  // 3 cm off, 3 N on the tool: the engine would feel it at once.
  ASSERT_TRUE(s.emu.start_hijack(Vec3(0, 0, -0.03), Vec3(0, 0, 3), error)) << error;
  const uint16_t forger = s.emu.hijack_local().port;
  bool forged_seen = false;
  ASSERT_TRUE(s.loop(20.0, [&](const vfix_device_state&) {
    return link_stats(*s.dev).rejected[VFIX_REJECT_FOREIGN_SENDER] >= 500 &&
           s.emu.counters().commands_applied >= applied_before + 100;
  }, [&](const vfix_device_state& st) {
    forged_seen = forged_seen || std::fabs(st.f_T_W[2]) > 1.0 ||
                  std::fabs(st.p_WT[2] - s.emu.last_state().position[2]) > 0.01;
  }));
  const vfix_device_link_stats st = link_stats(*s.dev);
  const emulate::SlaveEmulatorCounters c = s.emu.counters();
  EXPECT_FALSE(forged_seen) << "a forged state reached the engine";
  EXPECT_EQ(c.hijack_received, 0u) << "vfix commanded the forger";
  EXPECT_LE(st.rejected[VFIX_REJECT_FOREIGN_SENDER], c.hijack_sent);
  EXPECT_EQ(st.rejected[VFIX_REJECT_SEQUENCE], 0u);
  simtest::record("forged_sent", static_cast<double>(c.hijack_sent));
  simtest::record("foreign_refused", static_cast<double>(st.rejected[VFIX_REJECT_FOREIGN_SENDER]));
  const auto lines = s.log.find("datagrams from " + endpoint(forger));
  ASSERT_EQ(lines.size(), 1u) << "told once\n" << s.log.all();
  EXPECT_NE(lines[0].find("not the slave at " + endpoint(s.emu.local().port)), std::string::npos) << lines[0];
}

TEST(CartesianSlaveAttacks, ASecondSenderOfForgedStatesIsRefused) {
  Session s(emulate::SlaveEmulatorConfig{});
  hijack_is_refused(s);
}

// slave_send_port 0 (any port of host): the first valid state's port is
// pinned, and the forger, on another port, is foreign from then on.
TEST(CartesianSlaveAttacks, ALearntPortIsPinnedAgainstASecondSender) {
  Session s(emulate::SlaveEmulatorConfig{}, [](simtest::Values& v) { v.set("slave_send_port", 0.0); });
  hijack_is_refused(s);
}

// A stale emulator streams its states to vfix's port unasked (as a
// Simulink model's UDP Send block does), beside the intended slave.
struct Stale {
  explicit Stale(uint16_t vfix_port) : emu([&] {
      emulate::SlaveEmulatorConfig c;
      c.has_send_to = true;
      c.send_to = devio::Endpoint{kLoopback, vfix_port};
      c.initial_position = Vec3(0.1, 0.1, 0.1);  // told apart from the intended one's
      return c;
    }()) {
    std::string error;
    EXPECT_TRUE(emu.open(error)) << error;
    emu.start();
  }
  ~Stale() { emu.stop(); }
  emulate::SlaveEmulator emu;
};

TEST(CartesianSlaveAttacks, AStaleSlaveWithALearntPortIsRefusedAtConfigure) {
  const uint16_t vfix_port = free_port();
  Stale stale(vfix_port);
  Session s(emulate::SlaveEmulatorConfig{}, [&](simtest::Values& v) {
    v.set("slave_send_port", 0.0);
    v.set("local_port", static_cast<double>(vfix_port));
  });
  // Whichever speaks first would be pinned: configure refuses to guess.
  std::string why;
  ASSERT_NE(s.start(&why), 0);
  EXPECT_NE(why.find("two senders of state"), std::string::npos) << why;
  EXPECT_NE(why.find(endpoint(stale.emu.local().port)), std::string::npos) << why;
  EXPECT_NE(why.find(endpoint(s.emu.local().port)), std::string::npos) << why;
  EXPECT_NE(why.find("slave_send_port"), std::string::npos) << why;
}

TEST(CartesianSlaveAttacks, TheSlavesPortFixedTheStaleOneIsForeign) {
  const uint16_t vfix_port = free_port();
  Stale stale(vfix_port);
  Session s(emulate::SlaveEmulatorConfig{}, [&](simtest::Values& v) {
    v.set("local_port", static_cast<double>(vfix_port));  // slave_send_port -1: the command port
  });
  std::string why;
  ASSERT_EQ(s.start(&why), 0) << why;
  bool stale_seen = false;
  ASSERT_TRUE(s.loop(20.0, [&](const vfix_device_state&) {
    return link_stats(*s.dev).rejected[VFIX_REJECT_FOREIGN_SENDER] >= 300;
  }, [&](const vfix_device_state& st) { stale_seen = stale_seen || std::fabs(st.p_WT[0] - 0.1) < 0.01; }));
  EXPECT_FALSE(stale_seen) << "the stale slave's state reached the engine";
  EXPECT_GT(s.emu.counters().commands_applied, 0u);
  EXPECT_EQ(stale.emu.counters().commands_applied, 0u) << "vfix commanded the stale slave";
  EXPECT_EQ(s.log.find("datagrams from " + endpoint(stale.emu.local().port)).size(), 1u) << s.log.all();
}

// Lock step, the emulator stepped by the test and each datagram awaited:
// 20 states whose sequence is 2^31 - 1 ahead go out beside the genuine
// ones. Each is refused; every genuine one is taken at its own tick.
TEST(CartesianSlaveAttacks, FarAheadSequencesAreRefusedAndTheSlaveIsNeverLockedOut) {
  emulate::SlaveEmulator emu{emulate::SlaveEmulatorConfig{}};
  std::string error;
  ASSERT_TRUE(emu.open(error)) << error;
  simtest::Library lib(cartesian_slave_path());
  simtest::Values v = slave_values(lib, emu.local().port, 0.0);
  v.set("watchdog", 1.0);  // the no-write watchdog runs on the wall clock
  simtest::Device dev(lib, v);
  dev.start();
  ASSERT_TRUE(wait_until([&] { return emu.receive_and_command(0.0, true); }, 5.0));
  vfix_device_state s = simtest::blank_state();
  bool forged_seen = false;
  for (int k = 0; k < 600; ++k) {
    const double t = 0.001 * k;
    if (k == 200) emu.far_future_next(20);
    emu.advance_and_send(t);
    ASSERT_TRUE(wait_until([&] {
      EXPECT_EQ(dev.read(t, s), VFIX_RW_OK);
      return s.t_sample == t;
    }, 5.0)) << "tick " << k << ": a genuine state was refused";
    forged_seen = forged_seen || std::fabs(s.p_WT[2] - emu.last_state().position[2]) > 0.01;
    ASSERT_EQ(dev.write(t, simtest::servo_cp(Vec3(0, 0, 0.01))), VFIX_RW_OK);
    ASSERT_TRUE(wait_until([&] { return emu.receive_and_command(t, true); }, 5.0)) << "tick " << k;
  }
  // The last forged ones may still be on their way: read them in.
  ASSERT_TRUE(wait_until([&] {
    dev.read(0.6, s);
    return link_stats(dev).rejected[VFIX_REJECT_VALUE] >= 20;
  }, 5.0));
  const vfix_device_link_stats st = link_stats(dev);
  EXPECT_EQ(emu.counters().far_future_sent, 20u);
  EXPECT_EQ(st.rejected[VFIX_REJECT_VALUE], 20u);
  EXPECT_EQ(st.rejected[VFIX_REJECT_SEQUENCE], 0u);
  EXPECT_EQ(st.silent_trips, 0u);
  EXPECT_FALSE(forged_seen);
  simtest::record("far_ahead_refused", static_cast<double>(st.rejected[VFIX_REJECT_VALUE]));
}

}  // namespace
}  // namespace vfix::slavetest
