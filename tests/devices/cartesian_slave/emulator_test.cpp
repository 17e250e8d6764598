// The cartesian_slave plugin against the slave emulator on loopback, each on
// its own clock as in a lab: the emulator's thread steps the simulator's
// stage at 1 kHz, the test runs the plugin's read/write at about 1 kHz of
// wall-clock engine time. Faults are injected in the emulator: packet loss,
// corrupted packets, silence. Assertions are on behaviour (where the stage
// gets, which force it applies, what was counted), never on timing.
#include "environment.hpp"
#include "slave_rig.hpp"

#include "emulate/slave_emulator.hpp"
#include "sim/surface_contact.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <memory>
#include <thread>

namespace vfix::slavetest {
namespace {

using Clock = std::chrono::steady_clock;

// The plugin on engine time = wall clock since the loop was made.
class Loop {
 public:
  explicit Loop(simtest::Device& d) : d_(d), t0_(Clock::now()) {}
  double t() const { return std::chrono::duration<double>(Clock::now() - t0_).count(); }
  // read, write cmd(state), ~1 ms; until done(state) or `seconds` pass.
  // Returns whether done() said so.
  bool run(double seconds, const std::function<vfix_device_command(const vfix_device_state&)>& cmd,
           const std::function<bool(const vfix_device_state&)>& done = {}) {
    const double end = t() + seconds;
    while (t() < end) {
      const double now = t();
      EXPECT_EQ(d_.read(now, s_), VFIX_RW_OK);
      if (s_.valid != 0) {
        max_force_ = std::max(max_force_, as_vec3(s_.f_T_W).norm());
      }
      if (done && done(s_)) return true;
      if (cmd) d_.write(now, cmd(s_));
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return false;
  }
  const vfix_device_state& state() const { return s_; }
  double max_force() const { return max_force_; }

 private:
  simtest::Device& d_;
  Clock::time_point t0_;
  vfix_device_state s_ = simtest::blank_state();
  double max_force_ = 0.0;
};

// Poll an emulator observation for a few seconds.
bool eventually(const std::function<bool()>& pred) {
  for (int i = 0; i < 4000; ++i) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  return false;
}

class WithEmulator : public ::testing::Test {
 protected:
  // A slab whose top face is at z = 0 (the probe starts 10 mm above it,
  // its 3 mm ball 7 mm clear).
  void start(double loss = 0.0, double corrupt = 0.0) {
    world_.add_slab("slab", 0.0);
    emulate::SlaveEmulatorConfig cfg;
    cfg.loss = loss;
    cfg.corrupt = corrupt;
    emu_ = std::make_unique<emulate::SlaveEmulator>(
        cfg, sim::SurfaceContact(sdk::SurfaceModel(world_.host(), "slab")));
    std::string error;
    ASSERT_TRUE(emu_->open(error)) << error;
    emu_->start();
    dev_ = std::make_unique<simtest::Device>(lib_, slave_values(lib_, emu_->local().port, 3.0));
    dev_->start();
  }
  void TearDown() override {
    dev_.reset();
    if (emu_) emu_->stop();
  }

  static vfix_device_command press(const vfix_device_state&) {
    // Hold x, y where the probe started; push down with 0.7 N.
    return simtest::admittance(Vec3(0, 0, 0.01), Vec3(0, 0, -1), 0.7);
  }
  static bool pressing(const vfix_device_state& s) {
    return s.valid != 0 && std::fabs(s.f_T_W[2] - 0.7) < 0.1;
  }

  simtest::World world_;
  simtest::Library lib_{cartesian_slave_path()};
  std::unique_ptr<emulate::SlaveEmulator> emu_;
  std::unique_ptr<simtest::Device> dev_;
};

TEST_F(WithEmulator, TracksAServoCpTarget) {
  start();
  Loop loop(*dev_);
  const Vec3 target(0.003, -0.002, 0.012);
  const bool reached = loop.run(
      5.0, [&](const vfix_device_state&) { return simtest::servo_cp(target); },
      [&](const vfix_device_state& s) {
        return s.valid != 0 && (as_vec3(s.p_WT) - target).norm() < 1e-4;
      });
  EXPECT_TRUE(reached) << "at " << as_vec3(loop.state().p_WT).transpose();
  EXPECT_EQ(emu_->last_command().mode, wire::Mode::kServoCp);
  EXPECT_GT(emu_->counters().commands_applied, 10u);
  EXPECT_EQ(loop.state().operating_state, static_cast<uint32_t>(VFIX_OPSTATE_ENABLED));
}

TEST_F(WithEmulator, PressesThroughFiftyPercentLoss) {
  start(/*loss=*/0.5);
  Loop loop(*dev_);
  EXPECT_TRUE(loop.run(6.0, press, pressing)) << "force " << loop.state().f_T_W[2];
  // Hold the contact a while: the force stays near 0.7 N and never
  // beyond the slave's 2 N push limit (nor the declared 20 N).
  loop.run(0.5, press);
  EXPECT_NEAR(loop.state().f_T_W[2], 0.7, 0.15);
  EXPECT_LT(loop.max_force(), 2.5);
  EXPECT_LT(loop.max_force(), dev_->info().max_force);
  const emulate::SlaveEmulatorCounters c = emu_->counters();
  EXPECT_GT(c.states_lost, 100u);  // the loss was real, both ways
  EXPECT_GT(c.commands_lost, 100u);
  // Loss is not a fault of the packets that arrive: nothing refused.
  const vfix_device_link_stats st = link_stats(*dev_);
  for (int r = 0; r < VFIX_REJECT_COUNT; ++r) EXPECT_EQ(st.rejected[r], 0u) << r;
}

TEST_F(WithEmulator, CorruptedStatesAreRefusedByChecksum) {
  start(/*loss=*/0.0, /*corrupt=*/0.3);
  Loop loop(*dev_);
  EXPECT_TRUE(loop.run(6.0, press, pressing));
  const vfix_device_link_stats st = link_stats(*dev_);
  EXPECT_GT(st.rejected[VFIX_REJECT_CHECKSUM], 10u);
  EXPECT_LT(loop.max_force(), 2.5);
}

TEST_F(WithEmulator, SilenceHoldsTheSlaveAndRecovers) {
  start();
  Loop loop(*dev_);
  ASSERT_TRUE(loop.run(6.0, press, pressing));
  emu_->set_silent(true);
  // Keep commanding the press: the plugin must send hold instead.
  loop.run(0.3, press);
  const double age = loop.t() - loop.state().t_sample;
  EXPECT_GT(age, dev_->info().watchdog);  // the engine sees an old sample
  EXPECT_GE(link_stats(*dev_).silent_trips, 1u);
  EXPECT_EQ(emu_->last_command().mode, wire::Mode::kHold);
  EXPECT_LT(std::fabs(emu_->last_state().force[2]), 2.0);

  emu_->set_silent(false);
  EXPECT_TRUE(loop.run(5.0, press, [&](const vfix_device_state& s) {
    return loop.t() - s.t_sample < 0.01 && emu_->last_command().mode == wire::Mode::kAdmittance;
  }));
}

TEST_F(WithEmulator, TheEmulatorHoldsWhenCommandsStop) {
  start();
  Loop loop(*dev_);
  ASSERT_TRUE(loop.run(6.0, press, pressing));
  // While commands flow the emulator does not hold: seen right after a
  // command (a loaded machine that pauses this loop past the emulator's
  // watchdog makes it hold for a moment, and the next command ends that).
  EXPECT_TRUE(loop.run(5.0, press, [&](const vfix_device_state&) { return !emu_->watchdog_holding(); }));
  // The loop stops (nothing read, nothing written): vfix is gone.
  EXPECT_TRUE(eventually([&] { return emu_->watchdog_holding(); }));
  // A trip is the watchdog stopping a moving slave. The plugin's own
  // no-write watchdog (still alive: only the loop stopped) may get its
  // hold in first, within the same 30 ms; then the slave was holding when
  // its watchdog came, and that is no trip. One of the two acted.
  EXPECT_GE(emu_->counters().watchdog_trips + link_stats(*dev_).silent_trips, 1u);
  const wire::StatePacket s = emu_->last_state();
  EXPECT_NE(s.status & wire::kStatusWatchdog, 0u);
  EXPECT_EQ(s.mode, wire::Mode::kHold);
}

TEST_F(WithEmulator, DeactivateAndDestroyLeaveItHolding) {
  start();
  Loop loop(*dev_);
  ASSERT_TRUE(loop.run(6.0, press, pressing));
  ASSERT_EQ(emu_->last_command().mode, wire::Mode::kAdmittance);
  ASSERT_EQ(dev_->api().deactivate(dev_->get()), 0);
  EXPECT_TRUE(eventually([&] { return emu_->last_command().mode == wire::Mode::kHold; }));

  char error[256] = {0};
  ASSERT_EQ(dev_->api().activate(dev_->get(), error, sizeof error), 0) << error;
  loop.run(0.05, press);
  ASSERT_TRUE(eventually([&] { return emu_->last_command().mode == wire::Mode::kAdmittance; }));
  dev_.reset();
  EXPECT_TRUE(eventually([&] { return emu_->last_command().mode == wire::Mode::kHold; }));
}

TEST(SlaveEmulator, RefusesForeignAndBadCommands) {
  FakeSlave vfix_side, stranger;  // two raw links in vfix's role
  emulate::SlaveEmulatorConfig cfg;
  cfg.has_peer = true;
  cfg.peer = vfix_side.link.local();
  emulate::SlaveEmulator emu(cfg);
  std::string error;
  ASSERT_TRUE(emu.open(error)) << error;
  wire::CommandPacket c;
  c.mode = wire::Mode::kServoCp;
  c.x_des[2] = 0.02;
  double tau = 0.0;
  auto step_until = [&](auto pred) {
    for (int i = 0; i < 4000 && !pred(); ++i) {
      emu.step(tau += 0.001);
      std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
    return pred();
  };

  c.sequence = 5;
  ASSERT_TRUE(stranger.link.send_to(emu.local(), bytes_of(c)));
  EXPECT_TRUE(step_until([&] {
    return emu.counters().rejected[static_cast<int>(devio::Reject::kForeignSender)] == 1;
  }));
  const wire::PacketBytes b = bytes_of(c);
  ASSERT_TRUE(vfix_side.link.send_to(emu.local(), std::span<const std::byte>(b.data(), 100)));
  EXPECT_TRUE(step_until(
      [&] { return emu.counters().rejected[static_cast<int>(devio::Reject::kLength)] == 1; }));
  wire::PacketBytes bad = b;
  bad[70] ^= std::byte{4};
  ASSERT_TRUE(vfix_side.link.send_to(emu.local(), bad));
  EXPECT_TRUE(step_until(
      [&] { return emu.counters().rejected[static_cast<int>(devio::Reject::kChecksum)] == 1; }));
  EXPECT_FALSE(emu.has_command());

  ASSERT_TRUE(vfix_side.link.send_to(emu.local(), b));
  EXPECT_TRUE(step_until([&] { return emu.has_command(); }));
  EXPECT_EQ(emu.last_command().mode, wire::Mode::kServoCp);
  // A repeat of the same sequence is refused; the states go to vfix's side.
  ASSERT_TRUE(vfix_side.link.send_to(emu.local(), b));
  EXPECT_TRUE(step_until(
      [&] { return emu.counters().rejected[static_cast<int>(devio::Reject::kSequence)] == 1; }));
  EXPECT_EQ(emu.counters().commands_applied, 1u);
  std::array<std::byte, wire::kPacketBytes + 1> buf;
  std::size_t n = 0;
  wire::StatePacket s;
  ASSERT_EQ(vfix_side.link.receive(buf, n, 1), devio::UdpLink::Received::kDatagram);
  EXPECT_TRUE(wire::decode(std::span<const std::byte>(buf.data(), n), s));
}

}  // namespace
}  // namespace vfix::slavetest
