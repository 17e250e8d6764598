// The MTM emulator on its own, as a client sees it: it streams to its
// destination, then to whoever spoke last; refuses datagrams over 1023
// bytes and bad JSON; takes servo_ci only when enabled and homed, and keeps
// it; refuses a state_command over the streamer as the stock one does (the
// arm gets ''), and follows the CRTK state commands of another link
// (command_state) as prmOperatingState::ValidCommand allows.
#include "mtm_rig.hpp"

#include "devio/streamer_json_writer.hpp"

#include <gtest/gtest.h>

#include <mutex>
#include <tuple>
#include <vector>

namespace vfix::mtmtest {
namespace {

struct Client {
  devio::UdpLink link;
  Client() {
    std::string error;
    EXPECT_TRUE(link.open(devio::Endpoint{0x7f000001u, 0}, false, error)) << error;
  }
  void send(const devio::Endpoint& to, std::string_view s) {
    ASSERT_TRUE(link.send_to(to, std::as_bytes(std::span<const char>(s.data(), s.size()))));
  }
  // Datagrams received within the timeout, parsed.
  int count_cp(double seconds) {
    int n = 0;
    const double until = steady_s() + seconds;
    std::byte buf[2048];
    while (steady_s() < until) {
      std::size_t len = 0;
      if (link.receive(buf, len) == devio::UdpLink::Received::kDatagram) {
        devio::StreamerMessage m;
        devio::ParseError e;
        if (devio::parse_streamer_datagram(std::string_view(reinterpret_cast<const char*>(buf), len), m, e) &&
            m.has_cp)
          ++n;
      } else {
        std::this_thread::sleep_for(std::chrono::microseconds(200));
      }
    }
    return n;
  }
  // Whether `n` datagrams with a measured_cp arrive within `timeout`: the
  // stream reaches this client (a count in a fixed window would be the
  // scheduler's as much as the emulator's).
  bool receives_cp(int n, double timeout) {
    int got = 0;
    const double until = steady_s() + timeout;
    std::byte buf[2048];
    while (got < n && steady_s() < until) {
      std::size_t len = 0;
      if (link.receive(buf, len) == devio::UdpLink::Received::kDatagram) {
        devio::StreamerMessage m;
        devio::ParseError e;
        if (devio::parse_streamer_datagram(std::string_view(reinterpret_cast<const char*>(buf), len), m, e) &&
            m.has_cp)
          ++got;
      } else {
        std::this_thread::sleep_for(std::chrono::microseconds(200));
      }
    }
    return got >= n;
  }
};

template <class F>
bool eventually(F f, double seconds = 3.0) {
  const double until = steady_s() + seconds;
  while (steady_s() < until) {
    if (f()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return f();
}

std::string servo_ci_text(const devio::CartesianImpedance& ci) {
  char buf[devio::kMaxDatagram + 1];
  return std::string(buf, devio::write_servo_ci(ci, std::span<char>(buf, sizeof buf)));
}

TEST(MtmEmulator, StreamsThenRepliesToTheLastSenderAndRefusesStreamerStateCommands) {
  Client a, b;
  emulate::MtmEmulatorOptions o;
  o.destination = a.link.local();
  emulate::MtmEmulator emu(o);
  std::string error;
  ASSERT_TRUE(emu.open(error)) << error;
  emu.start();
  EXPECT_TRUE(a.receives_cp(21, 10.0)) << "the stream never reached its destination";
  // b speaks (a state_command, as vfix once sent it): the stream moves to
  // b, and the arm, given '', refuses it.
  b.send(emu.local(), R"({"state_command":"enable"})");
  ASSERT_TRUE(eventually([&] { return emu.counters().state_commands_refused == 1; }));
  EXPECT_EQ(emu.counters().streamer_state_commands, 1u);
  EXPECT_EQ(emu.operating_state().state, devio::OperatingState::kDisabled);
  a.count_cp(0.05);  // drain what was in flight
  EXPECT_TRUE(b.receives_cp(21, 10.0)) << "the stream did not move to the last sender";
  // A loaded machine can only make this count smaller.
  EXPECT_LT(a.count_cp(0.1), 3);
  // Not enabled: servo_ci is ignored.
  const devio::CartesianImpedance ci = devio::constant_force(Vec3(0, 0, 1));
  b.send(emu.local(), servo_ci_text(ci));
  ASSERT_TRUE(eventually([&] { return emu.counters().ignored == 1; }));
  EXPECT_TRUE(emu.impedance() == devio::zero_impedance());
  b.send(emu.local(), R"({"state_command":"home"})");
  ASSERT_TRUE(eventually([&] { return emu.counters().state_commands_refused == 2; }));
  EXPECT_FALSE(emu.operating_state().is_homed);
  // The operator at the console: Power On, then Home.
  emu.console_home();
  ASSERT_TRUE(eventually([&] {
    const devio::OperatingStateMessage op = emu.operating_state();
    return op.state == devio::OperatingState::kEnabled && op.is_homed && !op.is_busy;
  }));
  b.send(emu.local(), servo_ci_text(ci));
  ASSERT_TRUE(eventually([&] { return emu.impedance() == ci; }));
  ASSERT_TRUE(eventually([&] { return std::fabs(emu.applied_force().z() - 1.0) < 1e-12; }));
  // body/servo_cf over the streamer reads nothing: a zero wrench.
  b.send(emu.local(), R"({"body/servo_cf":{"Force":[0,0,3,0,0,0]}})");
  ASSERT_TRUE(eventually([&] { return emu.control() == emulate::MtmControl::kWrench; }));
  EXPECT_EQ(emu.wrench().norm(), 0.0);
  ASSERT_TRUE(eventually([&] { return emu.applied_force().norm() == 0.0; }));
  // Disabled (over another link): the impedance is kept, not applied.
  b.send(emu.local(), servo_ci_text(ci));
  ASSERT_TRUE(eventually([&] { return emu.applied_force().norm() > 0.5; }));
  EXPECT_TRUE(emu.command_state("disable"));
  ASSERT_TRUE(eventually([&] { return emu.applied_force().norm() == 0.0; }));
  EXPECT_TRUE(emu.impedance() == ci);
  emu.stop();
}

TEST(MtmEmulator, CommandStateFollowsPrmOperatingStateValidCommand) {
  Client sink;
  emulate::MtmEmulatorOptions o;
  o.destination = sink.link.local();
  o.homing_time = 0.1;
  emulate::MtmEmulator emu(o);
  using devio::OperatingState;
  std::vector<devio::OperatingStateMessage> seen;
  std::mutex seen_mutex;
  emu.set_state_listener([&](const devio::OperatingStateMessage& m) {
    std::lock_guard<std::mutex> lock(seen_mutex);
    seen.push_back(m);
    // Not under the emulator's lock: a getter from here does not deadlock.
    (void)emu.operating_state();
  });
  const auto state = [&] { return emu.operating_state(); };
  // DISABLED: enable, disable, unhome; not home, pause, resume.
  EXPECT_FALSE(emu.command_state("home"));
  EXPECT_FALSE(emu.command_state("pause"));
  EXPECT_FALSE(emu.command_state("resume"));
  EXPECT_FALSE(emu.command_state(""));
  EXPECT_FALSE(emu.command_state("launch"));
  EXPECT_TRUE(emu.command_state("disable"));
  EXPECT_TRUE(emu.command_state("unhome"));
  EXPECT_EQ(emu.counters().state_commands_refused, 5u);
  EXPECT_TRUE(emu.command_state("enable"));
  EXPECT_EQ(state().state, OperatingState::kEnabled);
  // ENABLED: everything but resume; home is busy for homing_time.
  EXPECT_FALSE(emu.command_state("resume"));
  EXPECT_TRUE(emu.command_state("enable"));
  EXPECT_TRUE(emu.command_state("home"));
  EXPECT_TRUE(state().is_busy);
  EXPECT_FALSE(state().is_homed);
  std::string error;
  ASSERT_TRUE(emu.open(error)) << error;
  emu.start();
  ASSERT_TRUE(eventually([&] { return state().is_homed && !state().is_busy; }));
  EXPECT_TRUE(emu.command_state("pause"));
  EXPECT_EQ(state().state, OperatingState::kPaused);
  // PAUSED: disable, pause, resume, unhome; not enable, home.
  EXPECT_FALSE(emu.command_state("enable"));
  EXPECT_FALSE(emu.command_state("home"));
  EXPECT_TRUE(emu.command_state("pause"));
  EXPECT_TRUE(emu.command_state("resume"));
  EXPECT_EQ(state().state, OperatingState::kEnabled);
  // FAULT: enable, disable, unhome; not home, pause, resume.
  emu.set_operating_state(OperatingState::kFault, true);
  EXPECT_FALSE(emu.command_state("home"));
  EXPECT_FALSE(emu.command_state("pause"));
  EXPECT_FALSE(emu.command_state("resume"));
  EXPECT_TRUE(emu.command_state("enable"));
  EXPECT_EQ(state().state, OperatingState::kEnabled);
  EXPECT_TRUE(state().is_homed);
  emu.set_operating_state(OperatingState::kFault, true);
  EXPECT_TRUE(emu.command_state("unhome"));
  EXPECT_TRUE(emu.command_state("disable"));
  EXPECT_EQ(state().state, OperatingState::kDisabled);
  EXPECT_FALSE(state().is_homed);
  emu.stop();
  const emulate::MtmEmulatorCounters c = emu.counters();
  EXPECT_EQ(c.state_commands_refused, 5u + 1u + 2u + 3u);
  EXPECT_EQ(c.streamer_state_commands, 0u);
  // Every change, in order: enable; home (busy); homed; pause; resume;
  // fault; enable; fault; unhome; disable.
  std::lock_guard<std::mutex> lock(seen_mutex);
  const std::vector<std::tuple<OperatingState, bool, bool>> want = {
      {OperatingState::kEnabled, false, false}, {OperatingState::kEnabled, false, true},
      {OperatingState::kEnabled, true, false},  {OperatingState::kPaused, true, false},
      {OperatingState::kEnabled, true, false},  {OperatingState::kFault, true, false},
      {OperatingState::kEnabled, true, false},  {OperatingState::kFault, true, false},
      {OperatingState::kFault, false, false},   {OperatingState::kDisabled, false, false}};
  ASSERT_EQ(seen.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) {
    EXPECT_EQ(seen[i].state, std::get<0>(want[i])) << i;
    EXPECT_EQ(seen[i].is_homed, std::get<1>(want[i])) << i;
    EXPECT_EQ(seen[i].is_busy, std::get<2>(want[i])) << i;
  }
}

// A listener may change the state itself (a ROS side answering a state it
// sees): no deadlock, and its change is delivered after, in order.
TEST(MtmEmulator, AStateListenerMayCommandTheArm) {
  emulate::MtmEmulator emu(emulate::MtmEmulatorOptions{});
  std::vector<devio::OperatingState> seen;
  emu.set_state_listener([&](const devio::OperatingStateMessage& m) {
    seen.push_back(m.state);
    if (m.state == devio::OperatingState::kEnabled && seen.size() == 1) {
      EXPECT_TRUE(emu.command_state("pause"));
    }
  });
  EXPECT_TRUE(emu.command_state("enable"));
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_EQ(seen[0], devio::OperatingState::kEnabled);
  EXPECT_EQ(seen[1], devio::OperatingState::kPaused);
}

TEST(MtmEmulator, APressSendsTheStockNullEventAndTellsItsListener) {
  Client a;
  emulate::MtmEmulatorOptions o;
  o.destination = a.link.local();
  emulate::MtmEmulator emu(o);
  std::vector<std::pair<std::string, bool>> presses;
  emu.set_press_listener([&](std::string_view pedal, bool pressed) { presses.emplace_back(pedal, pressed); });
  std::string error;
  ASSERT_TRUE(emu.open(error)) << error;
  emu.press("coag", true);
  emu.press("coag", false);
  std::vector<std::string> buttons;
  const double until = steady_s() + 3.0;
  std::byte buf[2048];
  while (buttons.size() < 2 && steady_s() < until) {
    std::size_t len = 0;
    if (a.link.receive(buf, len) != devio::UdpLink::Received::kDatagram) continue;
    buttons.emplace_back(reinterpret_cast<const char*>(buf), len);
  }
  ASSERT_EQ(buttons.size(), 2u);
  EXPECT_EQ(buttons[0], "{\"Button\":null}\n");
  EXPECT_EQ(buttons[1], buttons[0]);
  ASSERT_EQ(presses.size(), 2u);
  EXPECT_EQ(presses[0], std::make_pair(std::string("coag"), true));
  EXPECT_EQ(presses[1], std::make_pair(std::string("coag"), false));
}

// Driven period by period (step), so that the count is the emulator's,
// not the scheduler's.
TEST(MtmEmulator, AFractionOfPeriodsResendsTheLastMeasuredCpByteForByte) {
  Client a;
  emulate::MtmEmulatorOptions o;
  o.destination = a.link.local();
  o.resend_rate = 0.05;
  o.seed = 7;
  emulate::MtmEmulator emu(o);
  std::string error;
  ASSERT_TRUE(emu.open(error)) << error;
  std::string last;
  int repeats = 0, cps = 0;
  std::byte buf[2048];
  for (int period = 0; period < 2000; ++period) {
    emu.step();
    std::size_t len = 0;
    // Each period: measured_cp, measured_cv, operating_state, in order.
    for (int k = 0; k < 50; ++k) {
      if (a.link.receive(buf, len) != devio::UdpLink::Received::kDatagram) {
        std::this_thread::sleep_for(std::chrono::microseconds(20));
        continue;
      }
      const std::string d(reinterpret_cast<const char*>(buf), len);
      if (d.rfind("{\"measured_cp\"", 0) != 0) continue;
      ++cps;
      if (d == last) ++repeats;
      last = d;
      break;
    }
    // A fresh sample needs the clock to move: 1 ms, as the streamer's period.
    std::this_thread::sleep_for(std::chrono::microseconds(300));
  }
  const emulate::MtmEmulatorCounters c = emu.counters();
  EXPECT_EQ(cps, 2000);
  EXPECT_EQ(static_cast<uint64_t>(repeats), c.resent);
  // 5 % of 2000 periods: 100 expected; far outside [50, 160] is a bug.
  EXPECT_GE(c.resent, 50u);
  EXPECT_LE(c.resent, 160u);
}

TEST(MtmEmulator, RefusesOversizeAndMalformedDatagrams) {
  Client a;
  emulate::MtmEmulatorOptions o;
  o.destination = a.link.local();
  o.start_homed = true;
  emulate::MtmEmulator emu(o);
  std::string error;
  ASSERT_TRUE(emu.open(error)) << error;
  emu.start();
  // 1024 bytes: one more than the streamer's buffer holds with its NUL.
  const std::string ci = servo_ci_text(devio::constant_force(Vec3(0, 0, 0.5)));
  std::string big = ci.substr(0, ci.size() - 1) + ",\"pad\":\"";
  big += std::string(1024 - big.size() - 2, 'x') + "\"}";
  ASSERT_EQ(big.size(), 1024u);
  a.send(emu.local(), big);
  a.send(emu.local(), "{\"servo_ci\":{\"ForcePosition\":[0,0,0]}}");
  a.send(emu.local(), "{\"servo_ci\":");
  // Well formed, not a rotation: a bad value.
  std::string skew = ci;
  const std::size_t at = skew.find("\"ForceOrientation\":[[1,");
  ASSERT_NE(at, std::string::npos) << skew;
  skew.replace(at, 23, "\"ForceOrientation\":[[2,");
  a.send(emu.local(), skew);
  ASSERT_TRUE(eventually([&] {
    const auto c = emu.counters();
    return c.rejected_oversize == 1 && c.rejected_malformed == 2 && c.rejected_value == 1;
  }));
  EXPECT_EQ(emu.counters().servo_ci, 0u);
  // 1023 bytes is fine.
  big.erase(big.size() - 3, 1);
  a.send(emu.local(), big);
  ASSERT_TRUE(eventually([&] { return emu.counters().servo_ci == 1; }));
  EXPECT_TRUE(emu.impedance() == devio::constant_force(Vec3(0, 0, 0.5)));
  emu.stop();
}

}  // namespace
}  // namespace vfix::mtmtest
