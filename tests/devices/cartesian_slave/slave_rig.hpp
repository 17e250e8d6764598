// What the cartesian_slave tests share: the plugin's path and parameters, a
// raw link in the role of the slave (it crafts the datagrams, good and bad),
// and polling helpers that wait for loopback delivery without assuming
// timing.
#pragma once

#include "devio/slave_packet.hpp"
#include "devio/udp_link.hpp"
#include "plugin_harness.hpp"

#include <vfix/abi.h>
#include <vfix/frames.hpp>

#include <cstdint>
#include <span>
#include <string>

namespace vfix::slavetest {

namespace wire = devio::slave;

std::string cartesian_slave_path();

// The plugin's values for a slave at 127.0.0.1:port.
simtest::Values slave_values(const simtest::Library& lib, uint16_t port, double connect_timeout);

// A state packet with the fields the tests vary.
wire::StatePacket state(uint32_t sequence, const Vec3& p_W, const Vec3& f_W = Vec3::Zero(),
                        uint32_t status = wire::kStatusEnabled | wire::kStatusHomed);
wire::PacketBytes bytes_of(const wire::StatePacket& s);
wire::PacketBytes bytes_of(const wire::CommandPacket& c);

// A raw UDP socket on loopback playing the slave: it receives the plugin's
// commands and answers the address they came from.
class FakeSlave {
 public:
  FakeSlave();
  uint16_t port() const { return link.local().port; }
  // The next command packet, waiting up to a few seconds; false if none
  // came or it did not decode.
  bool receive_command(wire::CommandPacket& out);
  // Every command pending now (after a short grace for delivery); the last
  // one in `last`. Returns how many.
  int drain_commands(wire::CommandPacket* last = nullptr);
  bool send(std::span<const std::byte> datagram);  // to the plugin (the last sender)
  bool send(const wire::StatePacket& s) { return send(bytes_of(s)); }

  devio::UdpLink link;
};

vfix_device_link_stats link_stats(const simtest::Device& d);
// Datagrams the plugin's link has handled: accepted by the link (parsed or
// not) plus refused by it (foreign, oversize, socket).
uint64_t handled(const vfix_device_link_stats& s);
// read(t) until the link has handled more than `before` datagrams (a few
// seconds at most); false on timeout.
// `expect`: what each read must return (VFIX_RW_FAULT for a state that
// says the slave is faulted: ABI 2).
bool read_until_handled(const simtest::Device& d, double t, uint64_t before, vfix_device_state& s,
                        int32_t expect = VFIX_RW_OK);

}  // namespace vfix::slavetest
