// The MTM emulator on its own, as a client sees it: it streams to its
// destination, then to whoever spoke last; refuses datagrams over 1023
// bytes and bad JSON; takes servo_ci only when enabled and homed, and keeps
// it; follows state_command.
#include "mtm_rig.hpp"

#include "devio/streamer_json_writer.hpp"

#include <gtest/gtest.h>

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

TEST(MtmEmulator, StreamsThenRepliesToTheLastSenderAndFollowsStateCommands) {
  Client a, b;
  emulate::MtmEmulatorOptions o;
  o.destination = a.link.local();
  emulate::MtmEmulator emu(o);
  std::string error;
  ASSERT_TRUE(emu.open(error)) << error;
  emu.start();
  EXPECT_TRUE(a.receives_cp(21, 10.0)) << "the stream never reached its destination";
  // b speaks: the stream moves to b.
  char buf[devio::kMaxDatagram + 1];
  std::size_t n = devio::write_state_command(devio::StateCommand::kEnable, std::span<char>(buf, sizeof buf));
  b.send(emu.local(), std::string_view(buf, n));
  ASSERT_TRUE(eventually([&] { return emu.operating_state().state == devio::OperatingState::kEnabled; }));
  a.count_cp(0.05);  // drain what was in flight
  EXPECT_TRUE(b.receives_cp(21, 10.0)) << "the stream did not move to the last sender";
  // A loaded machine can only make this count smaller.
  EXPECT_LT(a.count_cp(0.1), 3);
  // Not homed: servo_ci is ignored.
  const devio::CartesianImpedance ci = devio::constant_force(Vec3(0, 0, 1));
  n = devio::write_servo_ci(ci, std::span<char>(buf, sizeof buf));
  b.send(emu.local(), std::string_view(buf, n));
  ASSERT_TRUE(eventually([&] { return emu.counters().ignored == 1; }));
  EXPECT_TRUE(emu.impedance() == devio::zero_impedance());
  n = devio::write_state_command(devio::StateCommand::kHome, std::span<char>(buf, sizeof buf));
  b.send(emu.local(), std::string_view(buf, n));
  ASSERT_TRUE(eventually([&] { return emu.operating_state().is_homed; }));
  n = devio::write_servo_ci(ci, std::span<char>(buf, sizeof buf));
  b.send(emu.local(), std::string_view(buf, n));
  ASSERT_TRUE(eventually([&] { return emu.impedance() == ci; }));
  ASSERT_TRUE(eventually([&] { return std::fabs(emu.applied_force().z() - 1.0) < 1e-12; }));
  // Disabled: the impedance is kept, not applied; enabled again: applied.
  n = devio::write_state_command(devio::StateCommand::kDisable, std::span<char>(buf, sizeof buf));
  b.send(emu.local(), std::string_view(buf, n));
  ASSERT_TRUE(eventually([&] { return emu.applied_force().norm() == 0.0; }));
  EXPECT_TRUE(emu.impedance() == ci);
  emu.stop();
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
  std::string big = "{\"state_command\":\"enable\",\"pad\":\"";
  big += std::string(1024 - big.size() - 2, 'x') + "\"}";
  ASSERT_EQ(big.size(), 1024u);
  a.send(emu.local(), big);
  a.send(emu.local(), "{\"servo_ci\":{\"ForcePosition\":[0,0,0]}}");
  a.send(emu.local(), "{\"state_command\":");
  a.send(emu.local(), "{\"state_command\":\"fly\"}");
  ASSERT_TRUE(eventually([&] {
    const auto c = emu.counters();
    return c.rejected_oversize == 1 && c.rejected_malformed == 2 && c.rejected_value == 1;
  }));
  EXPECT_EQ(emu.operating_state().state, devio::OperatingState::kDisabled);
  // 1023 bytes is fine.
  big.erase(big.size() - 3, 1);
  a.send(emu.local(), big);
  ASSERT_TRUE(eventually([&] { return emu.operating_state().state == devio::OperatingState::kEnabled; }));
  emu.stop();
}

}  // namespace
}  // namespace vfix::mtmtest
