#include "slave_rig.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <thread>

namespace vfix::slavetest {

namespace {
constexpr int kPolls = 4000;  // of 0.5 ms: 2 s, generous on a loaded machine
void nap() { std::this_thread::sleep_for(std::chrono::microseconds(500)); }
}  // namespace

std::string cartesian_slave_path() { return VFIX_CARTESIAN_SLAVE_SO; }

simtest::Values slave_values(const simtest::Library& lib, uint16_t port, double connect_timeout) {
  simtest::Values v(lib.descriptor());
  v.set("port", static_cast<double>(port));
  v.set("connect_timeout", connect_timeout);
  return v;
}

wire::StatePacket state(uint32_t sequence, const Vec3& p_W, const Vec3& f_W, uint32_t status) {
  wire::StatePacket s;
  s.sequence = sequence;
  s.t_slave = 0.001 * sequence;
  for (int k = 0; k < 3; ++k) {
    s.position[k] = p_W[k];
    s.force[k] = f_W[k];
  }
  s.status = status;
  return s;
}

wire::PacketBytes bytes_of(const wire::StatePacket& s) {
  wire::PacketBytes b;
  wire::encode(s, b);
  return b;
}

wire::PacketBytes bytes_of(const wire::CommandPacket& c) {
  wire::PacketBytes b;
  wire::encode(c, b);
  return b;
}

FakeSlave::FakeSlave() {
  std::string error;
  if (!link.open(devio::Endpoint{}, false, error)) {
    ADD_FAILURE() << error;
    std::abort();
  }
}

bool FakeSlave::receive_command(wire::CommandPacket& out) {
  std::array<std::byte, wire::kPacketBytes + 1> buf;
  for (int i = 0; i < kPolls; ++i) {
    std::size_t n = 0;
    const auto r = link.receive(buf, n, 1);
    if (r == devio::UdpLink::Received::kDatagram)
      return static_cast<bool>(wire::decode(std::span<const std::byte>(buf.data(), n), out));
    if (r == devio::UdpLink::Received::kNothing) nap();
  }
  return false;
}

int FakeSlave::drain_commands(wire::CommandPacket* last) {
  std::array<std::byte, wire::kPacketBytes + 1> buf;
  int count = 0;
  for (int idle = 0; idle < 40;) {  // 20 ms without a datagram: drained
    std::size_t n = 0;
    const auto r = link.receive(buf, n, 1);
    if (r == devio::UdpLink::Received::kNothing) {
      ++idle;
      nap();
      continue;
    }
    idle = 0;
    wire::CommandPacket c;
    if (r == devio::UdpLink::Received::kDatagram &&
        wire::decode(std::span<const std::byte>(buf.data(), n), c)) {
      ++count;
      if (last != nullptr) *last = c;
    }
  }
  return count;
}

bool FakeSlave::send(std::span<const std::byte> datagram) {
  if (!link.has_sender()) return false;
  return link.send_to(link.last_sender(), datagram);
}

vfix_device_link_stats link_stats(const simtest::Device& d) {
  vfix_device_link_stats s{};
  s.struct_size = sizeof s;
  EXPECT_NE(d.api().get_link_stats, nullptr);
  EXPECT_EQ(d.api().get_link_stats(d.get(), &s), 0);
  return s;
}

uint64_t handled(const vfix_device_link_stats& s) {
  return s.received + s.rejected[VFIX_REJECT_FOREIGN_SENDER] + s.rejected[VFIX_REJECT_OVERSIZE] +
         s.rejected[VFIX_REJECT_SOCKET];
}

bool read_until_handled(const simtest::Device& d, double t, uint64_t before, vfix_device_state& s,
                        int32_t expect) {
  for (int i = 0; i < kPolls; ++i) {
    EXPECT_EQ(d.read(t, s), expect);
    if (handled(link_stats(d)) > before) return true;
    nap();
  }
  return false;
}

}  // namespace vfix::slavetest
